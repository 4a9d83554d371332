#pragma once
// The two pair passes of a step, as Simulation calls them (solver/simulation.hpp):
//   gradient pass: velocity gradient (eq 21; with its correction matrix), temperature gradient
//                  and conduction; it also finds the pairs inside the kernel support and keeps
//                  them, with their kernel factors, in PairLists;
//   force pass:    accelerations and energy rates (eq 22, artificial viscosity and stress,
//                  contact), over the gradient pass's pairs.
// Each pair term is a pure per-pair kernel in its own header (solver/pair/*.hpp, README);
// pair_loop.hpp is the one loop that runs them. Each pass exists in a baseline and an AVX2 +
// FMA build (isa.hpp), chosen per call.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "solver/kernels.hpp"
#include "solver/materials/material_point.hpp"
#include "solver/neighbours.hpp"
#include "solver/pair/records.hpp"

namespace sphield::solver::pair {

/// The particle store as the passes read it: SoA arrays, real particles [0, n) then ghosts
/// [n, n_total) (mirror or periodic images of real particles, solver/ghosts.hpp).
struct Fields {
  std::size_t n = 0;
  std::size_t n_total = 0;
  const double* x[3] = {};
  const double* v[3] = {};
  const double* h = nullptr;
  const double* volume = nullptr;  // m / rho~
  const double* mass = nullptr;
  const double* density = nullptr;
  const double* sound_speed = nullptr;
  const double* pressure = nullptr;
  const double* temperature = nullptr;
  const double* conductivity = nullptr;
  const double* P[6] = {};  // sigma~ / rho~^2 (xx yy zz xy xz yz)
  const double* R[6] = {};  // artificial stress
  const std::int32_t* body = nullptr;
  const double* h0 = nullptr;            // initial smoothing length (ghosts: their source's)
  const MaterialPoint* state = nullptr;  // real particles (the hoop stress)
  const Mat3* correction = nullptr;      // force_correction: C_i, real + ghosts; else null
};

/// The run's settings the passes use, and which build runs them.
struct Settings {
  const Kernel* kernel = nullptr;
  double inv_q0 = 1;  // 1 / kernel shape at the initial spacing (artificial stress)
  int dimension = 2;
  bool axisymmetric = false;
  bool thermal = false;  // temperature gradient and conduction
  bool gradient_correction = false;
  bool artificial_stress = false;
  double alpha = 1, beta = 2;  // artificial viscosity
  bool avx2_fma = false;       // the AVX2 + FMA build (where available)
};

/// The neighbour list split at rebuilds: particle i's partners j < i in
/// indices[offsets[i], upper[i]), then j > i up to offsets[i + 1].
struct Neighbours {
  const NeighbourList* list = nullptr;
  const std::uint32_t* upper = nullptr;
};

/// The pairs the gradient pass found inside the kernel support (laid out like the neighbour
/// list: lower[i] + count[i] of them from offsets[i]), which the force pass of the same step
/// reuses: neighbour, grad-W factor, h_ij and the artificial-stress factor (W/W(dp))^4. The
/// gradient pass stores the block-boundary pairs (partner in an earlier block) first in the
/// partner's slots, ascending, then the pairs j > i. Also the passes' work arrays (kept between
/// steps, so that a step does not allocate).
struct PairLists {
  std::vector<std::uint32_t> j, count, lower, blocks;
  std::vector<double> f, h, fn;
  std::vector<GradientSums<2>> gradient_sums2;
  std::vector<GradientSums<3>> gradient_sums3;
  std::vector<ForceSums<2>> force_sums2;
  std::vector<ForceSums<3>> force_sums3;
  std::vector<KinematicRecord<2>> kinematic2;
  std::vector<KinematicRecord<3>> kinematic3;
  std::vector<ForceRecord<2>> force2;
  std::vector<ForceRecord<3>> force3;
  template <int D>
  std::vector<GradientSums<D>>& gradient_sums() {
    if constexpr (D == 3)
      return gradient_sums3;
    else
      return gradient_sums2;
  }
  template <int D>
  std::vector<ForceSums<D>>& force_sums() {
    if constexpr (D == 3)
      return force_sums3;
    else
      return force_sums2;
  }
  template <int D>
  std::vector<KinematicRecord<D>>& kinematic_records() {
    if constexpr (D == 3)
      return kinematic3;
    else
      return kinematic2;
  }
  template <int D>
  std::vector<ForceRecord<D>>& force_records() {
    if constexpr (D == 3)
      return force3;
    else
      return force2;
  }
};

/// What the gradient pass writes per real particle.
struct GradientOutput {
  Mat3* velocity_gradient = nullptr;
  Mat3* correction = nullptr;                 // C_i (force_correction), else null
  double* temperature_gradient_sq = nullptr;  // thermal runs
  double* conduction = nullptr;               // thermal runs: de/dt by conduction
};

/// What the force pass writes per real particle.
struct ForceOutput {
  double* acceleration[3] = {};
  double* energy_rate = nullptr;       // de/dt, conduction (thermal runs) included
  double* signal_speed = nullptr;      // max(2 c, max over pairs of v_sig)
  double* viscous_heating = nullptr;   // the artificial viscosity's part of energy_rate
  const double* conduction = nullptr;  // thermal runs: the gradient pass's conduction
};

/// Everything a pass reads.
struct PassInput {
  Fields fields;
  Neighbours neighbours;
  Settings settings;
};

void run_gradient_pass(const PassInput& in, PairLists& lists, const GradientOutput& out);
void run_force_pass(const PassInput& in, PairLists& lists, const ForceOutput& out);

/// Whether this build and CPU can run the AVX2 + FMA build of the passes (x86-64 with both;
/// the environment variable SPHIELD_ISA=baseline turns it off for the process).
[[nodiscard]] bool avx2_fma_available();

}  // namespace sphield::solver::pair
