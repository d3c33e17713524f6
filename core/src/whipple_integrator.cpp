#include "bikesim/core/whipple_integrator.hpp"

namespace bikesim::core {

WhippleIntegrator::WhippleIntegrator(const BicycleParameters& p, double v_mps, double dt_s, const Vector5& x0)
    : v_(v_mps), dt_(dt_s), x_(x0) {
  const StateSpace ss(p);
  disc_ = discretize_zoh(ss.A(v_mps), ss.B(), dt_s);
}

void WhippleIntegrator::step(const Vector2& u) {
  rear_ = integrate_rear_contact(rear_, v_, x_(kYaw), dt_);
  x_ = disc_.Ad * x_ + disc_.Bd * u;
}

}  // namespace bikesim::core
