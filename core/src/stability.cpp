#include "bikesim/core/stability.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace bikesim::core {

std::array<std::complex<double>, 4> roll_steer_eigenvalues(const StateSpace& ss, double v) {
  const Eigen::EigenSolver<Matrix4> solver(ss.A_roll_steer(v), /*computeEigenvectors=*/false);
  std::array<std::complex<double>, 4> ev{};
  for (int i = 0; i < 4; ++i) ev[static_cast<std::size_t>(i)] = solver.eigenvalues()(i);
  std::sort(ev.begin(), ev.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return ev;
}

double max_real_eigenvalue(const StateSpace& ss, double v) { return roll_steer_eigenvalues(ss, v)[0].real(); }

namespace {

double bisect_sign_change(const StateSpace& ss, double lo, double hi, double tolerance) {
  double f_lo = max_real_eigenvalue(ss, lo);
  for (int i = 0; i < 200 && hi - lo > tolerance; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = max_real_eigenvalue(ss, mid);
    if ((f_mid > 0.0) == (f_lo > 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::optional<CriticalSpeeds> critical_speeds(const StateSpace& ss, double v_min, double v_max,
                                              double scan_step, double tolerance) {
  // Below the weave speed the weave mode is unstable, above the capsize speed the capsize mode is: the
  // largest real part changes sign + -> - at v_w and - -> + at v_c (Meijaard et al. 2007, section 5, Fig. 3).
  std::optional<double> weave, capsize;
  double v_prev = v_min;
  double f_prev = max_real_eigenvalue(ss, v_prev);
  const int steps = static_cast<int>(std::ceil((v_max - v_min) / scan_step));
  for (int i = 1; i <= steps; ++i) {
    const double v = std::min(v_max, v_min + i * scan_step);
    const double f = max_real_eigenvalue(ss, v);
    if (!weave && f_prev > 0.0 && f < 0.0) weave = bisect_sign_change(ss, v_prev, v, tolerance);
    if (weave && !capsize && f_prev < 0.0 && f > 0.0) capsize = bisect_sign_change(ss, v_prev, v, tolerance);
    v_prev = v;
    f_prev = f;
  }
  if (!weave || !capsize) return std::nullopt;
  return CriticalSpeeds{*weave, *capsize};
}

}  // namespace bikesim::core
