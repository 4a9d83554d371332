#include "solver/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string_view>

#include "core/input_error.hpp"
#include "core/particle_file.hpp"
#include "solver/detail/checkpoint_io.hpp"
#include "solver/particle_fields.hpp"

namespace sphield::solver {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

double model_conductivity(const Material& m) {
  return std::visit([](const auto& model) { return model.thermal_conductivity(); }, m.model);
}

/// The initial shear modulus of a material (composite: the in-plane G12 of its equivalent
/// medium), the scale of the hourglass springs.
double model_shear_modulus(const Material& m) {
  return std::visit(
      [](const auto& model) {
        using T = std::decay_t<decltype(model)>;
        if constexpr (std::is_same_v<T, CompositeDamageModel>)
          return model.params().stiffness(3, 3);
        else
          return model.params().shear_modulus;
      },
      m.model);
}

}  // namespace

Simulation::Simulation(const core::Case& c, const core::ParticleSet& layout) : case_(c) {
  layout.check_consistent();
  layout_meta_.dimension = layout.dimension;
  layout_meta_.case_toml = c.resolved_toml.empty() ? layout.case_toml : c.resolved_toml;
  layout_meta_.body_names = layout.body_names;
  layout_meta_.material_names = layout.material_names;
  layout_meta_.spacing_m = layout.spacing_m;
  if (layout.dimension != c.dimension) {
    throw core::InputError(
        fmt::format("layout dimension '{}' does not match the case's case.dimension = '{}'",
                    core::to_string(layout.dimension), core::to_string(c.dimension)));
  }
  n_ = layout.size();
  if (n_ == 0) throw core::InputError("layout holds no particles");
  ParticleFields::load_layout(*this, layout);  // every field: sized, and read if in the layout
  for (std::size_t i = 0; i < n_; ++i) {
    id_[i] = static_cast<std::int32_t>(i);
    state_[i].density = rho_[i];
    state_[i].temperature = c.solver.initial_temperature_k;
  }
  // The temperature carried by a layout (e.g. a restart from a snapshot).
  if (auto it = layout.scalars.find("temperature"); it != layout.scalars.end())
    for (std::size_t i = 0; i < n_; ++i) state_[i].temperature = it->second[i];
  if (!F_.empty()) F_.assign(n_, Mat3::Identity());  // the layout is the reference (X0_)
  initialise_derived();
  compute_initial_rates();
}

void Simulation::initialise_derived() {
  dim_ = core::spatial_dimension(case_.dimension);
  axi_ = case_.dimension == core::Dimension::axisymmetric;
  ghosts_.set_mirrors(axi_ || case_.symmetry != core::Symmetry::none,
                      case_.symmetry == core::Symmetry::quarter);
  // eq (17), eq (18), eq (19): the kernel W(x - x', h) of the kernel estimate (17), zero for
  // |x - x'| >= 2h, normalised to unit integral (18), a delta function as h -> 0 (19); its
  // shapes and normalisations are in solver/kernels.hpp.
  kernel_.emplace(case_.solver.kernel, dim_);
  density_floor_factor_ = std::pow(0.5, dim_);  // (h0 / h_max)^d with h_max = 2 h0
  q0_shape_ = kernel_->shape(1.0 / case_.smoothing_length_factor);

  // One material model per body (layers may differ in lay-up angle).
  const auto nbody = layout_meta_.body_names.size();
  body_material_.clear();
  for (std::size_t b = 0; b < nbody; ++b) {
    std::string mat;
    MaterialOptions opt;
    opt.metal_model_override = case_.solver.material_model;
    if (layout_meta_.body_names[b] == "projectile") {
      mat = case_.projectile.material;
    } else {
      for (const auto& layer : case_.layers) {
        if (layer.name == layout_meta_.body_names[b]) {
          mat = layer.material;
          opt.layup_angle_rad = layer.layup_angle_rad;
        }
      }
    }
    if (mat.empty())
      throw core::InputError(
          fmt::format("layout body '{}' is not in the case", layout_meta_.body_names[b]));
    body_material_.push_back(load_material(case_.materials_dir, mat, opt));
    if (auto* comp = std::get_if<CompositeDamageModel>(&body_material_.back().model))
      comp->set_dimension(dim_);
  }
  ParticleFields::reset_derived(*this);  // the fields a restart recomputes, and per-step ones
  // solver.heat_conduction: a factor on every material's conductivity (1: as in the material
  // files, 0: no conduction).
  const double conduction_factor = case_.solver.heat_conduction;
  thermal_ = false;
  for (std::size_t i = 0; i < n_; ++i) {
    const auto b = static_cast<std::size_t>(body_[i]);
    if (b >= body_material_.size())
      throw core::InputError(fmt::format("particle {} has body id {} out of range", i, b));
    kappa_[i] = conduction_factor * model_conductivity(body_material_[b]);
    if (kappa_[i] > 0) thermal_ = true;
  }
  for (std::size_t i = 0; i < n_; ++i) {
    // eq (20): the particle volume m_j / rho_j (axisymmetric: m_j / (2 pi r_j rho_j)).
    vol_[i] = m_[i] / (rho_[i] * (axi_ ? two_pi * std::max(x_[0][i], 0.25 * h0_[i]) : 1.0));
    temp_[i] = state_[i].temperature;
    p_[i] = state_[i].pressure;
    failed_[i] = state_[i].failed ? 1 : 0;
  }
  body_shear_.assign(nbody, 0.0);
  if (case_.solver.hourglass_stiffness > 0) {
    if (ghosts_.mirror_x())
      throw core::InputError(
          "solver.hourglass_stiffness works in planar and 3-D cases without symmetry planes only");
    for (std::size_t b = 0; b < nbody; ++b) body_shear_[b] = model_shear_modulus(body_material_[b]);
  }
  force_rebuild_ = true;
}

// ---------------------------------------------------------------------------------------------
// Neighbours, sorting, ghosts

void Simulation::permute(const std::vector<std::uint32_t>& order) {
  ParticleFields::permute(*this, order);
}

void Simulation::make_ghosts() {
  ghosts_.make(x_[0].data(), x_[1].data(), n_, list_radius_);
  n_total_ = n_ + ghosts_.size();
  ParticleFields::make_ghost_arrays(*this);
}

void Simulation::refresh_ghost_kinematics() {
  ParticleFields::copy_to_ghosts(*this, GhostCopy::kinematics);
}

void Simulation::refresh_ghost_stress() {
  ParticleFields::copy_to_ghosts(*this, GhostCopy::stress);
}

void Simulation::rebuild_neighbours() {
  double hmax = 0;
  const auto n = static_cast<std::int64_t>(n_);
#pragma omp parallel for reduction(max : hmax) schedule(static)
  for (std::int64_t i = 0; i < n; ++i) hmax = std::max(hmax, h_[static_cast<std::size_t>(i)]);
  // eq (20)'s sums reach the kernel's support 2 h_ij (eq 17): the list holds every pair within
  // it, with a skin so that it serves several steps. Each particle reaches (k / 2) h_i (1 + skin)
  // and a pair is listed within the sum of its reaches (solver/neighbours.hpp), so the lists
  // stay short where h is small whatever h a few debris particles reach. list_radius_, the
  // largest pair radius, sizes the ghost layer and the Morton grid.
  list_radius_ = kernel_support * hmax * (1.0 + case_.solver.neighbour_skin);
  // Sort real particles along a Morton curve for locality (deterministic order).
  {
    PointsView pts{dim_, x_[0].data(), x_[1].data(), x_[2].data(), n_};
    permute(morton_order(pts, list_radius_));
  }
  make_ghosts();
  refresh_ghost_kinematics();
  PointsView pts{dim_, x_[0].data(), x_[1].data(), x_[2].data(), n_total_};
  reach_.resize(n_total_);
  const double reach_factor = 0.5 * kernel_support * (1.0 + case_.solver.neighbour_skin);
  const auto n_all = static_cast<std::int64_t>(n_total_);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n_all; ++i)
    reach_[static_cast<std::size_t>(i)] = reach_factor * h_[static_cast<std::size_t>(i)];
  // Resting bodies' particles get no list; the others' lists are looked through for a
  // resting partner, whose body wakes and needs its lists (rare: once a body).
  do {
    build_neighbour_list(pts, n_, reach_.data(), nbr_,
                         body_resting_.empty() ? nullptr : resting_mask());
  } while (wake_touched_bodies());
  // Each list as its partners j < i, then j > i, each part in the list's order (see nbr_upper_;
  // the list is symmetric among real particles, ghosts have the highest indices).
  nbr_upper_.resize(n_);
#pragma omp parallel
  {
    std::vector<std::uint32_t> upper;
#pragma omp for schedule(static)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<std::uint32_t>(ii);
      upper.clear();
      std::uint32_t w = nbr_.offsets[i];
      for (std::uint32_t k = nbr_.offsets[i]; k < nbr_.offsets[i + 1]; ++k) {
        const std::uint32_t j = nbr_.indices[k];
        if (j < i)
          nbr_.indices[w++] = j;
        else
          upper.push_back(j);
      }
      nbr_upper_[i] = w;
      std::copy(upper.begin(), upper.end(), nbr_.indices.begin() + w);
    }
  }
  trim_resting_lists();
  ++rebuilds_;
  for (int d = 0; d < 3; ++d) x_build_[d].resize(n_);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d)
      x_build_[d][static_cast<std::size_t>(i)] = x_[d][static_cast<std::size_t>(i)];
  force_rebuild_ = false;
}

double Simulation::mean_neighbours() const {
  return n_ ? static_cast<double>(nbr_.indices.size()) / static_cast<double>(n_) : 0.0;
}

std::vector<std::uint32_t> Simulation::neighbour_counts() const {
  std::vector<std::uint32_t> counts(n_);
  for (std::size_t i = 0; i < n_; ++i) counts[i] = static_cast<std::uint32_t>(nbr_.count(i));
  return counts;
}

// ---------------------------------------------------------------------------------------------
// Pair passes (solver/pair/): the particle store as the passes read it, and the two calls.

bool Simulation::fma_passes_available() { return pair::avx2_fma_available(); }

pair::PassInput Simulation::pair_pass_input() const {
  pair::PassInput in;
  pair::Fields& f = in.fields;
  f.n = n_;
  f.n_total = n_total_;
  for (int d = 0; d < 3; ++d) {
    f.x[d] = x_[d].data();
    f.v[d] = v_[d].data();
  }
  f.h = h_.data();
  f.volume = vol_.data();
  f.mass = m_.data();
  f.density = rho_.data();
  f.sound_speed = cs_.data();
  f.pressure = p_.data();
  f.temperature = temp_.data();
  f.conductivity = kappa_.data();
  for (int c = 0; c < 6; ++c) {
    f.P[c] = P_[c].data();
    f.R[c] = R_[c].data();
  }
  f.body = body_.data();
  f.h0 = h0_.data();
  f.state = state_.data();
  f.correction = corr_.empty() ? nullptr : corr_.data();
  in.neighbours = {&nbr_, nbr_upper_.data()};
  pair::Settings& s = in.settings;
  s.kernel = &*kernel_;
  s.inv_q0 = 1.0 / q0_shape_;
  s.dimension = dim_;
  s.axisymmetric = axi_;
  s.thermal = thermal_;
  s.gradient_correction = case_.solver.gradient_correction;
  s.artificial_stress = case_.solver.artificial_stress;
  s.alpha = case_.solver.artificial_viscosity_alpha;
  s.beta = case_.solver.artificial_viscosity_beta;
  s.avx2_fma = fma_;
  return in;
}

void Simulation::run_gradient_pass() {
  const pair::GradientOutput out{L_.data(), corr_.empty() ? nullptr : corr_.data(), grad_t2_.data(),
                                 cond_.data()};
  pair::run_gradient_pass(pair_pass_input(), pair_lists_, out);
}

void Simulation::run_force_pass() {
  const pair::ForceOutput out{{a_[0].data(), a_[1].data(), a_[2].data()},
                              de_.data(),
                              vsig_.data(),
                              visc_heat_.data(),
                              cond_.data()};
  pair::run_force_pass(pair_pass_input(), pair_lists_, out);
}

// Hourglass control (solver.hourglass_stiffness): for each pair of one body that were
// neighbours in the layout, a spring on delta_ij = x_ij - (F_i + F_j)/2 X_ij, the separation
// the mean deformation gradient does not explain (zero for any deformation quadratic in X, so
// smooth bending and stretching feel nothing; the zig-zag modes the nodal-integrated gradient
// cannot see do). Force on i: -k_ij delta_ij, k_ij = xi G V0_i V0_j W(|X_ij|, h0_ij) / |X_ij|^2
// (V0 = m / rho0); antisymmetric per pair, so momentum is exact. The pair's work on the
// relative motion, k delta . v_ij, goes half to each particle's internal energy, so kinetic +
// internal energy stays exact too. Gathered per particle in list order (thread-count
// independent).
void Simulation::hourglass_pass() {
  if (F_.empty()) return;
  const double xi = case_.solver.hourglass_stiffness;
  const auto n = static_cast<std::int64_t>(n_);
#pragma omp parallel for schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const double g = body_shear_[static_cast<std::size_t>(body_[i])];
    if (failed_[i] || g <= 0) continue;
    const double vol0_i = m_[i] / rho_init_[i];
    Vec3 force = Vec3::Zero();
    double power = 0;
    for (auto k = nbr_.offsets[i]; k < nbr_.offsets[i + 1]; ++k) {
      const std::size_t j = nbr_.indices[k];
      if (j >= n_ || body_[j] != body_[i] || failed_[j]) continue;
      const Vec3 X(X0_[0][i] - X0_[0][j], X0_[1][i] - X0_[1][j], X0_[2][i] - X0_[2][j]);
      const double r0 = X.norm();
      const double h0 = 0.5 * (h0_[i] + h0_[j]);
      if (r0 >= kernel_support * h0 || r0 <= 0) continue;  // not neighbours at the start
      const double k_ij =
          xi * g * vol0_i * (m_[j] / rho_init_[j]) * kernel_->value(r0, h0) / (r0 * r0);
      const Vec3 x(x_[0][i] - x_[0][j], x_[1][i] - x_[1][j], x_[2][i] - x_[2][j]);
      const Vec3 delta = x - 0.5 * ((F_[i] + F_[j]) * X);
      force -= k_ij * delta;
      power +=
          k_ij * delta.dot(Vec3(v_[0][i] - v_[0][j], v_[1][i] - v_[1][j], v_[2][i] - v_[2][j]));
    }
    for (int d = 0; d < dim_; ++d) a_[d][i] += force[d] / m_[i];
    de_[i] += 0.5 * power / m_[i];
  }
}

// ---------------------------------------------------------------------------------------------
// Per-particle updates

double Simulation::max_relative_displacement(double max_disp2, const double lo[3],
                                             const double hi[3]) const {
  // Two particles i, j have approached each other by at most |d_i - d_j| since the list was
  // built. Two bounds on it: 2 max |d|, and the diagonal of the displacements' bounding box
  // (each component of d_i - d_j lies within the box's extent). The box is the tight one when
  // bodies translate: a projectile moving by D onto a plate at rest gives |D| instead of 2 |D|,
  // which halves the rebuilds of an impact's first microseconds. Mirror ghosts move by the
  // mirrored displacement, so the box is made symmetric in each mirrored direction.
  double box_lo[3] = {lo[0], lo[1], lo[2]}, box_hi[3] = {hi[0], hi[1], hi[2]};
  const bool mirrored[3] = {ghosts_.mirror_x(), ghosts_.mirror_y(), false};
  double diag2 = 0;
  for (int d = 0; d < dim_; ++d) {
    if (mirrored[d]) {
      box_lo[d] = std::min(lo[d], -hi[d]);
      box_hi[d] = std::max(hi[d], -lo[d]);
    }
    diag2 += (box_hi[d] - box_lo[d]) * (box_hi[d] - box_lo[d]);
  }
  return std::min(2.0 * std::sqrt(max_disp2), std::sqrt(diag2));
}

double Simulation::particle_dt(std::size_t i) const {
  double dti = h_[i] / std::max(vsig_[i], 1e-12);
  double amag2 = 0;
  for (int d = 0; d < dim_; ++d) amag2 += a_[d][i] * a_[d][i];
  if (amag2 > 0) dti = std::min(dti, std::sqrt(h_[i] / std::sqrt(amag2)));
  return dti;
}

void Simulation::compute_dt() {
  double dt = 1e300;
  const auto n = static_cast<std::int64_t>(n_);
#pragma omp parallel for reduction(min : dt) schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    dt = std::min(dt, particle_dt(static_cast<std::size_t>(ii)));
  }
  dt *= case_.solver.cfl;
  if (dt_ > 0) dt = std::min(dt, 1.25 * dt_);  // limit growth between steps
  dt_ = dt;
}

void Simulation::compute_initial_rates() {
  body_resting_.clear();  // every body's rates from all its pairs, then which bodies rest
  apply_mirror_velocities();
  rebuild_neighbours();
  run_gradient_pass();
  update_materials(0.0);
  refresh_ghost_kinematics();
  refresh_ghost_stress();
  run_force_pass();
  hourglass_pass();
  compute_dt();
  find_resting_bodies();
}

double Simulation::step(double limit) {
  const auto started =
      governor_ ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  const double dt = std::min(dt_, limit);
  const double half = 0.5 * dt;
  const auto n = static_cast<std::int64_t>(n_);
  // Displacements since the last neighbour build: the largest, and their bounding box.
  double max_disp2 = 0;
  double disp_lo[3] = {0, 0, 0}, disp_hi[3] = {0, 0, 0};
  // The list's remaining margin: a pair left out of the list was at least R_i + R_j apart
  // (R the reaches of the build) and may have approached by the largest relative displacement
  // D; it stays outside the support (k / 2)(h_i + h_j) while D < the smallest 2 (R_i - (k / 2)
  // h_i) (h is not changed by the drift).
  double slack = std::numeric_limits<double>::max();
  // No list built yet in this process (a restart's first step): zero reaches force the build.
  if (reach_.size() < n_) reach_.assign(n_, 0.0);
  const double half_support = 0.5 * kernel_support;
#pragma omp parallel for reduction(max                                                       \
                                   : max_disp2, disp_hi[:3]) reduction(min                   \
                                                                       : disp_lo[:3], slack) \
    schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    slack = std::min(slack, reach_[i] - half_support * h_[i]);
    double d2 = 0;
    for (int d = 0; d < dim_; ++d) {
      v_[d][i] += half * a_[d][i];  // kick to v^{n+1/2}
      x_[d][i] += dt * v_[d][i];    // drift to x^{n+1}
      v_[d][i] += half * a_[d][i];  // predicted v^{n+1} for the rates
      const double dd = x_[d][i] - x_build_[d][i];
      d2 += dd * dd;
      disp_lo[d] = std::min(disp_lo[d], dd);
      disp_hi[d] = std::max(disp_hi[d], dd);
    }
    e_[i] += half * de_[i];
    max_disp2 = std::max(max_disp2, d2);
  }
  if (axi_) {
    // A particle cannot cross the axis: reflect it (only at extreme convergence on the axis).
#pragma omp parallel for schedule(static)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const double rmin = 1e-3 * h0_[i];
      if (x_[0][i] < rmin) {
        x_[0][i] = std::max(-x_[0][i], rmin);
        v_[0][i] = std::abs(v_[0][i]);
      }
    }
  }
  if (ghosts_.wrap_periodic(x_[0].data(), n_)) force_rebuild_ = true;
  apply_mirror_velocities();  // a clamp's image velocities, for this step's rates
  const double margin = 2.0 * slack;
  if (force_rebuild_ || max_relative_displacement(max_disp2, disp_lo, disp_hi) >= margin) {
    rebuild_neighbours();
  } else {
    refresh_ghost_kinematics();
  }
  if (verify_neighbours_) pairs_missed_ += count_missing_pairs();
  resting_particle_steps_ += resting_particles_;
  auto& a_old = a_old_;
  for (int d = 0; d < dim_; ++d) a_old[d].resize(n_);
#pragma omp parallel for schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii)
    for (int d = 0; d < dim_; ++d)
      a_old[d][static_cast<std::size_t>(ii)] = a_[d][static_cast<std::size_t>(ii)];
  run_gradient_pass();
  update_materials(dt);
  refresh_ghost_kinematics();
  refresh_ghost_stress();
  run_force_pass();
  hourglass_pass();
#pragma omp parallel for schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    for (int d = 0; d < dim_; ++d) v_[d][i] += half * (a_[d][i] - a_old[d][i]);  // kick
    e_[i] += half * de_[i];
    state_[i].specific_internal_energy = e_[i];
  }
  apply_fixed();
  time_ += dt;
  ++step_;
  compute_dt();
  if (governor_) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    omp_set_num_threads(governor_->record(seconds));
  }
  return dt;
}

void Simulation::adapt_threads(int max_threads) {
  if (max_threads > 1) {
    governor_.emplace(max_threads);
    omp_set_num_threads(governor_->threads());
  } else {
    governor_.reset();
  }
}

int Simulation::team_size() const {
  return governor_ ? governor_->threads() : omp_get_max_threads();
}

core::ParticleSet Simulation::snapshot() const { return ParticleFields::snapshot(*this); }

// ---------------------------------------------------------------------------------------------
// Checkpoints: every checkpointed particle field (solver/particle_fields.hpp) in the current
// (sorted) order, doubles bit for bit, and the run bookkeeping.

void Simulation::write_checkpoint(const std::filesystem::path& file) const {
  detail::CheckpointData cp;
  cp.meta = layout_meta_;
  cp.time = time_;
  cp.step = step_;
  cp.dt = dt_;
  cp.n = n_;
  ParticleFields::save(*this, cp);
  for (const auto& [key, value] : run_info) cp.doubles["info_" + key] = {value};
  detail::write_checkpoint_file(file, cp);
}

Simulation Simulation::from_checkpoint(const core::Case& c, const std::filesystem::path& file) {
  const detail::CheckpointData cp = detail::read_checkpoint_file(file);
  Simulation s;
  s.case_ = c;
  s.layout_meta_ = cp.meta;
  s.n_ = cp.n;
  s.time_ = cp.time;
  s.step_ = cp.step;
  ParticleFields::restore(s, cp, c, file);
  for (const auto& [key, value] : cp.doubles) {
    if (key.rfind("info_", 0) == 0 && value.size() == 1) s.run_info[key.substr(5)] = value[0];
  }
  s.initialise_derived();
  s.dt_ = cp.dt;
  // Derived arrays as the uninterrupted run holds them; the first step re-sorts and rebuilds
  // the neighbour list, as the uninterrupted run does after writing its checkpoint.
  s.force_rebuild_ = true;
  for (int d = 0; d < 3; ++d) s.x_build_[d] = s.x_[d];
  s.find_resting_bodies();  // from the checkpoint's rates, as the run's start decided them
  return s;
}

}  // namespace sphield::solver
