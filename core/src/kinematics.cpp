#include "bikesim/core/kinematics.hpp"

#include <cmath>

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
// dual number for its exact derivative. cos and sin of roll and steer, computed once per solve (they do not
// change over its iterations).
struct RollSteerTrig {
  double cr, sr, cs, ss;
  RollSteerTrig(double roll, double steer)
      : cr(std::cos(roll)), sr(std::sin(roll)), cs(std::cos(steer)), ss(std::sin(steer)) {}
};

// Forward-mode automatic differentiation: v + d eps with eps^2 = 0. Its value part is computed with the very
// operations of the double evaluation (the same bits); d is f' exact to rounding. (It replaced a complex
// step, f' = Im f(x + ih) / h, whose complex sin, cos, sqrt and division cost about 5 times more.)
struct Dual {
  double v, d;
};
inline Dual operator*(double a, Dual b) { return {a * b.v, a * b.d}; }
inline Dual operator*(Dual a, double b) { return {a.v * b, a.d * b}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
inline Dual operator/(Dual a, Dual b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator+(double a, Dual b) { return {a + b.v, b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator-(double a, Dual b) { return {a - b.v, -b.d}; }
inline Dual operator-(Dual a, double b) { return {a.v - b, a.d}; }
inline Dual cos(Dual x) { return {std::cos(x.v), -std::sin(x.v) * x.d}; }
inline Dual sin(Dual x) { return {std::sin(x.v), std::cos(x.v) * x.d}; }
inline Dual sqrt(Dual x) {
  const double r = std::sqrt(x.v);
  return {r, x.d / (2.0 * r)};
}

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

// f and f' at once (f's bits are those of front_contact_height<double>).
Dual front_contact_height_and_slope(const MooreGeometry& g, double pitch, const RollSteerTrig& t) {
  return front_contact_height(g, Dual{pitch, 1.0}, t);
}

}  // namespace

PitchSolver::PitchSolver(const MooreGeometry& g, int max_iterations, double tolerance)
    : g_(g), max_iterations_(max_iterations), tolerance_(tolerance) {}

double PitchSolver::constraint(double pitch, double roll, double steer) const {
  return front_contact_height(g_, pitch, RollSteerTrig(roll, steer));
}

double PitchSolver::constraint_derivative(double pitch, double roll, double steer) const {
  return front_contact_height_and_slope(g_, pitch, RollSteerTrig(roll, steer)).d;
}

PitchSolver::Result PitchSolver::solve(double roll, double steer, double guess) const {
  const RollSteerTrig trig(roll, steer);
  double pitch = guess;
  for (int i = 1; i <= max_iterations_; ++i) {
    const Dual f = front_contact_height_and_slope(g_, pitch, trig);
    const double step = f.v / f.d;
    pitch -= step;
    if (!std::isfinite(pitch)) return {guess, i, false};
    if (std::abs(step) <= tolerance_) return {pitch, i, true};
  }
  return {pitch, max_iterations_, std::abs(front_contact_height(g_, pitch, trig)) <= 1e-12};
}

}  // namespace bikesim::core
