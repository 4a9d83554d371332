#include "solver/detail/positive_part.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace sphield::solver {

Mat3 positive_part(const Mat3& s, int dim) {
  Mat3 out = Mat3::Zero();
  if (dim == 2) {
    const double a = s(0, 0), b = s(1, 1), c = s(0, 1);
    // Compressed material (most of an impact): both eigenvalues <= 0 (trace <= 0, det >= 0),
    // decided without the square root.
    if (a + b <= 0 && a * b - c * c >= 0) return out;
    const double mean = 0.5 * (a + b), half_diff = 0.5 * (a - b);
    const double rad = std::sqrt(half_diff * half_diff + c * c);
    const double l1 = mean + rad, l2 = mean - rad;
    if (l2 >= 0) {  // both non-negative: the tensor itself
      out.topLeftCorner<2, 2>() = s.topLeftCorner<2, 2>();
      return out;
    }
    if (l1 <= 0) return out;
    // Only l1 > 0: l1 n n^T with n the unit eigenvector of l1 (rad > 0 here since l1 > l2).
    const double n00 = (a - l2) / (l1 - l2), n11 = (b - l2) / (l1 - l2), n01 = c / (l1 - l2);
    out(0, 0) = l1 * n00;
    out(1, 1) = l1 * n11;
    out(0, 1) = out(1, 0) = l1 * n01;
    return out;
  }
  // Negative semi-definite (every principal minor of -s >= 0): nothing positive, no eigensolver.
  const double m01 = s(0, 0) * s(1, 1) - s(0, 1) * s(0, 1),
               m02 = s(0, 0) * s(2, 2) - s(0, 2) * s(0, 2);
  const double m12 = s(1, 1) * s(2, 2) - s(1, 2) * s(1, 2);
  if (s(0, 0) <= 0 && s(1, 1) <= 0 && s(2, 2) <= 0 && m01 >= 0 && m02 >= 0 && m12 >= 0 &&
      s.determinant() <= 0)
    return out;
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(s);
  for (int k = 0; k < 3; ++k) {
    if (es.eigenvalues()(k) > 0)
      out += es.eigenvalues()(k) * es.eigenvectors().col(k) * es.eigenvectors().col(k).transpose();
  }
  return out;
}

}  // namespace sphield::solver
