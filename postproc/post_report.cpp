// post.json, fragments.csv and the stdout summary table.
#include "postproc/post_report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/particle_set.hpp"

namespace sphield::postproc {

namespace {

using nlohmann::json;

json share_json(const MaterialShare& s) {
  return {{"mass_kg", s.mass_kg},
          {"axial_momentum_kg_m_s", s.axial_momentum_kg_m_s},
          {"kinetic_energy_j", s.kinetic_energy_j}};
}

json debris_json(const DebrisCloud& d) {
  json bins = json::array();
  for (const auto& b : d.mass_distribution) {
    bins.push_back({{"lower_kg", std::pow(10.0, b.decade)},
                    {"upper_kg", std::pow(10.0, b.decade + 1)},
                    {"fragments", b.fragments},
                    {"mass_kg", b.mass_kg}});
  }
  return {{"mass_kg", d.mass_kg},
          {"fragments", d.fragments},
          {"leading_edge_velocity_m_s", d.leading_edge_velocity_m_s},
          {"radial_velocity_m_s", d.radial_velocity_m_s},
          {"half_angle_deg", d.half_angle_deg},
          {"leading_edge_velocity_p95_m_s", d.leading_edge_velocity_p95_m_s},
          {"leading_edge_position_m", d.leading_edge_position_m},
          {"particles", d.particles},
          {"momentum_kg_m_s", {d.momentum_kg_m_s[0], d.momentum_kg_m_s[1], d.momentum_kg_m_s[2]}},
          {"kinetic_energy_j", d.kinetic_energy_j},
          {"largest_fragment_mass_kg", d.largest_fragment_mass_kg},
          {"mass_distribution", bins},
          {"contributions",
           {{"projectile", share_json(d.projectile)},
            {"bumper", share_json(d.bumper)},
            {"other", share_json(d.other)}}}};
}

json layer_snapshot_json(const LayerIntegrity& l) {
  return {{"failure_mode", std::string(to_string(l.mode))},
          {"through_path", l.through_path},
          {"hole_diameter_m", l.hole_diameter_m},
          {"spall_mass_kg", l.spall_mass_kg},
          {"spall_fragments", l.spall_fragments},
          {"material_behind_mass_kg", l.material_behind_mass_kg},
          {"max_deflection_m", l.max_deflection_m},
          {"failed_fraction", l.failed_fraction},
          {"failed_flag_fraction", l.failed_flag_fraction},
          {"damaged_not_failed_fraction", l.damaged_not_failed_fraction},
          {"intact_mass_fraction", l.mass_kg > 0 ? l.intact_mass_kg / l.mass_kg : 0.0}};
}

json loading_json(const DebrisCloud& d) {
  return {{"debris_mass_kg", d.at_rear_wall.mass_kg},
          {"debris_axial_momentum_kg_m_s", d.at_rear_wall.axial_momentum_kg_m_s},
          {"debris_kinetic_energy_j", d.at_rear_wall.kinetic_energy_j},
          {"wall_axial_momentum_kg_m_s", d.rear_wall_axial_momentum_kg_m_s},
          {"wall_kinetic_energy_j", d.rear_wall_kinetic_energy_j}};
}

}  // namespace

nlohmann::json post_json(const RunVerdict& v, const std::vector<SnapshotAnalysis>& snapshots,
                         const ShieldFrame& frame, const PostOptions& options,
                         const RunInfo& info) {
  const auto& rw = v.rear_wall;
  json out;
  out["perforated"] = v.failed;
  out["failure_mode"] = std::string(to_string(v.failure_mode));
  out["rear_wall"] = {{"failed_fraction", rw.failed_fraction},
                      {"hole_diameter_m", rw.hole_diameter_m},
                      {"spall_mass_kg", rw.spall_mass_kg},
                      {"max_deflection_m", rw.max_deflection_m},
                      {"through_path", rw.through_path},
                      {"material_behind_mass_kg", rw.material_behind_mass_kg},
                      {"failed_flag_fraction", rw.failed_flag_fraction},
                      {"damaged_not_failed_fraction", rw.damaged_not_failed_fraction},
                      {"name", rw.name},
                      {"body", rw.body}};
  const auto& ref = snapshots.at(v.debris_reference);
  json cloud = debris_json(ref.debris);
  cloud["reference_time_s"] = ref.time_s;
  cloud["reference_snapshot"] = ref.source;
  out["debris_cloud"] = cloud;
  out["rear_wall_loading"] = {
      {"peak_debris_mass_kg", v.peak_debris_mass_at_rear_wall_kg},
      {"peak_debris_axial_momentum_kg_m_s", v.peak_debris_momentum_at_rear_wall_kg_m_s},
      {"peak_debris_kinetic_energy_j", v.peak_debris_energy_at_rear_wall_j},
      {"peak_debris_touching_mass_kg", v.peak_debris_touching_rear_wall_kg},
      {"peak_momentum_reaching_wall_kg_m_s", v.peak_momentum_reaching_rear_wall_kg_m_s},
      {"peak_wall_kinetic_energy_j", v.peak_rear_wall_kinetic_energy_j}};
  out["failure_time_s"] =
      v.failure_snapshot ? json(snapshots[*v.failure_snapshot].time_s) : json(nullptr);
  json layers = json::array();
  for (const auto& l : v.layers) {
    layers.push_back({{"name", l.name},
                      {"body", l.body},
                      {"failure_mode", std::string(to_string(l.mode))},
                      {"through_path", l.through_path},
                      {"hole_diameter_m", l.hole_diameter_m},
                      {"spall_mass_kg", l.spall_mass_kg},
                      {"max_deflection_m", l.max_deflection_m},
                      {"failed_fraction", l.failed_fraction},
                      {"damaged_not_failed_fraction", l.damaged_not_failed_fraction},
                      {"material_behind_mass_kg", l.material_behind_mass_kg}});
  }
  out["layers"] = layers;
  out["thresholds"] = {{"damage_threshold", options.damage_threshold},
                       {"link_factor", options.link_factor},
                       {"velocity_threshold_m_s", options.velocity_threshold_m_s}};
  json series = json::array();
  for (const auto& s : snapshots) {
    json d = debris_json(s.debris);
    d.erase("mass_distribution");
    series.push_back({{"time_s", s.time_s},
                      {"snapshot", s.source},
                      {"particles", s.particles},
                      {"failure_mode", std::string(to_string(s.rear_wall().mode))},
                      {"fragments", s.fragments},
                      {"rear_wall", layer_snapshot_json(s.rear_wall())},
                      {"debris_cloud", d},
                      {"rear_wall_loading", loading_json(s.debris)}});
  }
  out["time_series"] = series;
  out["snapshots"] = snapshots.size();
  out["dimension"] = core::to_string(frame.dimension);
  out["spacing_m"] = frame.spacing_m;
  out["warnings"] = info.warnings;
  if (!info.solver_status.empty()) out["solver_status"] = info.solver_status;
  out["sphield_version"] = info.version;
  out["git_revision"] = info.git_revision;
  return out;
}

std::string fragments_csv(const Fragmentation& fragments,
                          const std::vector<std::string>& body_names,
                          const std::vector<double>& particle_mass,
                          const std::vector<char>& debris) {
  std::vector<double> debris_mass(fragments.fragments.size(), 0.0);
  if (debris.size() == fragments.fragment_of.size() && particle_mass.size() == debris.size()) {
    for (std::size_t i = 0; i < debris.size(); ++i) {
      if (debris[i])
        debris_mass[static_cast<std::size_t>(fragments.fragment_of[i])] += particle_mass[i];
    }
  }
  std::size_t bodies = body_names.size();
  for (const auto& f : fragments.fragments) bodies = std::max(bodies, f.mass_by_body_kg.size());
  auto body_name = [&](std::size_t b) {
    return b < body_names.size() ? body_names[b] : fmt::format("body{}", b);
  };
  std::string out =
      "id,mass_kg,velocity_x_m_s,velocity_y_m_s,velocity_z_m_s,speed_m_s,size_m,body,particles,"
      "centre_x_m,centre_y_m,centre_z_m,debris_mass_kg";
  for (std::size_t b = 0; b < bodies; ++b) out += fmt::format(",mass_{}_kg", body_name(b));
  out += '\n';
  for (const auto& f : fragments.fragments) {
    out += fmt::format(
        "{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{:.9g},{:.9g},{:.9g},{:.9g}", f.id,
        f.mass_kg, f.velocity_m_s[0], f.velocity_m_s[1], f.velocity_m_s[2], f.speed_m_s, f.size_m,
        body_name(static_cast<std::size_t>(f.body)), f.particles, f.centre_m[0], f.centre_m[1],
        f.centre_m[2], debris_mass[static_cast<std::size_t>(f.id)]);
    for (std::size_t b = 0; b < bodies; ++b) {
      out += fmt::format(",{:.9g}", b < f.mass_by_body_kg.size() ? f.mass_by_body_kg[b] : 0.0);
    }
    out += '\n';
  }
  return out;
}

std::string summary_table(const RunVerdict& v, const std::vector<SnapshotAnalysis>& snapshots,
                          const ShieldFrame& frame) {
  const auto& rw = v.rear_wall;
  const auto& ref = snapshots.at(v.debris_reference);
  const auto& d = ref.debris;
  std::string out;
  out += fmt::format("sphield-post: {} snapshots, t = {:.4g} .. {:.4g} us, {} run\n",
                     snapshots.size(), snapshots.front().time_s * 1e6,
                     snapshots.back().time_s * 1e6, core::to_string(frame.dimension));
  out += fmt::format("  verdict            {:<16} perforated (BLE failure): {}\n",
                     to_string(v.failure_mode), v.failed ? "yes" : "no");
  if (v.failure_snapshot) {
    out += fmt::format("  first failure      t = {:.4g} us ({})\n",
                       snapshots[*v.failure_snapshot].time_s * 1e6,
                       snapshots[*v.failure_snapshot].source);
  }
  out += fmt::format(
      "  rear wall '{}'     failed {:.3f} %, hole {:.4g} mm, spall {:.4g} g, "
      "deflection {:.4g} mm, behind {:.4g} g\n",
      rw.name, 100 * rw.failed_fraction, rw.hole_diameter_m * 1e3, rw.spall_mass_kg * 1e3,
      rw.max_deflection_m * 1e3, rw.material_behind_mass_kg * 1e3);
  out += fmt::format(
      "  debris cloud       at t = {:.4g} us: {:.4g} g in {} fragments "
      "(largest {:.4g} g; projectile {:.4g} g, bumper {:.4g} g)\n",
      ref.time_s * 1e6, d.mass_kg * 1e3, d.fragments, d.largest_fragment_mass_kg * 1e3,
      d.projectile.mass_kg * 1e3, d.bumper.mass_kg * 1e3);
  out += fmt::format(
      "                     leading edge {:.4g} km/s (p95 {:.4g}), radial {:.4g} "
      "km/s, half-angle {:.3g} deg\n",
      d.leading_edge_velocity_m_s * 1e-3, d.leading_edge_velocity_p95_m_s * 1e-3,
      d.radial_velocity_m_s * 1e-3, d.half_angle_deg);
  out +=
      fmt::format("  rear-wall loading  peak momentum {:.4g} N s, debris energy {:.4g} J\n",
                  v.peak_momentum_reaching_rear_wall_kg_m_s, v.peak_debris_energy_at_rear_wall_j);
  out += fmt::format("  {:<18} {:<15} {:>9} {:>10} {:>10} {:>10}\n", "layer", "mode", "failed %",
                     "hole mm", "spall g", "defl mm");
  for (const auto& l : v.layers) {
    out += fmt::format("  {:<18} {:<15} {:>9.3f} {:>10.4g} {:>10.4g} {:>10.4g}\n", l.name,
                       to_string(l.mode), 100 * l.failed_fraction, l.hole_diameter_m * 1e3,
                       l.spall_mass_kg * 1e3, l.max_deflection_m * 1e3);
  }
  return out;
}

}  // namespace sphield::postproc
