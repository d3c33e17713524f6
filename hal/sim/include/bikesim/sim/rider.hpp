#pragma once
// Simulated riders: the steer torque a rider applies to the handlebar (upper assembly), evaluated once per
// loop cycle and held for the cycle. RT: torque() must not allocate.
#include <array>
#include <cstddef>
#include <memory>
#include <string>

#include "bikesim/hal/rig.hpp"
#include "bikesim/sim/torque_script.hpp"
#include "bikesim/sim/virtual_rig_config.hpp"

namespace bikesim::sim {

// What the rider perceives: the virtual bicycle (as presented by the loop) and the handlebar in the hands.
struct RiderView {
  hal::Rig::VirtualView bicycle{};
  double handlebar_angle_rad = 0.0;
  double handlebar_rate_radps = 0.0;
};

class Rider {
 public:
  virtual ~Rider() = default;
  // Steer torque on the handlebar [N m] at t_s seconds since the rig started. Called once per cycle, t_s
  // increasing.
  virtual double torque(double t_s, const RiderView& view) = 0;
  // Forgets history (delay lines); called by VirtualRig::start().
  virtual void reset() {}
};

class HandsOffRider final : public Rider {
 public:
  double torque(double /*t_s*/, const RiderView& /*view*/) override { return 0.0; }
};

// Plays back a torque script: linear interpolation between rows, 0 outside [first t, last t].
class TorqueScriptRider final : public Rider {
 public:
  explicit TorqueScriptRider(TorqueScript script, double scale = 1.0);
  double torque(double t_s, const RiderView& view) override;
  void reset() override { cursor_ = 0; }
  [[nodiscard]] const TorqueScript& script() const { return script_; }

 private:
  TorqueScript script_;
  double scale_;
  std::size_t cursor_ = 0;  // index of the segment last used (time moves forward)
};

// A steer-torque controller on the virtual roll angle and rate seen with a delay, plus damping on the
// handlebar's rate:
//   T = sat(K_phi * phi(t - d) + K_phidot * phidot(t - d) - B * deltadot_handlebar, +-limit)
// Steering into the lean (positive roll = lean right, positive steer torque = steer right; Meijaard 2007)
// rights the bicycle below the weave speed.
class BalanceRider final : public Rider {
 public:
  explicit BalanceRider(const RiderConfig& cfg);
  double torque(double t_s, const RiderView& view) override;
  void reset() override;

 private:
  struct Seen {
    double t_s, roll_rad, roll_rate_radps;
  };
  // The spacing of the kept samples (less 1 ns for the rounding of t_s): the delay's resolution above 1 kHz.
  static constexpr double kRiderSampleSpacing_s = 1e-3 - 1e-9;
  RiderConfig cfg_;
  std::array<Seen, kMaxRiderDelaySamples> history_{};
  std::size_t newest_ = 0;
  std::size_t size_ = 0;
};

// Builds the rider of a config; a torque script is loaded here (not RT). Returns nullptr and sets `error` on
// failure.
[[nodiscard]] std::unique_ptr<Rider> make_rider(const RiderConfig& cfg, std::string& error);

}  // namespace bikesim::sim
