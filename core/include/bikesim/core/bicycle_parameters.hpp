#pragma once
// The 25 parameters of the Whipple benchmark bicycle plus gravity, named as in
// Meijaard, Papadopoulos, Ruina, Schwab (2007), Proc. R. Soc. A 463:1955-1982, Table 1.
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

#include "bikesim/core/units.hpp"

namespace bikesim::core {

// A parameter set that no rigid bicycle has; what() names the parameter, its value and what is allowed.
class InvalidParameters : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct BicycleParameters {
  double w = 1.02;             // wheel base [m]
  double c = 0.08;             // trail [m]
  double lambda = kPi / 10.0;  // steer axis tilt pi/10 [rad]
  double g = 9.81;             // gravity [N/kg]
  // rear wheel R
  double rR = 0.3, mR = 2.0, IRxx = 0.0603, IRyy = 0.12;
  // rear body and frame assembly B
  double xB = 0.3, zB = -0.9, mB = 85.0, IBxx = 9.2, IByy = 11.0, IBzz = 2.8, IBxz = 2.4;
  // front handlebar and fork assembly H
  double xH = 0.9, zH = -0.7, mH = 4.0, IHxx = 0.05892, IHyy = 0.06, IHzz = 0.00708, IHxz = -0.00756;
  // front wheel F
  double rF = 0.35, mF = 3.0, IFxx = 0.1405, IFyy = 0.28;

  // The benchmark set of Table 1 (with the paper's g = 9.81).
  static BicycleParameters benchmark() { return {}; }

  // Name/member table, in the order of Table 1; used by loaders and printers.
  struct Field {
    std::string_view name;
    double BicycleParameters::*member;
    std::string_view unit;
  };
  static const std::array<Field, 26>& fields();

  // Checks that every value is finite and physical (positive masses, wheel radii, wheel base,
  // principal-axis inertias positive and satisfying the triangle inequality, lambda in (-pi/2, pi/2)).
  // Throws InvalidParameters naming the first offending parameter (the set-up error style, docs/design.md
  // §12).
  void check() const;
};

}  // namespace bikesim::core
