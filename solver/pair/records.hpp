#pragma once
// Packed copies of the per-particle fields that the pair passes read from each neighbour, and
// the per-particle sums they add into.
// The passes visit neighbours in list order and gather a dozen fields from each; one array per
// field costs one cache line per field and neighbour, one record per particle (filled once per
// pass, in parallel) costs one or two. The SoA arrays stay the particle store; these are caches.
#include <cstdint>

namespace sphield::solver::pair {

/// Symmetric D x D tensor components: 2-D xx yy xy, 3-D xx yy zz xy xz yz.
template <int D>
inline constexpr int sym_components = D == 3 ? 6 : 3;
/// Component (a, b) of a symmetric tensor in that order.
template <int D>
constexpr int sym_index(int a, int b) {
  if (a == b) return a;
  if constexpr (D == 2)
    return 2;
  else
    return a + b + 2;  // (0,1) -> 3 xy, (0,2) -> 4 xz, (1,2) -> 5 yz
}

/// What the gradient pass reads from a neighbour (positions, velocities, h, volume).
template <int D>
struct KinematicRecord {
  double x[D];
  double v[D];
  double h;
  double volume;
};

/// What the force pass reads from a particle: kinematics, m, rho, c, P = sigma~/rho~^2 and the
/// artificial stress R (sym_index order), and its contact pressure term (contact.hpp).
template <int D>
struct ForceRecord {
  double x[D];
  double v[D];
  double mass;
  double density;
  double sound_speed;
  double P[sym_components<D>];
  double R[sym_components<D>];
  double contact_pressure;
  std::int32_t body;
  std::int32_t has_artificial_stress;  // R != 0 (a pair with R_i = R_j = 0 skips the term)
};

// The pair passes visit each pair once, from its lower index (pair_loop.hpp): the contributions
// to the partner are added into these per-particle sums, which the partner then completes with
// its own pairs.

/// Sums of the gradient pass: sum_j V_j v_ji (x) grad, the correction matrix B, the
/// temperature gradient and the conduction heating.
template <int D>
struct GradientSums {
  double L[D][D];
  double B[D][D];
  double temperature_gradient[D];
  double conduction;
};

/// Sums of the force pass: acceleration, de/dt, the artificial viscosity's part of de/dt (its
/// heating: the shock's entropy) and the largest pair signal speed.
template <int D>
struct ForceSums {
  double acc[D];
  double de;
  double visc_heat;
  double vsig;
};

}  // namespace sphield::solver::pair
