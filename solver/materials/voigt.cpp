// Voigt algebra of the composite model (see voigt.hpp).
#include "solver/materials/voigt.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>

namespace sphield::solver {
namespace {

constexpr std::array<int, 6> kVoigtI{0, 1, 2, 0, 0, 1};
constexpr std::array<int, 6> kVoigtJ{0, 1, 2, 1, 2, 2};

}  // namespace

Vec6 to_voigt_stress(const Mat3& s) {
  Vec6 v;
  for (int k = 0; k < 6; ++k) v(k) = 0.5 * (s(kVoigtI[k], kVoigtJ[k]) + s(kVoigtJ[k], kVoigtI[k]));
  return v;
}

Mat3 from_voigt_stress(const Vec6& v) {
  Mat3 s;
  // clang-format off
  s << v(0), v(3), v(4),
       v(3), v(1), v(5),
       v(4), v(5), v(2);
  // clang-format on
  return s;
}

Vec6 to_voigt_strain(const Mat3& e) {
  Vec6 v;
  for (int k = 0; k < 6; ++k) {
    const double sym = 0.5 * (e(kVoigtI[k], kVoigtJ[k]) + e(kVoigtJ[k], kVoigtI[k]));
    v(k) = k < 3 ? sym : 2.0 * sym;
  }
  return v;
}

Mat3 from_voigt_strain(const Vec6& v) {
  Mat3 e;
  // clang-format off
  e << v(0), 0.5 * v(3), 0.5 * v(4),
       0.5 * v(3), v(1), 0.5 * v(5),
       0.5 * v(4), 0.5 * v(5), v(2);
  // clang-format on
  return e;
}

Mat3 rotation_about_z(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Mat3 R;
  // clang-format off
  R << c, -s, 0,
       s, c, 0,
       0, 0, 1;
  // clang-format on
  return R;
}

Mat6 rotate_stiffness(const Mat6& C, const Mat3& R) {
  Mat6 out;
  for (int j = 0; j < 6; ++j) {
    Vec6 unit = Vec6::Zero();
    unit(j) = 1.0;
    const Mat3 eps_new = from_voigt_strain(unit);
    const Mat3 eps_mat = R.transpose() * eps_new * R;
    const Mat3 sig_mat = from_voigt_stress(C * to_voigt_strain(eps_mat));
    out.col(j) = to_voigt_stress(R * sig_mat * R.transpose());
  }
  return 0.5 * (out + out.transpose());
}

Mat6 mandel(const Mat6& C) {
  Vec6 w;
  w << 1, 1, 1, std::sqrt(2.0), std::sqrt(2.0), std::sqrt(2.0);
  return w.asDiagonal() * C * w.asDiagonal();
}

bool positive_definite(const Mat6& C) {
  const Mat6 m = mandel(C);
  if (!m.isApprox(m.transpose(), 1e-9)) return false;
  Eigen::SelfAdjointEigenSolver<Mat6> es(0.5 * (m + m.transpose()));
  return es.eigenvalues().minCoeff() > 0;
}

double min_eigenvalue(const Mat6& A) {
  Eigen::SelfAdjointEigenSolver<Mat6> es(0.5 * (A + A.transpose()));
  return es.eigenvalues().minCoeff();
}

}  // namespace sphield::solver
