#pragma once
// Worst-case bit count of classic CAN frames with 11-bit ids, including worst-case bit stuffing:
//   bits(n) = 47 + 8n + floor((34 + 8n - 1) / 4)      (n data bytes; Davis, Burns, Bril, Lukkien, RTS 2007,
//   eq. 1;
// the 47 fixed bits include SOF..EOF and the 3-bit intermission; 34 + 8n bits are exposed to stuffing).
#include <cstdint>

namespace bikesim::can {

constexpr unsigned can_frame_bits_worst_case(unsigned data_bytes) {
  return 47 + 8 * data_bytes + (34 + 8 * data_bytes - 1) / 4;
}

struct BusLoad {
  double frames_per_cycle = 0.0;  // includes the heartbeats' share per cycle
  double bits_per_cycle = 0.0;    // worst case with stuffing
  double load_fraction = 0.0;     // bits_per_cycle / (bitrate * period)
};

// Accumulates the frames of one cycle; `share` < 1 for frames sent less often than every cycle.
class BusLoadCalculator {
 public:
  void add_frame(unsigned data_bytes, double share = 1.0) {
    frames_ += share;
    bits_ += share * can_frame_bits_worst_case(data_bytes);
  }
  [[nodiscard]] BusLoad result(double bitrate_bps, double period_s) const {
    BusLoad l;
    l.frames_per_cycle = frames_;
    l.bits_per_cycle = bits_;
    l.load_fraction = (bitrate_bps > 0.0 && period_s > 0.0) ? bits_ / (bitrate_bps * period_s) : 0.0;
    return l;
  }

 private:
  double frames_ = 0.0;
  double bits_ = 0.0;
};

}  // namespace bikesim::can
