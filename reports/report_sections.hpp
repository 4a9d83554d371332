#pragma once
// The sections of a report, one source file each (report_builder.cpp picks the kind of report):
//   report_run_tables.cpp        the runs table, a run's rear-wall / debris and solver tables
//   report_shield.cpp            "Shield and materials": layers, projectile, settings, materials
//   report_run_figures.cpp       a run's figures: damage-state table, rear-wall history and map
//   report_particle_figures.cpp  a run's VTK figures: impact sequence, damage, composite damage
//   report_provenance.cpp        "Provenance": the builds that made the inputs
//   report_single_run.cpp        the report of one run
//   report_study.cpp             the report of a study
// Internal to sphield::reports.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/case.hpp"
#include "core/particle_set.hpp"
#include "postproc/shield_frame.hpp"
#include "reports/report_context.hpp"
#include "reports/run_inputs.hpp"
#include "reports/study_inputs.hpp"

namespace sphield::reports::detail {

// ---- report_run_tables.cpp

/// One row of the runs table.
struct RunRow {
  std::string id;
  std::optional<double> diameter_m, velocity_m_s, angle_deg;
  std::optional<studies::Verdict> verdict;  // none: the run has no verdict (yet)
  std::string no_verdict = "unfinished";    // what the verdict column says then
  std::string failure_mode;
  std::optional<double> wall_seconds;
  std::string status;  // solver status, run message, what is missing
  const RunInputs* run = nullptr;
};
[[nodiscard]] Table runs_table(const std::vector<RunRow>& rows);
/// The run's status for the table: the solver's status, else what is missing.
[[nodiscard]] std::string run_status(const RunInputs* run, const std::string& message);
/// The solver summary of summary.json (nothing without it).
void solver_table(Context& ctx, const RunInputs& run);
/// Rear wall and debris cloud, every layer, and sphield-post's warnings as notices (those that
/// repeat the solver's status left out).
void post_tables(Context& ctx, const nlohmann::json& post, const std::string& solver_status);

// ---- report_shield.cpp

/// Layers, projectile, case settings and the materials with their sources. study: the case is
/// a study's base case (its projectile varies).
void shield_tables(Context& ctx, const core::Case& c, const std::filesystem::path& materials_dir,
                   bool study);

// ---- report_run_figures.cpp, report_particle_figures.cpp

struct RunFigureRequest {
  const RunInputs* run = nullptr;
  std::string prefix;  // figure id prefix ("" for a single run)
  std::string label;   // "d = 3 mm, 6.5 km/s"
  std::filesystem::path materials_dir;
  double damage_threshold = default_damage_threshold;
};
/// Every figure of one run, and its damage-state table.
void run_figures(Context& ctx, const RunFigureRequest& req);
/// The particle figures (impact sequence, damage, composite damage when rendering is possible),
/// then the damage-state table and the rear-wall damage map.
void particle_figures(Context& ctx, const RunFigureRequest& req);
/// Particle counts by damage state per body at the last snapshot.
void damage_state_table(Context& ctx, const core::ParticleSet& last, double threshold);
/// Rear-face deflection and failed fraction over time (post.json's time series).
void history_figure(Context& ctx, const RunFigureRequest& req);
/// The rear wall's damage map: post/rear_wall_damage.csv, else computed from `last`.
void damage_map_figure(Context& ctx, const RunFigureRequest& req, const core::ParticleSet* last,
                       const postproc::ShieldFrame* frame);

// ---- report_provenance.cpp

/// The sphield builds that made a report's inputs: "0.1.0 (git 8f48aec)" per distinct build,
/// from the files' sphield_version and git_revision (older files: the version text alone).
struct BuildVersions {
  std::set<std::string> study;  // study.json
  std::set<std::string> solve;  // summary.json
  std::set<std::string> post;   // post.json
};
[[nodiscard]] std::optional<std::string> build_of(const nlohmann::json& j);
/// Adds the builds of a run's summary.json and post.json.
void run_versions(const RunInputs& run, BuildVersions& versions);
/// The provenance table: the builds, the `extra` rows, the input, the date and the command.
void provenance_table(Context& ctx, const std::vector<std::pair<std::string, std::string>>& extra,
                      const BuildVersions& versions, bool study);

// ---- report_single_run.cpp, report_study.cpp

void single_run_report(Context& ctx, const RunInputs& run);
void study_report(Context& ctx, const StudyInputs& study);

}  // namespace sphield::reports::detail
