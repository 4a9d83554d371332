// Simulation's diagnostics: the energy and momentum budgets and the health check that stops an
// unstable run (naming the particle, its body, position and state).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "solver/kernels.hpp"
#include "solver/neighbours.hpp"
#include "solver/simulation.hpp"

namespace sphield::solver {

EnergyBudget Simulation::energy() const {
  EnergyBudget eb;
  for (std::size_t i = 0; i < n_; ++i) {
    double v2 = 0;
    for (int d = 0; d < dim_; ++d) v2 += v_[d][i] * v_[d][i];
    eb.kinetic += 0.5 * m_[i] * v2;
    eb.internal += m_[i] * e_[i];
  }
  return eb;
}

Vec3 Simulation::momentum() const {
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < n_; ++i)
    for (int d = 0; d < dim_; ++d) p(d) += m_[i] * v_[d][i];
  return p;
}

std::uint64_t Simulation::count_missing_pairs() const {
  // Every pair within the largest support, by the one-radius search (itself checked against
  // brute force), then each pair inside its own support 2 h_ij looked up in the list.
  double hmax = 0;
  for (std::size_t i = 0; i < n_total_; ++i) hmax = std::max(hmax, h_[i]);
  if (n_ == 0 || !(hmax > 0)) return 0;
  PointsView pts{dim_, x_[0].data(), x_[1].data(), x_[2].data(), n_total_};
  NeighbourList all;
  build_neighbour_list(pts, n_, 1.001 * kernel_support * hmax, all);
  std::uint64_t missed = 0;
  std::vector<std::uint32_t> mine;
  for (std::size_t i = 0; i < n_; ++i) {
    mine.assign(nbr_.indices.begin() + nbr_.offsets[i], nbr_.indices.begin() + nbr_.offsets[i + 1]);
    std::sort(mine.begin(), mine.end());
    for (std::uint32_t k = all.offsets[i]; k < all.offsets[i + 1]; ++k) {
      const std::uint32_t j = all.indices[k];
      double r2 = 0;
      for (int d = 0; d < dim_; ++d) r2 += (x_[d][i] - x_[d][j]) * (x_[d][i] - x_[d][j]);
      const double support = 0.5 * kernel_support * (h_[i] + h_[j]);
      // Two particles of resting bodies are left out of the lists on purpose.
      if (resting(i) && resting(j)) continue;
      if (r2 < support * support && !std::binary_search(mine.begin(), mine.end(), j)) ++missed;
    }
  }
  return missed;
}

std::optional<std::string> Simulation::health() const {
  for (std::size_t i = 0; i < n_; ++i) {
    bool bad = !std::isfinite(e_[i]) || !std::isfinite(rho_[i]);
    for (int d = 0; d < dim_; ++d)
      bad = bad || !std::isfinite(x_[d][i]) || !std::isfinite(v_[d][i]);
    const auto& body = layout_meta_.body_names[static_cast<std::size_t>(body_[i])];
    if (bad) {
      return fmt::format(
          "non-finite state at particle {} (body {}) at t = {:.4g} s, step {}: position ({:.4g}, "
          "{:.4g}) m, "
          "velocity ({:.4g}, {:.4g}) m/s, density {:.4g} kg/m^3, e {:.4g} J/kg, pressure {:.4g} "
          "Pa, h {:.3g} m{}",
          id_[i], body, time_, step_, x_[0][i], x_[1][i], v_[0][i], v_[1][i], rho_[i], e_[i], p_[i],
          h_[i], state_[i].failed ? ", failed" : "");
    }
    if (!(rho_[i] > 0))
      return fmt::format("non-positive density {:.4g} at particle {} (body {}) at t = {:.4g} s",
                         rho_[i], id_[i], body, time_);
  }
  if (!(dt_ >= case_.solver.min_dt_s)) {
    // Name the particle that limits the step: what collapsed there (h, signal speed, a).
    std::size_t worst = 0;
    double worst_dt = 1e300;
    for (std::size_t i = 0; i < n_; ++i) {
      const double dti = particle_dt(i);
      if (dti < worst_dt) {
        worst_dt = dti;
        worst = i;
      }
    }
    const auto& body = layout_meta_.body_names[static_cast<std::size_t>(body_[worst])];
    double amag2 = 0;
    for (int d = 0; d < dim_; ++d) amag2 += a_[d][worst] * a_[d][worst];
    return fmt::format(
        "time step collapsed to {:.3g} s (< solver.min_dt {:.3g} s) at t = {:.4g} s, step {}; "
        "limited by "
        "particle {} (body {}) at ({:.4g}, {:.4g}) m: h {:.3g} m, signal speed {:.3g} m/s, |a| "
        "{:.3g} m/s^2, "
        "density {:.4g} kg/m^3, pressure {:.3g} Pa, sound speed {:.3g} m/s, e {:.3g} J/kg{}",
        dt_, case_.solver.min_dt_s, time_, step_, id_[worst], body, x_[0][worst], x_[1][worst],
        h_[worst], vsig_[worst], std::sqrt(amag2), rho_[worst], p_[worst], cs_[worst], e_[worst],
        state_[worst].failed ? ", failed" : "");
  }
  return std::nullopt;
}

}  // namespace sphield::solver
