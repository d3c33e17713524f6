#include "bikesim/core/torque_calibration.hpp"

#include <algorithm>
#include <cmath>

namespace bikesim::core {

TorqueZeroEstimate estimate_torque_zero(const std::vector<double>& torque_Nm,
                                        const std::vector<double>& steer_rad) {
  TorqueZeroEstimate e;
  e.samples = std::min(torque_Nm.size(), steer_rad.size());
  if (e.samples == 0) return e;
  double sum = 0.0;
  for (std::size_t i = 0; i < e.samples; ++i) sum += torque_Nm[i];
  e.mean_Nm = sum / static_cast<double>(e.samples);
  double sq = 0.0;
  for (std::size_t i = 0; i < e.samples; ++i) sq += (torque_Nm[i] - e.mean_Nm) * (torque_Nm[i] - e.mean_Nm);
  e.std_Nm = e.samples > 1 ? std::sqrt(sq / static_cast<double>(e.samples - 1)) : 0.0;
  const auto [lo, hi] =
      std::minmax_element(steer_rad.begin(), steer_rad.begin() + static_cast<long>(e.samples));
  e.steer_range_rad = *hi - *lo;
  return e;
}

TorqueSignEstimate estimate_torque_sign(const std::vector<double>& torque_Nm,
                                        const std::vector<double>& steer_rad, double dt_s, int stride) {
  TorqueSignEstimate e;
  const std::size_t n = std::min(torque_Nm.size(), steer_rad.size());
  const auto s = static_cast<std::size_t>(std::max(stride, 1));
  if (n < 2 * s + 2 || !(dt_s > 0.0)) return e;
  const double h2 = std::pow(static_cast<double>(s) * dt_s, 2);
  const auto norm = static_cast<double>(s * s);
  std::vector<double> accel, torque;
  for (std::size_t k = s; k + s < n; ++k) {
    accel.push_back((steer_rad[k + s] - 2.0 * steer_rad[k] + steer_rad[k - s]) / h2);
    double t = 0.0;  // triangular kernel (s - |j|) / s^2, j = -s..s: the weights of the second difference
    for (std::size_t j = 0; j + 1 < 2 * s; ++j) {
      const double w = static_cast<double>(s) - std::abs(static_cast<double>(j + 1) - static_cast<double>(s));
      t += w * torque_Nm[k - s + j + 1];
    }
    torque.push_back(t / norm);
  }
  const auto m = static_cast<double>(accel.size());
  double ma = 0.0, mt = 0.0;
  for (std::size_t i = 0; i < accel.size(); ++i) {
    ma += accel[i];
    mt += torque[i];
  }
  ma /= m;
  mt /= m;
  double saa = 0.0, stt = 0.0, sat = 0.0;
  for (std::size_t i = 0; i < accel.size(); ++i) {
    saa += (accel[i] - ma) * (accel[i] - ma);
    stt += (torque[i] - mt) * (torque[i] - mt);
    sat += (accel[i] - ma) * (torque[i] - mt);
  }
  e.samples = accel.size();
  e.accel_std_radps2 = std::sqrt(saa / m);
  e.slope_kgm2 = saa > 0.0 ? sat / saa : 0.0;
  e.correlation = saa > 0.0 && stt > 0.0 ? sat / std::sqrt(saa * stt) : 0.0;
  return e;
}

}  // namespace bikesim::core
