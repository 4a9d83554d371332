// Damage kinetics and fracture dissipation of the composite model (see composite_kinetics.hpp).
#include "solver/materials/composite_kinetics.hpp"

#include <algorithm>
#include <cmath>

namespace sphield::solver {
namespace {

/// int_0^1 (a + (b - a) t - c)_+ dt: exact for a linear path.
double positive_part_integral(double a, double b, double c) {
  const double fa = a - c, fb = b - c;
  if (fa >= 0 && fb >= 0) return 0.5 * (fa + fb);
  if (fa <= 0 && fb <= 0) return 0.0;
  const double m = std::max(fa, fb);
  return m * m / (2.0 * std::abs(fb - fa));
}

}  // namespace

// eq (15): omega_dot = B_t (s - sigma_t)_+ + B_c (-sigma_c - s)_+, shear B_s (|s| - S)_+.
double damage_rate(const DamageKinetics& k, double s) {
  if (k.shear) return k.tensile_rate * std::max(std::abs(s) - k.tensile_threshold, 0.0);
  return k.tensile_rate * std::max(s - k.tensile_threshold, 0.0) +
         k.compressive_rate * std::max(-k.compressive_threshold - s, 0.0);
}

// eq (15) integrated exactly over dt for an effective stress linear in time.
double damage_increment(const DamageKinetics& k, double s0, double s1, double dt) {
  if (!(dt > 0)) return 0.0;
  if (k.shear) {
    // (|s| - S)_+ = (s - S)_+ + (-s - S)_+ for S >= 0.
    return k.tensile_rate * dt *
           (positive_part_integral(s0, s1, k.tensile_threshold) +
            positive_part_integral(-s0, -s1, k.tensile_threshold));
  }
  return dt * (k.tensile_rate * positive_part_integral(s0, s1, k.tensile_threshold) +
               k.compressive_rate * positive_part_integral(-s0, -s1, k.compressive_threshold));
}

// eq (14): d(omega_dot)/d(sigma) of the damage-rate term.
double damage_rate_sensitivity(const DamageKinetics& k, double s, double omega) {
  const double inv = 1.0 / std::max(1.0 - omega, 1.0 - kMaxDamage);
  if (k.shear) {
    if (std::abs(s) > k.tensile_threshold && k.tensile_rate > 0)
      return (s > 0 ? 1.0 : -1.0) * k.tensile_rate * inv;
    return 0.0;
  }
  if (s > k.tensile_threshold && k.tensile_rate > 0) return k.tensile_rate * inv;
  if (s < -k.compressive_threshold && k.compressive_rate > 0) return -k.compressive_rate * inv;
  return 0.0;
}

// eq (12): d_F = omega_dot^T A omega_dot >= 0.
double fracture_dissipation(const Mat6& onsager, const Vec6& omega_dot) {
  return omega_dot.dot(onsager * omega_dot);
}

// eq (12): the Onsager matrix A of the seed's tensor components.
Mat6 onsager_matrix(double a1111, double a2222, double a3333, double a1122, double a1133,
                    double a2233, double a1212, double a1313, double a2323) {
  Mat6 A = Mat6::Zero();
  A(0, 0) = a1111;
  A(1, 1) = a2222;
  A(2, 2) = a3333;
  A(0, 1) = A(1, 0) = a1122;
  A(0, 2) = A(2, 0) = a1133;
  A(1, 2) = A(2, 1) = a2233;
  A(3, 3) = 2.0 * a1212;
  A(4, 4) = 2.0 * a1313;
  A(5, 5) = 2.0 * a2323;
  return A;
}

}  // namespace sphield::solver
