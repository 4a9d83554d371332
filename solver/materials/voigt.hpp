#pragma once
// Voigt algebra of the composite model (composite_damage.hpp): symmetric tensors as 6-vectors in
// the order (11, 22, 33, 12, 13, 23), stresses without and strains with the factor 2 on shear
// (engineering strains), so that sigma = C eps with C a symmetric 6x6 stiffness; rotations of
// such stiffnesses and their definiteness (in Mandel form, where the Voigt matrix is weighted so
// that its eigenvalues are those of the fourth-order tensor).
#include <Eigen/Core>

#include "solver/materials/material_point.hpp"

namespace sphield::solver {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Voigt vector <-> symmetric tensor (stress convention: no factor 2 on shear).
[[nodiscard]] Vec6 to_voigt_stress(const Mat3& s);
[[nodiscard]] Mat3 from_voigt_stress(const Vec6& v);
/// Strain convention: engineering shear (2 eps_ij).
[[nodiscard]] Vec6 to_voigt_strain(const Mat3& e);
[[nodiscard]] Mat3 from_voigt_strain(const Vec6& v);

/// Rotation about z (axis 3) by angle (rad).
[[nodiscard]] Mat3 rotation_about_z(double angle);
/// Stiffness of a medium whose material axes are turned by R (columns: material axes in the
/// new frame): sigma' = R sigma(R^T eps' R) R^T.
[[nodiscard]] Mat6 rotate_stiffness(const Mat6& C, const Mat3& R);

/// Voigt (engineering strain) stiffness -> the symmetric Mandel matrix (shear rows and columns
/// weighted by sqrt 2), whose eigenvalues bound every wave modulus n.C.n.
[[nodiscard]] Mat6 mandel(const Mat6& C);
/// Whether the Voigt stiffness (or compliance) C is symmetric positive definite.
[[nodiscard]] bool positive_definite(const Mat6& C);
/// The smallest eigenvalue of the symmetric part of A.
[[nodiscard]] double min_eigenvalue(const Mat6& A);

}  // namespace sphield::solver
