// Ply elasticity and laminate homogenisation of the composite model (see laminate.hpp).
#include "solver/materials/laminate.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <stdexcept>

namespace sphield::solver {

// eq (9): the orthotropic compliance, in 3-D.
Mat6 orthotropic_compliance(const OrthotropicElasticity& e) {
  Mat6 S = Mat6::Zero();
  S(0, 0) = 1.0 / e.young_1;
  S(1, 1) = 1.0 / e.young_2;
  S(2, 2) = 1.0 / e.young_3;
  S(0, 1) = S(1, 0) = -e.poisson_12 / e.young_1;
  S(0, 2) = S(2, 0) = -e.poisson_13 / e.young_1;
  S(1, 2) = S(2, 1) = -e.poisson_23 / e.young_2;
  S(3, 3) = 1.0 / e.shear_12;
  S(4, 4) = 1.0 / e.shear_13;
  S(5, 5) = 1.0 / e.shear_23;
  return S;
}

Mat6 orthotropic_stiffness(const OrthotropicElasticity& e) {
  const double moduli[] = {e.young_1, e.young_2, e.young_3, e.shear_12, e.shear_13, e.shear_23};
  for (double m : moduli) {
    if (!(m > 0)) throw std::invalid_argument("orthotropic elasticity: every modulus must be > 0");
  }
  const Mat6 S = orthotropic_compliance(e);
  if (!positive_definite(S)) {
    throw std::invalid_argument(
        "orthotropic elasticity: the compliance is not positive definite (Poisson's ratios too "
        "large "
        "for the moduli: need nu_ij^2 < E_i/E_j and det > 0)");
  }
  Mat6 C = S.inverse();
  return 0.5 * (C + C.transpose());
}

Mat6 laminate_stiffness(const Mat6& ply, const std::vector<double>& ply_angles_rad) {
  if (ply_angles_rad.empty()) throw std::invalid_argument("laminate_stiffness: no plies");
  // In-plane components I = (11, 22, 12) are uniform through the plies as strains, the
  // out-of-plane ones O = (33, 13, 23) as stresses: average the mixed matrix H, [s_I; e_O] = H
  // [e_I; s_O].
  const std::array<int, 3> I{0, 1, 3}, O{2, 4, 5};
  using Mat3x3 = Eigen::Matrix3d;
  auto block = [](const Mat6& C, const std::array<int, 3>& r, const std::array<int, 3>& c) {
    Mat3x3 b;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        b(i, j) = C(r[static_cast<std::size_t>(i)], c[static_cast<std::size_t>(j)]);
    return b;
  };
  Mat3x3 hII = Mat3x3::Zero(), hIO = Mat3x3::Zero(), hOI = Mat3x3::Zero(), hOO = Mat3x3::Zero();
  for (double a : ply_angles_rad) {
    const Mat6 C = rotate_stiffness(ply, rotation_about_z(a));
    const Mat3x3 cII = block(C, I, I), cIO = block(C, I, O), cOI = block(C, O, I),
                 cOO = block(C, O, O);
    const Mat3x3 cOOinv = cOO.inverse();
    hII += cII - cIO * cOOinv * cOI;
    hIO += cIO * cOOinv;
    hOI += -cOOinv * cOI;
    hOO += cOOinv;
  }
  const double n = static_cast<double>(ply_angles_rad.size());
  hII /= n;
  hIO /= n;
  hOI /= n;
  hOO /= n;
  const Mat3x3 cOO = hOO.inverse();
  const Mat3x3 cOI = -cOO * hOI;
  const Mat3x3 cIO = hIO * cOO;
  const Mat3x3 cII = hII - hIO * cOO * hOI;
  Mat6 out = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const auto ii = static_cast<std::size_t>(i), jj = static_cast<std::size_t>(j);
      out(I[ii], I[jj]) = cII(i, j);
      out(I[ii], O[jj]) = cIO(i, j);
      out(O[ii], I[jj]) = cOI(i, j);
      out(O[ii], O[jj]) = cOO(i, j);
    }
  }
  return 0.5 * (out + out.transpose());
}

std::vector<double> ply_angles(Stacking s) {
  const double q = std::acos(-1.0) / 4.0;
  switch (s) {
    case Stacking::unidirectional:
      return {0.0};
    case Stacking::cross_ply:
      return {0.0, 2.0 * q};
    case Stacking::quasi_isotropic:
      return {0.0, q, -q, 2.0 * q};
  }
  return {0.0};
}

}  // namespace sphield::solver
