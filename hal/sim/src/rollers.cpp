#include "bikesim/sim/rollers.hpp"

#include <algorithm>

namespace bikesim::sim {

double Rollers::speed_mps(double t_s) const {
  switch (cfg_.kind) {
    case SpeedProfileConfig::Kind::kConstant: return cfg_.constant_mps;
    case SpeedProfileConfig::Kind::kRamp: {
      if (t_s <= cfg_.ramp_start_s) return cfg_.ramp_v0_mps;
      if (cfg_.ramp_duration_s <= 0.0 || t_s >= cfg_.ramp_start_s + cfg_.ramp_duration_s)
        return cfg_.ramp_v1_mps;
      const double f = (t_s - cfg_.ramp_start_s) / cfg_.ramp_duration_s;
      return cfg_.ramp_v0_mps + f * (cfg_.ramp_v1_mps - cfg_.ramp_v0_mps);
    }
    case SpeedProfileConfig::Kind::kTable: {
      const std::size_t n = std::min(cfg_.table_size, cfg_.table.size());
      if (n == 0) return 0.0;
      if (t_s <= cfg_.table[0].t_s) return cfg_.table[0].v_mps;
      for (std::size_t i = 1; i < n; ++i) {
        if (t_s < cfg_.table[i].t_s) {
          const auto& a = cfg_.table[i - 1];
          const auto& b = cfg_.table[i];
          return a.v_mps + (t_s - a.t_s) / (b.t_s - a.t_s) * (b.v_mps - a.v_mps);
        }
      }
      return cfg_.table[n - 1].v_mps;
    }
  }
  return 0.0;
}

}  // namespace bikesim::sim
