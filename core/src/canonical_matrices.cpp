#include "bikesim/core/canonical_matrices.hpp"

#include <cmath>

namespace bikesim::core {

// Meijaard et al. (2007), Appendix A, eq. A1-A29. Variable names follow the paper.
CanonicalMatrices canonical_matrices(const BicycleParameters& p) {
  const double sl = std::sin(p.lambda), cl = std::cos(p.lambda);
  const double IRzz = p.IRxx, IFzz = p.IFxx;  // axisymmetric wheels

  // Whole bicycle T (A1-A6).
  const double mT = p.mR + p.mB + p.mH + p.mF;
  const double xT = (p.xB * p.mB + p.xH * p.mH + p.w * p.mF) / mT;
  const double zT = (-p.rR * p.mR + p.zB * p.mB + p.zH * p.mH - p.rF * p.mF) / mT;
  const double ITxx = p.IRxx + p.IBxx + p.IHxx + p.IFxx + p.mR * p.rR * p.rR + p.mB * p.zB * p.zB +
                      p.mH * p.zH * p.zH + p.mF * p.rF * p.rF;
  const double ITxz = p.IBxz + p.IHxz - p.mB * p.xB * p.zB - p.mH * p.xH * p.zH + p.mF * p.w * p.rF;
  const double ITzz =
      IRzz + p.IBzz + p.IHzz + IFzz + p.mB * p.xB * p.xB + p.mH * p.xH * p.xH + p.mF * p.w * p.w;

  // Front assembly A = H + F (A7-A12).
  const double mA = p.mH + p.mF;
  const double xA = (p.xH * p.mH + p.w * p.mF) / mA;
  const double zA = (p.zH * p.mH - p.rF * p.mF) / mA;
  const double IAxx = p.IHxx + p.IFxx + p.mH * (p.zH - zA) * (p.zH - zA) + p.mF * (p.rF + zA) * (p.rF + zA);
  const double IAxz = p.IHxz - p.mH * (p.xH - xA) * (p.zH - zA) + p.mF * (p.w - xA) * (p.rF + zA);
  const double IAzz = p.IHzz + IFzz + p.mH * (p.xH - xA) * (p.xH - xA) + p.mF * (p.w - xA) * (p.w - xA);

  // Front assembly about the steer axis (A13-A16).
  const double uA = (xA - p.w - p.c) * cl - zA * sl;
  const double IAll = mA * uA * uA + IAxx * sl * sl + 2.0 * IAxz * sl * cl + IAzz * cl * cl;
  const double IAlx = -mA * uA * zA + IAxx * sl + IAxz * cl;
  const double IAlz = mA * uA * xA + IAxz * sl + IAzz * cl;

  // A17-A21.
  const double mu = p.c / p.w * cl;
  const double SR = p.IRyy / p.rR, SF = p.IFyy / p.rF, ST = SR + SF;
  const double SA = mA * uA + mu * mT * xT;

  CanonicalMatrices m;
  m.M << ITxx, IAlx + mu * ITxz,  // A22
      IAlx + mu * ITxz, IAll + 2.0 * mu * IAlz + mu * mu * ITzz;
  m.K0 << mT * zT, -SA,  // A23-A24
      -SA, -SA * sl;
  m.K2 << 0.0, (ST - mT * zT) / p.w * cl,  // A25-A26
      0.0, (SA + SF * sl) / p.w * cl;
  m.C1 << 0.0, mu * ST + SF * cl + ITxz / p.w * cl - mu * mT * zT,  // A27-A29
      -(mu * ST + SF * cl), IAlz / p.w * cl + mu * (SA + ITzz / p.w * cl);
  return m;
}

}  // namespace bikesim::core
