#include "bikesim/core/kinematics.hpp"

#include <cmath>
#include <complex>

namespace bikesim::core {

MooreGeometry MooreGeometry::from_benchmark(const BicycleParameters& p) {
  // Moore (2012), "Human control of a bicycle", eq. 2.x; the same formulas as dtk benchmark_to_moore.
  const double sl = std::sin(p.lambda), cl = std::cos(p.lambda);
  MooreGeometry g{};
  g.rR = p.rR;
  g.rF = p.rF;
  g.d1 = (p.w + p.c) * cl - p.rR * sl;   // cR
  g.d2 = p.w * sl + (p.rR - p.rF) * cl;  // ls... with the benchmark set: 0.26764
  g.d3 = -(p.c * cl - p.rF * sl);        // cF
  return g;
}

namespace {

// f(pitch; roll, steer): vertical (N.z) component of rear contact -> front contact (oliverlee/bicycle
// python/pitch_constraint.py, dtk pitch_from_roll_and_steer). Templated so that it can be evaluated with a
// complex step for an exact derivative. cos and sin of roll and steer, computed once per solve (they do not
// change over its iterations).
struct RollSteerTrig {
  double cr, sr, cs, ss;
  RollSteerTrig(double roll, double steer)
      : cr(std::cos(roll)), sr(std::sin(roll)), cs(std::cos(steer)), ss(std::sin(steer)) {}
};

template <typename T>
T front_contact_height(const MooreGeometry& g, T pitch, const RollSteerTrig& t) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const double cr = t.cr, sr = t.sr, cs = t.cs, ss = t.ss;
  const T cp = cos(pitch), sp = sin(pitch);
  const T s = sr * ss - sp * cr * cs;
  const T n = sqrt(cr * cr * cp * cp + s * s);
  return g.d2 * cr * cp + g.rF * cr * cr * cp * cp / n + s * (g.d3 + g.rF * s / n) - g.rR * cr -
         g.d1 * sp * cr;
}

// Complex-step derivative: f'(x) = Im f(x + ih) / h, exact to rounding for analytic f (Squire & Trapp 1998).
double front_contact_slope(const MooreGeometry& g, double pitch, const RollSteerTrig& t) {
  constexpr double h = 1e-30;
  return std::imag(front_contact_height(g, std::complex<double>(pitch, h), t)) / h;
}

}  // namespace

PitchSolver::PitchSolver(const MooreGeometry& g, int max_iterations, double tolerance)
    : g_(g), max_iterations_(max_iterations), tolerance_(tolerance) {}

double PitchSolver::constraint(double pitch, double roll, double steer) const {
  return front_contact_height(g_, pitch, RollSteerTrig(roll, steer));
}

double PitchSolver::constraint_derivative(double pitch, double roll, double steer) const {
  return front_contact_slope(g_, pitch, RollSteerTrig(roll, steer));
}

PitchSolver::Result PitchSolver::solve(double roll, double steer, double guess) const {
  const RollSteerTrig trig(roll, steer);
  double pitch = guess;
  for (int i = 1; i <= max_iterations_; ++i) {
    const double step = front_contact_height(g_, pitch, trig) / front_contact_slope(g_, pitch, trig);
    pitch -= step;
    if (!std::isfinite(pitch)) return {guess, i, false};
    if (std::abs(step) <= tolerance_) return {pitch, i, true};
  }
  return {pitch, max_iterations_, std::abs(front_contact_height(g_, pitch, trig)) <= 1e-12};
}

}  // namespace bikesim::core
