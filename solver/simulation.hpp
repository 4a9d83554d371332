#pragma once
// The SPH solver core (seed section 3, eqs 17-22), updated-Lagrangian, for 2-D planar (plane
// strain), 2-D axisymmetric and 3-D runs with several bodies and materials.
//
// Discrete equations (i home particle, j neighbour, grad = grad_i W_ij, h_ij = (h_i + h_j)/2):
//   velocity gradient (eq 21)  L_i   = sum_j V_j (v_j - v_i) (x) grad
//   continuity                 drho/dt = -rho_i tr(L_i)
//   momentum (eq 22)           dv_i/dt = sum_j m_j (P_i + P_j - Pi_ij I + f_ij^n (R_i + R_j)) .
//   grad energy                     de_i/dt = -sum_j m_j (P_i - Pi_ij I / 2 + f_ij^n (R_i + R_j) /
//   2) : (v_ij (x) grad)
// with P = sigma / rho^2 (tension positive), Pi_ij Monaghan's artificial viscosity, R the
// Gray-Monaghan-Swift (2001) artificial stress, f_ij = W(r_ij)/W(dp). The energy equation is the
// exact partner of the momentum equation, so total energy is conserved to time-integration error.
//
// Axisymmetric runs (x = r >= 0, y = z axis) use the ring-mass formulation (Petschek & Libersky
// 1993; Garcia-Senz et al. 2009): the 2-D kernel in the (r, z) half plane with m = ring mass,
// the generalised density rho~ = 2 pi r rho and stress sigma~ = 2 pi r sigma in the pair sums,
// plus the hoop terms L_tt = v_r / r, a_r += -sigma_tt / (rho r), de/dt += sigma_tt v_r / (rho r).
// The axis is handled by mirror (ghost) particles across r = 0, which keeps every pair sum
// regular; particles sit at r >= dx/2. Axial momentum is conserved exactly. 3-D symmetry planes
// (x = 0, y = 0) use the same mirror ghosts.
//
// Bodies interact through contact: between particles of different bodies only compressive
// pressure is exchanged (no tension, no shear), so separating bodies do not stick.
//
// Time integration: kick-drift-kick leapfrog (velocity Verlet); the stress, density and h are
// advanced with the velocity gradient at the new positions. One step = two neighbour passes
// (gradients, then forces). dt = cfl * min_i h_i / v_sig,i with Monaghan's signal velocity,
// and dt <= cfl * sqrt(h_i / |a_i|).
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "core/case.hpp"
#include "core/particle_set.hpp"
#include "solver/ghosts.hpp"
#include "solver/kernels.hpp"
#include "solver/materials/material_library.hpp"
#include "solver/neighbours.hpp"
#include "solver/pair/pair_passes.hpp"
#include "solver/thread_governor.hpp"

namespace sphield::solver {

struct EnergyBudget {
  double kinetic = 0;   // J (planar: per metre of depth)
  double internal = 0;  // J
  [[nodiscard]] double total() const { return kinetic + internal; }
};

class Simulation {
 public:
  /// Sets up a run from a case and its layout (materials from case.materials_dir).
  Simulation(const core::Case& c, const core::ParticleSet& layout);

  /// Restores the exact state of a checkpoint written by write_checkpoint().
  static Simulation from_checkpoint(const core::Case& c, const std::filesystem::path& checkpoint);

  /// Advances one time step of size min(dt_next(), limit). Returns the dt taken.
  double step(double limit = 1e300);

  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::uint64_t steps() const { return step_; }
  [[nodiscard]] double dt_next() const { return dt_; }
  [[nodiscard]] std::size_t size() const { return n_; }
  [[nodiscard]] int dimension() const { return dim_; }
  [[nodiscard]] bool axisymmetric() const { return axi_; }
  [[nodiscard]] double mean_neighbours() const;
  /// Each real particle's neighbour-list length at the last build (the candidates the pair
  /// passes test).
  [[nodiscard]] std::vector<std::uint32_t> neighbour_counts() const;
  /// Neighbour-list rebuilds (with re-sorting) so far in this process.
  [[nodiscard]] std::uint64_t neighbour_rebuilds() const { return rebuilds_; }
  /// Lets the run choose its OpenMP team size step by step, up to max_threads, from measured
  /// speed (solver/thread_governor.hpp: a loaded machine can make 2 threads slower than 1); the
  /// results do not depend on it. Off (the team is omp_get_max_threads()) unless called.
  void adapt_threads(int max_threads);
  /// The governor's state: team size now, probes made, probes that won.
  [[nodiscard]] int team_size() const;
  [[nodiscard]] int thread_probes() const { return governor_ ? governor_->probes() : 0; }
  [[nodiscard]] int thread_switches() const { return governor_ ? governor_->switches() : 0; }
  /// Check, for tests: with it on, each step counts the pairs inside the kernel support
  /// (|x_ij| < 2 h_ij at the positions and smoothing lengths its pair passes use) that its
  /// neighbour list lacks, by a search with one radius over all particles.
  void verify_neighbour_lists(bool on) { verify_neighbours_ = on; }
  [[nodiscard]] std::uint64_t neighbour_pairs_missed() const { return pairs_missed_; }
  /// solver.skip_resting_bodies (solver/simulation_resting.cpp): the particles of bodies still
  /// at rest as the run began, left out of the pair passes at the last rebuild, and the
  /// particle-steps so left out in this process.
  [[nodiscard]] std::size_t resting_particles() const { return resting_particles_; }
  [[nodiscard]] std::uint64_t resting_particle_steps() const { return resting_particle_steps_; }
  /// Whether particle i (current order; ghosts included) belongs to a resting body.
  [[nodiscard]] bool resting(std::size_t i) const;

  [[nodiscard]] EnergyBudget energy() const;
  /// Total linear momentum (kg m/s); axisymmetric: only the axial (y) component is meaningful.
  [[nodiscard]] Vec3 momentum() const;

  /// Problems that make the run unusable (NaN, negative density, dt collapse), or nothing.
  [[nodiscard]] std::optional<std::string> health() const;

  /// The particles with every field, in the layout's order (particle ids), at time().
  [[nodiscard]] core::ParticleSet snapshot() const;

  void write_checkpoint(const std::filesystem::path& file) const;

  /// The next step re-sorts the particles and rebuilds the neighbour list (done after every
  /// checkpoint so that a restarted run and the uninterrupted one take identical steps).
  void request_resort() { force_rebuild_ = true; }

  /// Periodic boundary along x in [lo, hi) (planar runs; verification problems such as Sod).
  void set_periodic_x(double lo, double hi);
  /// Holds particles (by layout index) fixed in place: a clamp (oscillating plate test). With
  /// mirror_of (one layout index per fixed particle, -1 for none), a fixed particle takes the
  /// negated velocity of its source for each step's rates: the antisymmetric image of the body
  /// across the clamped face, so the velocity interpolates to zero there and the strain (and
  /// so the bending moment) carries on across it, as at a rigid wall. Otherwise velocity 0.
  void fix_particles(const std::vector<std::int32_t>& layout_ids,
                     const std::vector<std::int32_t>& mirror_of = {});

  /// Run bookkeeping saved with checkpoints (initial energy and momentum, output counters).
  std::map<std::string, double> run_info;

  // Access for tests and diagnostics (current, sorted order).
  [[nodiscard]] const std::vector<double>& coordinate(int d) const { return x_[d]; }
  [[nodiscard]] const std::vector<double>& velocity(int d) const { return v_[d]; }
  [[nodiscard]] const std::vector<MaterialPoint>& states() const { return state_; }
  [[nodiscard]] const std::vector<std::int32_t>& bodies() const { return body_; }
  [[nodiscard]] const std::vector<std::int32_t>& ids() const { return id_; }
  [[nodiscard]] const std::vector<double>& masses() const { return m_; }
  [[nodiscard]] const core::Case& case_definition() const { return case_; }
  /// The boundaries and the ghosts of the current neighbour list (indices size() and up).
  [[nodiscard]] const Ghosts& ghosts() const { return ghosts_; }

  /// Whether this build and CPU can run the AVX2 + FMA build of the pair passes (x86-64 with
  /// both; the environment variable SPHIELD_ISA=baseline turns it off for a run).
  [[nodiscard]] static bool fma_passes_available();
  /// Chooses the pair passes' build (false: baseline x86-64); true is ignored where unavailable.
  /// The two agree to round-off (fused multiply-adds), not bit for bit.
  void use_fma_passes(bool on) { fma_ = on && fma_passes_available(); }
  [[nodiscard]] bool fma_passes() const { return fma_; }

 private:
  // The particle fields' declaration and the operations that iterate it (sizing, re-sorting,
  // ghosts, snapshots, checkpoints): solver/particle_fields.hpp.
  friend struct ParticleFields;
  Simulation() = default;
  void initialise_derived();
  void rebuild_neighbours();
  void make_ghosts();
  void refresh_ghost_kinematics();
  void refresh_ghost_stress();
  void update_materials(double dt);
  void compute_initial_rates();
  // The two pair passes of a step (solver/pair/pair_passes.hpp), over this particle store.
  [[nodiscard]] pair::PassInput pair_pass_input() const;
  void run_gradient_pass();
  void run_force_pass();
  void hourglass_pass();
  void compute_dt();
  /// An upper bound on how much closer any two particles (ghosts included) have come since the
  /// neighbour list was built, from the displacements' largest norm and bounding box.
  [[nodiscard]] double max_relative_displacement(double max_disp2, const double lo[3],
                                                 const double hi[3]) const;
  /// The step particle i allows before the CFL factor: min(h / v_sig, sqrt(h / |a|)).
  [[nodiscard]] double particle_dt(std::size_t i) const;
  void permute(const std::vector<std::uint32_t>& order);
  void apply_fixed();
  void apply_mirror_velocities();
  std::vector<std::uint8_t> fixed_;  // per real particle; empty when none is fixed
  std::vector<std::int32_t>
      fixed_mirror_by_id_;  // by layout id: mirror source, -1 none; empty: none

  core::Case case_;
  core::ParticleSet layout_meta_;  // names, case text, dimension (no particle data)
  int dim_ = 2;
  bool axi_ = false;
  Ghosts ghosts_;  // mirror planes, periodic boundary, the ghosts of the current list
  std::optional<Kernel> kernel_;
  std::vector<Material> body_material_;  // by body id
  bool thermal_ = false;
  bool fma_ = fma_passes_available();  // run the AVX2 + FMA build of the pair passes
  double q0_shape_ = 1;                // kernel shape at the initial spacing (artificial stress)

  std::size_t n_ = 0;        // real particles
  std::size_t n_total_ = 0;  // real + ghosts
  // The particle fields (SoA, one vector per component), each declared with its unit, role,
  // ghosts and datasets in solver/particle_fields.hpp; in the ghosted ones, indices >= n_ are
  // ghosts (images of real particles, ghosts_).
  std::vector<double> x_[3], v_[3], a_[3], x_build_[3];
  std::vector<double> m_, h_, h0_, rho_, e_, de_, visc_heat_, cs_, vol_, temp_, kappa_, p_;
  std::vector<double> rho_init_;        // layout density (the density floor's reference)
  double density_floor_factor_ = 0.25;  // (h0 / h_max)^d
  std::vector<double> P_[6], R_[6];     // sigma~/rho~^2 and artificial stress (xx yy zz xy xz yz)
  std::vector<std::int32_t> body_, material_, id_;
  std::vector<std::uint8_t> failed_;
  std::vector<MaterialPoint> state_;  // real particles
  std::vector<Mat3> L_;               // velocity gradient (real)
  // solver.hourglass_stiffness > 0 only: the layout positions (reference configuration) and the
  // deformation gradient since then (real particles), and each body's shear modulus.
  std::vector<double> X0_[3];
  std::vector<Mat3> F_;
  std::vector<double> body_shear_;
  std::vector<Mat3> corr_;  // force_correction: C_i (corrected grad = C_i grad W), real + ghosts
  std::vector<double> cond_, grad_t2_, vsig_;
  NeighbourList nbr_;
  // Each particle's list is split at rebuilds into partners j < i, then j > i (from
  // nbr_upper_[i]); the pair passes (solver/pair/pair_loop.hpp) rely on it.
  std::vector<std::uint32_t> nbr_upper_;
  // The pairs the gradient pass found inside the kernel support (the force pass of the same
  // step reuses them) and the passes' work arrays.
  pair::PairLists pair_lists_;
  std::vector<double> a_old_[3];
  // permute()'s work arrays, one per element type of the particle fields.
  std::tuple<std::vector<double>, std::vector<std::int32_t>, std::vector<std::uint8_t>,
             std::vector<MaterialPoint>, std::vector<Mat3>>
      permute_scratch_;
  std::uint64_t rebuilds_ = 0;
  double list_radius_ = 0;     // the largest pair radius of the last build
  std::vector<double> reach_;  // each particle's reach at the last build (solver/neighbours.hpp)
  std::optional<ThreadGovernor> governor_;
  bool verify_neighbours_ = false;
  std::uint64_t pairs_missed_ = 0;
  [[nodiscard]] std::uint64_t count_missing_pairs() const;
  bool force_rebuild_ = true;
  // solver.skip_resting_bodies: per body, whether it rests (empty: none does). Decided from
  // the rates of compute_initial_rates() or of a checkpoint; a resting body's particles get
  // empty lists at each rebuild until it wakes, which it does for good
  // (solver/simulation_resting.cpp).
  std::vector<std::uint8_t> body_resting_;
  std::vector<double> body_rest_sound_speed_;  // by body: the sound speed of its state at rest
  std::size_t resting_particles_ = 0;
  std::uint64_t resting_particle_steps_ = 0;
  std::vector<std::uint32_t> trimmed_offsets_, trimmed_indices_;  // trim_resting_lists' work
  std::vector<std::uint8_t> resting_mask_;  // per real particle, for the list build
  void find_resting_bodies();
  void trim_resting_lists();
  /// The resting particles (real), as the list build's skip mask.
  [[nodiscard]] const std::uint8_t* resting_mask();
  /// Wakes every resting body that a particle not at rest lists (real or ghost partner);
  /// whether any woke.
  [[nodiscard]] bool wake_touched_bodies();

  double time_ = 0;
  std::uint64_t step_ = 0;
  double dt_ = 0;
};

}  // namespace sphield::solver
