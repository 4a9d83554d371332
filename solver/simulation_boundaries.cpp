// Simulation's boundary conditions set by verification problems and tests: a periodic direction
// (its ghosts are made by solver/ghosts.hpp) and clamped particles.
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "solver/simulation.hpp"

namespace sphield::solver {

void Simulation::set_periodic_x(double lo, double hi) {
  if (case_.dimension != core::Dimension::planar)
    throw std::invalid_argument("periodic x needs a planar run");
  ghosts_.set_periodic_x(lo, hi);
  compute_initial_rates();
}

void Simulation::fix_particles(const std::vector<std::int32_t>& layout_ids,
                               const std::vector<std::int32_t>& mirror_of) {
  if (!mirror_of.empty() && mirror_of.size() != layout_ids.size())
    throw std::invalid_argument("fix_particles: mirror_of must name one source per fixed particle");
  fixed_.assign(n_, 0);
  std::vector<std::uint8_t> by_id(n_, 0);
  for (auto id : layout_ids) by_id.at(static_cast<std::size_t>(id)) = 1;
  for (std::size_t i = 0; i < n_; ++i) fixed_[i] = by_id[static_cast<std::size_t>(id_[i])];
  fixed_mirror_by_id_.clear();
  if (!mirror_of.empty()) {
    fixed_mirror_by_id_.assign(n_, -1);
    for (std::size_t k = 0; k < layout_ids.size(); ++k) {
      if (mirror_of[k] >= static_cast<std::int32_t>(n_))
        throw std::invalid_argument("fix_particles: mirror source out of range");
      fixed_mirror_by_id_.at(static_cast<std::size_t>(layout_ids[k])) = mirror_of[k];
    }
    apply_fixed();
    compute_initial_rates();  // the rates with the clamp's image velocities
  }
  apply_fixed();
}

void Simulation::apply_mirror_velocities() {
  if (fixed_mirror_by_id_.empty()) return;
  std::vector<std::uint32_t> index_of_id(n_);
  for (std::size_t i = 0; i < n_; ++i)
    index_of_id[static_cast<std::size_t>(id_[i])] = static_cast<std::uint32_t>(i);
  for (std::size_t i = 0; i < n_; ++i) {
    if (!fixed_[i]) continue;
    const std::int32_t src = fixed_mirror_by_id_[static_cast<std::size_t>(id_[i])];
    if (src < 0) continue;
    const std::size_t j = index_of_id[static_cast<std::size_t>(src)];
    for (int d = 0; d < 3; ++d) v_[d][i] = -v_[d][j];
  }
}

void Simulation::apply_fixed() {
  if (fixed_.empty()) return;
  for (std::size_t i = 0; i < n_; ++i) {
    if (!fixed_[i]) continue;
    for (int d = 0; d < 3; ++d) {
      v_[d][i] = 0;
      a_[d][i] = 0;
    }
  }
}

}  // namespace sphield::solver
