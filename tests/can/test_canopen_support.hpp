#pragma once
// In-process fixtures for the CANopen tests: a virtual clock whose sleep advances time and pumps whatever
// runs on the other side of a LoopbackMedium (the emulator, an SDO server), so blocking boot code runs
// single-threaded and deterministically.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bikesim/can/clock.hpp"
#include "bikesim/can/testing/loopback_bus.hpp"

namespace bikesim::test {

class SimClock final : public can::Clock {
 public:
  explicit SimClock(can::LoopbackMedium* medium = nullptr) : medium_(medium) {}
  std::uint64_t now_ns() override { return t_; }
  void sleep_for_ns(std::uint64_t ns) override {
    // Advance in steps of at most 100 us so the other side answers with a realistic granularity.
    while (ns > 0) {
      const std::uint64_t step = ns < 100'000 ? ns : 100'000;
      t_ += step;
      ns -= step;
      if (medium_) medium_->set_time_ns(t_);
      if (pump) pump(t_);
    }
  }
  std::function<void(std::uint64_t)> pump;

 private:
  can::LoopbackMedium* medium_;
  std::uint64_t t_ = 1'000'000'000;
};

// Records every frame on the medium (a candump of the test).
struct FrameTap {
  std::vector<can::CanFrame> frames;
  static void on_frame(void* ctx, const can::CanFrame& f) {
    static_cast<FrameTap*>(ctx)->frames.push_back(f);
  }
  void attach(can::LoopbackMedium& m) { m.set_tap(&FrameTap::on_frame, this); }
};

}  // namespace bikesim::test
