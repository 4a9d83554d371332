// Per-snapshot analysis and the verdict over all snapshots.
#include "postproc/run_analysis.hpp"

#include <algorithm>
#include <stdexcept>

#include "postproc/particle_state.hpp"

namespace sphield::postproc {

SnapshotAnalysis analyse_snapshot(const ParticleSet& ps, const ShieldFrame& frame,
                                  const PostOptions& options, SnapshotDetail* detail) {
  ps.check_consistent();
  SnapshotAnalysis out;
  out.time_s = ps.time_s;
  out.particles = ps.size();
  auto broken = broken_mask(ps, options.damage_threshold);
  auto fragments = find_fragments(ps, broken, {options.link_factor, true});
  const auto same_body = link_components(ps, broken, {options.link_factor, false});
  const auto contact = contact_components(ps, options.link_factor);
  out.fragments = fragments.fragments.size();
  out.layers.reserve(frame.layers.size());
  for (std::size_t k = 0; k < frame.layers.size(); ++k) {
    out.layers.push_back(analyse_layer(ps, frame, k, broken, same_body, contact, options));
  }
  std::vector<const std::vector<char>*> intact;
  for (const auto& layer : out.layers) intact.push_back(&layer.intact);
  auto debris = debris_mask(ps, frame, intact);
  out.debris = measure_debris_cloud(ps, frame, debris, fragments);
  if (detail) {
    detail->rear_wall_intact = out.layers.back().intact;
    detail->rear_wall_spall = out.layers.back().spall;
    detail->broken = std::move(broken);
    detail->fragments = std::move(fragments);
    detail->debris = std::move(debris);
  }
  for (auto& layer : out.layers) {
    layer.intact = {};
    layer.spall = {};
  }
  return out;
}

RunVerdict combine_snapshots(const std::vector<SnapshotAnalysis>& snapshots,
                             const ShieldFrame& frame) {
  if (snapshots.empty()) throw std::invalid_argument("combine_snapshots: no snapshots");
  for (std::size_t t = 1; t < snapshots.size(); ++t) {
    if (snapshots[t].time_s < snapshots[t - 1].time_s) {
      throw std::invalid_argument("combine_snapshots: snapshots out of time order");
    }
  }
  RunVerdict v;
  for (std::size_t k = 0; k < frame.layers.size(); ++k) {
    LayerVerdict lv;
    lv.name = frame.layers[k].name;
    lv.body = frame.layers[k].body;
    for (const auto& snap : snapshots) {
      const auto& l = snap.layers.at(k);
      lv.mode = std::max(lv.mode, l.mode);
      lv.through_path = lv.through_path || l.through_path;
      lv.hole_diameter_m = std::max(lv.hole_diameter_m, l.hole_diameter_m);
      lv.spall_mass_kg = std::max(lv.spall_mass_kg, l.spall_mass_kg);
      lv.max_deflection_m = std::max(lv.max_deflection_m, l.max_deflection_m);
      lv.failed_fraction = std::max(lv.failed_fraction, l.failed_fraction);
      lv.failed_flag_fraction = std::max(lv.failed_flag_fraction, l.failed_flag_fraction);
      lv.material_behind_mass_kg = std::max(lv.material_behind_mass_kg, l.material_behind_mass_kg);
      lv.damaged_not_failed_fraction = l.damaged_not_failed_fraction;  // the last snapshot's
    }
    v.layers.push_back(lv);
  }
  v.rear_wall = v.layers.back();
  v.failure_mode = v.rear_wall.mode;
  v.failed = v.failure_mode != FailureMode::none;
  for (std::size_t t = 0; t < snapshots.size(); ++t) {
    if (snapshots[t].rear_wall().mode != FailureMode::none) {
      v.failure_snapshot = t;
      break;
    }
  }

  std::optional<std::size_t> free_flight;
  std::optional<std::size_t> first_debris;
  for (std::size_t t = 0; t < snapshots.size(); ++t) {
    const auto& d = snapshots[t].debris;
    if (d.particles == 0) continue;
    if (!first_debris) first_debris = t;
    if (d.at_rear_wall.mass_kg == 0.0) free_flight = t;
  }
  v.debris_reference = free_flight    ? *free_flight
                       : first_debris ? *first_debris
                                      : snapshots.size() - 1;

  for (const auto& snap : snapshots) {
    const auto& d = snap.debris;
    v.peak_debris_mass_at_rear_wall_kg =
        std::max(v.peak_debris_mass_at_rear_wall_kg, d.at_rear_wall.mass_kg);
    v.peak_debris_momentum_at_rear_wall_kg_m_s =
        std::max(v.peak_debris_momentum_at_rear_wall_kg_m_s, d.at_rear_wall.axial_momentum_kg_m_s);
    v.peak_debris_touching_rear_wall_kg =
        std::max(v.peak_debris_touching_rear_wall_kg, d.touching_rear_wall_mass_kg);
    v.peak_debris_energy_at_rear_wall_j =
        std::max(v.peak_debris_energy_at_rear_wall_j, d.at_rear_wall.kinetic_energy_j);
    v.peak_momentum_reaching_rear_wall_kg_m_s =
        std::max(v.peak_momentum_reaching_rear_wall_kg_m_s,
                 d.at_rear_wall.axial_momentum_kg_m_s + d.rear_wall_axial_momentum_kg_m_s);
    v.peak_rear_wall_kinetic_energy_j =
        std::max(v.peak_rear_wall_kinetic_energy_j, d.rear_wall_kinetic_energy_j);
  }
  return v;
}

}  // namespace sphield::postproc
