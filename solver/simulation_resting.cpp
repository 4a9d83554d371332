// Resting bodies (solver.skip_resting_bodies): a body that is at rest when the run begins - a
// shield layer the debris has not reached yet - is left out of the pair passes until a particle
// of another body comes within its neighbour-list reach.
//
// Why the results do not change. A body rests when every particle of it has no velocity, no
// acceleration, no energy rate, no stress (pressure and deviator exactly zero), is not failed
// and not clamped, sits at its reference position (hourglass control), and has the same
// material state, density, energy and temperature as the body's other particles. Among such
// particles every pair term is exactly zero: the velocity differences, the stresses, the
// temperature differences and the viscosity (v_ij . x_ij = 0) all vanish. So a resting
// particle's rates are those of a particle with no neighbours at all - zero, and the signal
// speed 2 c that c_i + c_j gives among equal particles - and its material update with a zero
// velocity gradient leaves its state as it is (so the update is skipped too, its sound speed
// taken from the body's state at rest). Emptying its list therefore changes nothing, as
// long as no listed pair joins it to a particle that is not at rest: such a pair is looked for
// at every rebuild (the list holds every pair that can come inside the kernel support before
// the next rebuild), and its resting body wakes for good. The verification test "resting
// bodies" runs an impact with and without the key and compares every field.
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <variant>
#include <vector>

#include "solver/simulation.hpp"

namespace sphield::solver {
namespace {

/// Whether two material states are the same in every variable.
bool same_state(const MaterialPoint& a, const MaterialPoint& b) {
  return a.deviatoric_stress == b.deviatoric_stress && a.pressure == b.pressure &&
         a.density == b.density && a.specific_internal_energy == b.specific_internal_energy &&
         a.temperature == b.temperature && a.plastic_strain == b.plastic_strain &&
         a.volume_damage == b.volume_damage && a.shear_damage == b.shear_damage &&
         a.specific_dissipation == b.specific_dissipation && a.failure_index == b.failure_index &&
         a.damage_x == b.damage_x && a.damage_y == b.damage_y && a.damage_xy == b.damage_xy &&
         a.damage_z == b.damage_z && a.damage_xz == b.damage_xz && a.damage_yz == b.damage_yz &&
         a.material_axis_angle == b.material_axis_angle && a.failed == b.failed;
}

}  // namespace

void Simulation::find_resting_bodies() {
  body_resting_.clear();
  resting_particles_ = 0;
  if (!case_.solver.skip_resting_bodies) return;
  const std::size_t nbody = body_material_.size();
  std::vector<std::uint8_t> rest(nbody, 1);
  std::vector<std::int64_t> first(nbody, -1);  // each body's reference particle
  for (std::size_t i = 0; i < n_; ++i) {
    const auto b = static_cast<std::size_t>(body_[i]);
    if (!rest[b]) continue;
    const MaterialPoint& mp = state_[i];
    bool ok = !failed_[i] && !mp.failed && mp.pressure == 0.0 &&
              (mp.deviatoric_stress.array() == 0.0).all() && de_[i] == 0.0 &&
              visc_heat_[i] == 0.0 && (fixed_.empty() || !fixed_[i]);
    for (int d = 0; d < 3; ++d) ok = ok && v_[d][i] == 0.0 && a_[d][i] == 0.0;
    if (!F_.empty()) {
      ok = ok && F_[i] == Mat3::Identity();
      for (int d = 0; d < 3; ++d) ok = ok && x_[d][i] == X0_[d][i];
    }
    if (first[b] < 0) {
      first[b] = static_cast<std::int64_t>(i);
    } else {
      const auto r = static_cast<std::size_t>(first[b]);
      ok = ok && same_state(mp, state_[r]) && rho_[i] == rho_[r] && e_[i] == e_[r] &&
           temp_[i] == temp_[r] && kappa_[i] == kappa_[r];
    }
    if (!ok) rest[b] = 0;
  }
  if (std::find(rest.begin(), rest.end(), 1) == rest.end()) return;
  body_resting_ = std::move(rest);
  // The sound speed the material update gives the state at rest (the same for every particle
  // of the body), for the steps that skip the update.
  body_rest_sound_speed_.assign(nbody, 0.0);
  for (std::size_t b = 0; b < nbody; ++b) {
    if (!body_resting_[b]) continue;
    const auto r = static_cast<std::size_t>(first[b]);
    MaterialPoint mp = state_[r];
    StepInput in;
    in.density = rho_[r];
    in.specific_internal_energy = e_[r];
    in.molten_spall = case_.solver.molten_spall;
    body_rest_sound_speed_[b] = std::visit([&](const auto& model) { return model.update(in, mp); },
                                           body_material_[b].model);
  }
  // The lists of compute_initial_rates() serve until the next rebuild: trimmed now (a restart
  // has none yet; its first step rebuilds).
  if (nbr_.offsets.size() == n_ + 1 && nbr_upper_.size() == n_) trim_resting_lists();
}

void Simulation::trim_resting_lists() {
  resting_particles_ = 0;
  if (body_resting_.empty()) return;
  // Wake every resting body that a particle not at rest lists; again while any woke, as a
  // woken body may touch another resting one (its full lists are looked through next).
  while (wake_touched_bodies()) {
  }
  if (body_resting_.empty()) return;
  const auto resting = [&](std::size_t j) { return body_resting_[body_[j]] != 0; };
  const auto n = static_cast<std::int64_t>(n_);
  // The resting particles' lists become empty (a rebuild's lists are already: the build skips
  // them); the others keep theirs, in order.
  auto& offsets = nbr_.offsets;
  bool listed = false;
  for (std::size_t i = 0; i < n_; ++i) {
    if (!resting(i)) continue;
    ++resting_particles_;
    listed = listed || offsets[i + 1] > offsets[i];
  }
  if (!listed) return;
  trimmed_offsets_.resize(n_ + 1);
  trimmed_offsets_[0] = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    const bool rest = resting(i);
    trimmed_offsets_[i + 1] = trimmed_offsets_[i] + (rest ? 0 : offsets[i + 1] - offsets[i]);
  }
  trimmed_indices_.resize(trimmed_offsets_[n_]);
#pragma omp parallel for schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const std::uint32_t to = trimmed_offsets_[i];
    if (trimmed_offsets_[i + 1] == to) {
      nbr_upper_[i] = to;
      continue;
    }
    std::copy(nbr_.indices.begin() + offsets[i], nbr_.indices.begin() + offsets[i + 1],
              trimmed_indices_.begin() + to);
    nbr_upper_[i] = to + (nbr_upper_[i] - offsets[i]);
  }
  offsets.swap(trimmed_offsets_);
  nbr_.indices.swap(trimmed_indices_);
}

const std::uint8_t* Simulation::resting_mask() {
  resting_mask_.resize(n_);
  const auto n = static_cast<std::int64_t>(n_);
#pragma omp parallel for schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    resting_mask_[i] = body_resting_[static_cast<std::size_t>(body_[i])];
  }
  return resting_mask_.data();
}

bool Simulation::wake_touched_bodies() {
  if (body_resting_.empty()) return false;
  // The list is symmetric, and a resting particle's pair with a ghost of a moving one is seen
  // from the moving one's list as its pair with the resting particle's ghost (an image exists
  // for every particle within the largest pair radius of a mirror): the lists of the particles
  // not at rest hold every pair that joins them to a resting one.
  const auto n = static_cast<std::int64_t>(n_);
  std::vector<std::uint8_t> wake(body_resting_.size(), 0);
#pragma omp parallel
  {
    std::vector<std::uint8_t> mine(body_resting_.size(), 0);
#pragma omp for schedule(static)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      if (resting(i)) continue;
      for (auto k = nbr_.offsets[i]; k < nbr_.offsets[i + 1]; ++k) {
        const std::uint32_t j = nbr_.indices[k];
        if (resting(j)) mine[static_cast<std::size_t>(body_[j])] = 1;
      }
    }
#pragma omp critical
    for (std::size_t b = 0; b < mine.size(); ++b) wake[b] |= mine[b];
  }
  bool woke = false;
  for (std::size_t b = 0; b < wake.size(); ++b) {
    if (wake[b] && body_resting_[b]) {
      body_resting_[b] = 0;
      woke = true;
    }
  }
  if (std::find(body_resting_.begin(), body_resting_.end(), 1) == body_resting_.end())
    body_resting_.clear();
  return woke;
}

bool Simulation::resting(std::size_t i) const {
  return !body_resting_.empty() && body_resting_[static_cast<std::size_t>(body_[i])] != 0;
}

}  // namespace sphield::solver
