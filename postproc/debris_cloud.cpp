// Debris-cloud selection and metrics.
#include "postproc/debris_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace sphield::postproc {

std::vector<char> debris_mask(const ParticleSet& ps, const ShieldFrame& frame,
                              const std::vector<const std::vector<char>*>& intact_by_layer) {
  if (intact_by_layer.size() != frame.layers.size()) {
    throw std::invalid_argument("debris_mask: one intact mask per layer expected");
  }
  const std::size_t n = ps.size();
  std::vector<char> debris(n, 0);
  const double bumper_rear = frame.bumper().rear_m;
  const int rear_body = frame.rear_wall().body;
  const bool single_layer = frame.layers.size() == 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(axial(ps.dimension, ps.position[i]) > bumper_rear)) continue;
    if (ps.body[i] == rear_body && !single_layer) continue;
    const int k = frame.layer_of_body(ps.body[i]);
    if (k >= 0) {
      const auto* intact = intact_by_layer[static_cast<std::size_t>(k)];
      if (intact && (*intact)[i]) continue;
    }
    debris[i] = 1;
  }
  return debris;
}

DebrisCloud measure_debris_cloud(const ParticleSet& ps, const ShieldFrame& frame,
                                 const std::vector<char>& debris, const Fragmentation& fragments) {
  const std::size_t n = ps.size();
  if (debris.size() != n || fragments.fragment_of.size() != n) {
    throw std::invalid_argument("measure_debris_cloud: mask sizes differ from the particle count");
  }
  const Dimension dim = ps.dimension;
  const auto ax = static_cast<std::size_t>(axial_axis(dim));
  const int bumper_body = frame.bumper().body;
  const int rear_body = frame.rear_wall().body;
  const double rear_front = frame.rear_wall().front_m;

  DebrisCloud c;
  std::vector<double> fragment_mass(fragments.fragments.size(), 0.0);
  std::vector<std::size_t> members;
  bool first = true;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3d& v = ps.velocity[i];
    const double m = ps.mass[i];
    const double ke = 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (ps.body[i] == rear_body) {
      c.rear_wall_axial_momentum_kg_m_s += m * v[ax];
      c.rear_wall_kinetic_energy_j += ke;
    }
    if (!debris[i]) continue;
    members.push_back(i);
    ++c.particles;
    c.mass_kg += m;
    for (std::size_t d = 0; d < 3; ++d) c.momentum_kg_m_s[d] += m * v[d];
    c.kinetic_energy_j += ke;
    fragment_mass[static_cast<std::size_t>(fragments.fragment_of[i])] += m;
    MaterialShare& share = ps.body[i] == frame.projectile_body ? c.projectile
                           : ps.body[i] == bumper_body         ? c.bumper
                                                               : c.other;
    share.mass_kg += m;
    share.axial_momentum_kg_m_s += m * v[ax];
    share.kinetic_energy_j += ke;
    if (ps.position[i][ax] >= rear_front - ps.smoothing_length[i]) {
      c.touching_rear_wall_mass_kg += m;
    }
    if (ps.position[i][ax] >= rear_front) {
      c.at_rear_wall.mass_kg += m;
      c.at_rear_wall.axial_momentum_kg_m_s += m * v[ax];
      c.at_rear_wall.kinetic_energy_j += ke;
    }
    const double lateral = lateral_speed(dim, v);
    if (first) {
      c.leading_edge_velocity_m_s = v[ax];
      c.leading_edge_position_m = ps.position[i][ax];
      c.radial_velocity_m_s = lateral;
      first = false;
    } else {
      c.leading_edge_velocity_m_s = std::max(c.leading_edge_velocity_m_s, v[ax]);
      c.leading_edge_position_m = std::max(c.leading_edge_position_m, ps.position[i][ax]);
      c.radial_velocity_m_s = std::max(c.radial_velocity_m_s, lateral);
    }
  }
  if (dim == Dimension::axisymmetric) c.momentum_kg_m_s[0] = 0.0;
  if (members.empty()) return c;

  // Mass-weighted 95th percentile of the axial velocity.
  std::sort(members.begin(), members.end(),
            [&](std::size_t a, std::size_t b) { return ps.velocity[a][ax] < ps.velocity[b][ax]; });
  double cumulative = 0;
  c.leading_edge_velocity_p95_m_s = ps.velocity[members.back()][ax];
  for (const auto i : members) {
    cumulative += ps.mass[i];
    if (cumulative >= 0.95 * c.mass_kg) {
      c.leading_edge_velocity_p95_m_s = ps.velocity[i][ax];
      break;
    }
  }

  if (c.leading_edge_velocity_m_s > 0) {
    c.half_angle_deg =
        std::atan(c.radial_velocity_m_s / c.leading_edge_velocity_m_s) * 180.0 / std::numbers::pi;
  } else {
    c.half_angle_deg = c.radial_velocity_m_s > 0 ? 90.0 : 0.0;
  }

  std::map<int, MassBin> bins;
  for (const double m : fragment_mass) {
    if (!(m > 0)) continue;
    ++c.fragments;
    c.largest_fragment_mass_kg = std::max(c.largest_fragment_mass_kg, m);
    const int decade = static_cast<int>(std::floor(std::log10(m)));
    auto& bin = bins[decade];
    bin.decade = decade;
    ++bin.fragments;
    bin.mass_kg += m;
  }
  for (const auto& [decade, bin] : bins) c.mass_distribution.push_back(bin);
  return c;
}

}  // namespace sphield::postproc
