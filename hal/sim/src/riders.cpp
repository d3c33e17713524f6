#include <algorithm>
#include <cmath>

#include "bikesim/config/choice_names.hpp"
#include "bikesim/sim/rider.hpp"

namespace bikesim::sim {

TorqueScriptRider::TorqueScriptRider(TorqueScript script, double scale)
    : script_(std::move(script)), scale_(scale) {}

double TorqueScriptRider::torque(double t_s, const RiderView& /*view*/) {
  const auto& t = script_.t_s;
  const auto& T = script_.torque_Nm;
  if (t.empty() || !(t_s >= t.front()) || t_s > t.back()) return 0.0;
  if (t.size() == 1) return scale_ * T.front();
  if (cursor_ + 1 >= t.size() || t[cursor_] > t_s) cursor_ = 0;  // time went back: search from the start
  while (cursor_ + 2 < t.size() && t[cursor_ + 1] <= t_s) ++cursor_;
  const double f = (t_s - t[cursor_]) / (t[cursor_ + 1] - t[cursor_]);
  return scale_ * (T[cursor_] + std::clamp(f, 0.0, 1.0) * (T[cursor_ + 1] - T[cursor_]));
}

BalanceRider::BalanceRider(const RiderConfig& cfg) : cfg_(cfg) {}

void BalanceRider::reset() {
  newest_ = 0;
  size_ = 0;
}

double BalanceRider::torque(double t_s, const RiderView& view) {
  // One sample a millisecond at most, so that the buffer spans kMaxRiderDelaySamples ms at any loop rate
  // (above 1 kHz, a sample per cycle would shorten it to 1024 cycles, shorter than the delay).
  if (size_ == 0 || t_s - history_[newest_].t_s >= kRiderSampleSpacing_s) {
    newest_ = (newest_ + 1) % history_.size();
    history_[newest_] = {t_s, view.bicycle.roll_rad, view.bicycle.roll_rate_radps};
    size_ = std::min(size_ + 1, history_.size());
  }
  // The newest sample at least delay_s old (none yet in the first delay_s: upright).
  const double wanted = t_s - cfg_.balance_delay_s + 1e-9;
  const Seen* seen = nullptr;
  for (std::size_t age = 0; age < size_; ++age) {
    const Seen& s = history_[(newest_ + history_.size() - age) % history_.size()];
    if (s.t_s <= wanted) {
      seen = &s;
      break;
    }
  }
  double roll = 0.0;
  double roll_rate = 0.0;
  if (seen != nullptr) {
    roll = seen->roll_rad;
    roll_rate = seen->roll_rate_radps;
  }
  const double T = cfg_.balance_roll_gain_Nm_per_rad * roll +
                   cfg_.balance_roll_rate_gain_Nm_per_radps * roll_rate -
                   cfg_.balance_steer_rate_damping_Nm_per_radps * view.handlebar_rate_radps;
  if (!std::isfinite(T)) return 0.0;
  return std::clamp(T, -cfg_.balance_torque_limit_Nm, cfg_.balance_torque_limit_Nm);
}

std::unique_ptr<Rider> make_rider(const RiderConfig& cfg, std::string& error) {
  switch (cfg.kind) {
    case RiderConfig::Kind::kHandsOff: return std::make_unique<HandsOffRider>();
    case RiderConfig::Kind::kBalance: return std::make_unique<BalanceRider>(cfg);
    case RiderConfig::Kind::kTorqueScript: {
      if (cfg.torque_script_path.empty()) {
        error = "rider.torque_script_path is empty; allowed: the path of a CSV file (header 't_s,T_Nm')";
        return nullptr;
      }
      auto loaded = load_torque_script(cfg.torque_script_path, cfg.torque_script_column);
      if (!loaded.script) {
        error = loaded.error;
        return nullptr;
      }
      return std::make_unique<TorqueScriptRider>(std::move(*loaded.script), cfg.torque_script_scale);
    }
  }
  error = "rider.kind: unknown; allowed: ";
  for (const auto name : config::kRiderNames)
    error += std::string(name) + (name == config::kRiderNames.back() ? "" : ", ");
  return nullptr;
}

}  // namespace bikesim::sim
