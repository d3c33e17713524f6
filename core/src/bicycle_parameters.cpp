#include "bikesim/core/bicycle_parameters.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "bikesim/core/units.hpp"

namespace bikesim::core {

const std::array<BicycleParameters::Field, 26>& BicycleParameters::fields() {
  using P = BicycleParameters;
  static const std::array<Field, 26> kFields{{
      {"w", &P::w, "m"},
      {"c", &P::c, "m"},
      {"lambda", &P::lambda, "rad"},
      {"g", &P::g, "N/kg"},
      {"rR", &P::rR, "m"},
      {"mR", &P::mR, "kg"},
      {"IRxx", &P::IRxx, "kg m^2"},
      {"IRyy", &P::IRyy, "kg m^2"},
      {"xB", &P::xB, "m"},
      {"zB", &P::zB, "m"},
      {"mB", &P::mB, "kg"},
      {"IBxx", &P::IBxx, "kg m^2"},
      {"IByy", &P::IByy, "kg m^2"},
      {"IBzz", &P::IBzz, "kg m^2"},
      {"IBxz", &P::IBxz, "kg m^2"},
      {"xH", &P::xH, "m"},
      {"zH", &P::zH, "m"},
      {"mH", &P::mH, "kg"},
      {"IHxx", &P::IHxx, "kg m^2"},
      {"IHyy", &P::IHyy, "kg m^2"},
      {"IHzz", &P::IHzz, "kg m^2"},
      {"IHxz", &P::IHxz, "kg m^2"},
      {"rF", &P::rF, "m"},
      {"mF", &P::mF, "kg"},
      {"IFxx", &P::IFxx, "kg m^2"},
      {"IFyy", &P::IFyy, "kg m^2"},
  }};
  return kFields;
}

namespace {

std::string describe(std::string_view name, double value, std::string_view allowed) {
  return std::string("model parameter '") + std::string(name) + "' = " + std::to_string(value) + ": " +
         std::string(allowed);
}

// A body's inertia tensor in the x-z plane [[Ixx, Ixz], [Ixz, Izz]] with Iyy: positive definite and each
// principal moment no larger than the sum of the other two (triangle inequality of rigid bodies).
std::optional<std::string> check_body(std::string_view body, double Ixx, double Iyy, double Izz, double Ixz) {
  const double mean = 0.5 * (Ixx + Izz);
  const double radius = std::sqrt(0.25 * (Ixx - Izz) * (Ixx - Izz) + Ixz * Ixz);
  const double I1 = mean + radius, I3 = mean - radius;
  if (!(I3 > 0.0)) {
    return std::string("inertia of body ") + std::string(body) +
           " is not positive definite in the x-z plane (check I" + std::string(body) + "xx, I" +
           std::string(body) + "zz, I" + std::string(body) + "xz)";
  }
  const double tol = 1e-12 * (I1 + Iyy);
  if (I1 > Iyy + I3 + tol || Iyy > I1 + I3 + tol || I3 > I1 + Iyy + tol) {
    return std::string("inertia of body ") + std::string(body) +
           " violates the triangle inequality of principal moments (no rigid body has it)";
  }
  return std::nullopt;
}

// The message naming the first offending parameter of p, or nothing when all are valid.
std::optional<std::string> first_problem(const BicycleParameters& p) {
  for (const auto& f : BicycleParameters::fields()) {
    const double value = p.*(f.member);
    if (!std::isfinite(value)) return describe(f.name, value, "must be a finite number");
  }
  struct Positive {
    std::string_view name;
    double value;
  };
  for (const auto& [name, value] :
       {Positive{"w", p.w}, Positive{"g", p.g}, Positive{"rR", p.rR}, Positive{"rF", p.rF},
        Positive{"mR", p.mR}, Positive{"mB", p.mB}, Positive{"mH", p.mH}, Positive{"mF", p.mF},
        Positive{"IRxx", p.IRxx}, Positive{"IRyy", p.IRyy}, Positive{"IFxx", p.IFxx},
        Positive{"IFyy", p.IFyy}, Positive{"IBxx", p.IBxx}, Positive{"IByy", p.IByy},
        Positive{"IBzz", p.IBzz}, Positive{"IHxx", p.IHxx}, Positive{"IHyy", p.IHyy},
        Positive{"IHzz", p.IHzz}}) {
    if (!(value > 0.0)) return describe(name, value, "must be > 0");
  }
  if (!(p.lambda > -kPi / 2.0 && p.lambda < kPi / 2.0))
    return describe("lambda", p.lambda, "must be in (-pi/2, pi/2) rad");
  // Wheels are axisymmetric (IRzz = IRxx): the spin moment may not exceed twice the diametral one.
  if (p.IRyy > 2.0 * p.IRxx * (1.0 + 1e-12))
    return describe("IRyy", p.IRyy, "must be <= 2 IRxx (axisymmetric wheel)");
  if (p.IFyy > 2.0 * p.IFxx * (1.0 + 1e-12))
    return describe("IFyy", p.IFyy, "must be <= 2 IFxx (axisymmetric wheel)");
  if (auto e = check_body("B", p.IBxx, p.IByy, p.IBzz, p.IBxz)) return e;
  if (auto e = check_body("H", p.IHxx, p.IHyy, p.IHzz, p.IHxz)) return e;
  return std::nullopt;
}

}  // namespace

void BicycleParameters::check() const {
  if (auto problem = first_problem(*this)) throw InvalidParameters(*problem);
}

}  // namespace bikesim::core
