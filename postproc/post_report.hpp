#pragma once
// The post-processor's outputs as text: post.json, fragments.csv and the summary table on
// stdout. Pure functions of the analysis results (the files are written by run_directory).
//
// post.json (SI units, unit in the key name; the keys of docs/outputs.md first):
//   perforated        bool: the rear wall failed in the sense of the ballistic limit equations,
//                     i.e. perforation OR detached spall (failure_mode != "none"); the study
//                     driver brackets the critical diameter on it
//   failure_mode      "none" | "detached_spall" | "perforation" (layer_integrity.hpp)
//   rear_wall         {failed_fraction, hole_diameter_m, spall_mass_kg, max_deflection_m,
//                      through_path, material_behind_mass_kg, failed_flag_fraction, name, body}
//   debris_cloud      {mass_kg, fragments, leading_edge_velocity_m_s, radial_velocity_m_s,
//                      half_angle_deg, leading_edge_velocity_p95_m_s, momentum_kg_m_s [3],
//                      kinetic_energy_j, largest_fragment_mass_kg, mass_distribution [...],
//                      contributions {projectile, bumper, other: {mass_kg,
//                      axial_momentum_kg_m_s, kinetic_energy_j}}, reference_time_s,
//                      reference_snapshot}  (debris_cloud.hpp; reference: run_analysis.hpp)
//   rear_wall_loading {peak_debris_mass_kg, peak_debris_axial_momentum_kg_m_s,
//                      peak_debris_kinetic_energy_j, peak_momentum_reaching_wall_kg_m_s,
//                      peak_wall_kinetic_energy_j}
//   failure_time_s    time of the first snapshot showing failure (null if none)
//   layers            [{name, body, failure_mode, through_path, hole_diameter_m, spall_mass_kg,
//                       max_deflection_m, failed_fraction}] front to back
//   thresholds        {damage_threshold, link_factor, velocity_threshold_m_s}
//   time_series       [{time_s, snapshot, failure_mode, fragments, rear_wall {...},
//                       debris_cloud {...}, rear_wall_loading {...}}] one per snapshot
//   snapshots, dimension, spacing_m, warnings, sphield_version, git_revision (of sphield-post,
//                     core/build_info.hpp)
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/build_info.hpp"
#include "postproc/post_options.hpp"
#include "postproc/run_analysis.hpp"

namespace sphield::postproc {

struct RunInfo {
  std::string version = core::sphield_version();  // this build's sphield version
  std::vector<std::string> warnings;              // e.g. case text unreadable, frame from particles
  std::string solver_status;                      // summary.json's status, "" when absent
  std::string git_revision = core::git_revision();  // this build's git revision or "unknown"
};

[[nodiscard]] nlohmann::json post_json(const RunVerdict& verdict,
                                       const std::vector<SnapshotAnalysis>& snapshots,
                                       const ShieldFrame& frame, const PostOptions& options,
                                       const RunInfo& info);

/// fragments.csv: id,mass_kg,velocity_x_m_s,velocity_y_m_s,velocity_z_m_s,speed_m_s,size_m,body,
/// particles,centre_x_m,centre_y_m,centre_z_m,debris_mass_kg, then one mass_<body>_kg column per
/// body; one line per fragment, by id (decreasing mass). debris may be empty (debris_mass_kg 0).
[[nodiscard]] std::string fragments_csv(const Fragmentation& fragments,
                                        const std::vector<std::string>& body_names,
                                        const std::vector<double>& particle_mass,
                                        const std::vector<char>& debris);

/// The summary table printed on stdout: verdict, rear wall, debris cloud, per-layer lines.
[[nodiscard]] std::string summary_table(const RunVerdict& verdict,
                                        const std::vector<SnapshotAnalysis>& snapshots,
                                        const ShieldFrame& frame);

}  // namespace sphield::postproc
