#include "bikesim/core/discretization.hpp"

#include <Eigen/LU>
#include <array>
#include <cmath>

namespace bikesim::core {

namespace {

// Pade coefficients b_0..b_m and the theta_m bounds of Higham (2005), Table 2.3 / eq. 2.4.
constexpr std::array<double, 4> kB3{120., 60., 12., 1.};
constexpr std::array<double, 6> kB5{30240., 15120., 3360., 420., 30., 1.};
constexpr std::array<double, 8> kB7{17297280., 8648640., 1995840., 277200., 25200., 1512., 56., 1.};
constexpr std::array<double, 10> kB9{17643225600., 8821612800., 2075673600., 302702400., 30270240.,
                                     2162160.,     110880.,     3960.,       90.,        1.};
constexpr std::array<double, 14> kB13{64764752532480000.,
                                      32382376266240000.,
                                      7771770303897600.,
                                      1187353796428800.,
                                      129060195264000.,
                                      10559470521600.,
                                      670442572800.,
                                      33522128640.,
                                      1323241920.,
                                      40840800.,
                                      960960.,
                                      16380.,
                                      182.,
                                      1.};
constexpr double kTheta3 = 1.495585217958292e-2;
constexpr double kTheta5 = 2.539398330063230e-1;
constexpr double kTheta7 = 9.504178996162932e-1;
constexpr double kTheta9 = 2.097847961257068e0;
constexpr double kTheta13 = 5.371920351148152e0;

// r_m(X) = (V - U)^-1 (V + U) with U the odd and V the even part of the numerator polynomial.
template <std::size_t N>
Matrix7 pade_low_degree(const Matrix7& X, const std::array<double, N>& b) {
  const Matrix7 I = Matrix7::Identity();
  const Matrix7 X2 = X * X;
  Matrix7 power = I;  // X^(2j)
  Matrix7 u = Matrix7::Zero(), v = Matrix7::Zero();
  for (std::size_t k = 0; k + 1 < N; k += 2) {
    v += b[k] * power;
    u += b[k + 1] * power;
    power = power * X2;
  }
  const Matrix7 U = X * u;
  return (v - U).partialPivLu().solve(v + U);
}

Matrix7 pade13(const Matrix7& X) {
  const auto& b = kB13;
  const Matrix7 I = Matrix7::Identity();
  const Matrix7 X2 = X * X, X4 = X2 * X2, X6 = X4 * X2;
  const Matrix7 U =
      X * (X6 * (b[13] * X6 + b[11] * X4 + b[9] * X2) + b[7] * X6 + b[5] * X4 + b[3] * X2 + b[1] * I);
  const Matrix7 V = X6 * (b[12] * X6 + b[10] * X4 + b[8] * X2) + b[6] * X6 + b[4] * X4 + b[2] * X2 + b[0] * I;
  return (V - U).partialPivLu().solve(V + U);
}

}  // namespace

Matrix7 matrix_exponential(const Matrix7& X) {
  const double norm1 = X.cwiseAbs().colwise().sum().maxCoeff();
  if (norm1 <= kTheta3) return pade_low_degree(X, kB3);
  if (norm1 <= kTheta5) return pade_low_degree(X, kB5);
  if (norm1 <= kTheta7) return pade_low_degree(X, kB7);
  if (norm1 <= kTheta9) return pade_low_degree(X, kB9);
  // Scaling and squaring: exp(X) = exp(X / 2^s)^(2^s) with ||X / 2^s||_1 <= theta_13.
  const int s = std::max(0, static_cast<int>(std::ceil(std::log2(norm1 / kTheta13))));
  Matrix7 R = pade13(X / std::ldexp(1.0, s));
  for (int i = 0; i < s; ++i) R = R * R;
  return R;
}

DiscreteSystem discretize_zoh(const Matrix5& A, const Matrix5x2& B, double dt) {
  Matrix7 augmented = Matrix7::Zero();
  augmented.topLeftCorner<5, 5>() = A * dt;
  augmented.topRightCorner<5, 2>() = B * dt;
  const Matrix7 E = matrix_exponential(augmented);
  return {E.topLeftCorner<5, 5>(), E.topRightCorner<5, 2>()};
}

}  // namespace bikesim::core
