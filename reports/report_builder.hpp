#pragma once
// Builds the report of a study or of a single run: gathers the inputs (study_inputs,
// run_inputs, material_records, ble_curve), draws the figures (plots with gnuplot, particle
// figures with VTK), assembles the document and writes report.html, report.md and the figures
// folder (<report stem>_files/ beside report.html).
//
// Figures of one run (for a study: the runs that bound each point's bracket, up to
// max_rendered_runs):
//   <id>sequence.png            particles coloured by |v| at 4-6 snapshot times (seed Fig. 2)
//   <id>damage.png              intact / damaged / failed particles, whole shield at two times
//                               and a rear-wall close-up (seed Fig. 3)
//   <id>composite_damage.png    |ω_x|, |ω_y|, |ω_xy| of the composite layers (when there are any)
//   <id>rear_wall_damage_map    the rear wall's damage map (post/rear_wall_damage.csv, else
//                               computed from the last snapshot)
//   <id>rear_wall_history       rear-face deflection and failed fraction vs time (post.json)
// A study adds ballistic_limit (the curve, the BLE, the runs and the test shots).
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "reports/document.hpp"

namespace sphield::reports {

inline constexpr int sequence_width = 1800, sequence_height = 1000;
inline constexpr int damage_width = 1800, damage_height = 1150;
inline constexpr int composite_width = 1800, composite_height = 1150;

struct ReportOptions {
  std::filesystem::path input;             // STUDY/ or RUN/
  std::filesystem::path output_html;       // report.html (report.md is written beside it)
  std::filesystem::path materials_dir;     // empty: the case's (core::find_materials_dir)
  int sequence_panels = 6;                 // snapshot times in the impact sequence, [4, 6]
  int max_rendered_runs = 6;               // study: runs with particle figures
  std::optional<double> damage_threshold;  // default: post.json's thresholds, else 0.9
  bool render_particles = true;            // false: leave the VTK figures out
  std::string no_render_reason;            // said in the report when they are left out
  std::string command_line;                // for the provenance table
  std::function<void(const std::string&)> progress;  // one line per figure written; may be empty
};

struct ReportResult {
  std::filesystem::path html;
  std::filesystem::path markdown;
  std::filesystem::path figures_directory;
  std::vector<Figure> figures;
  std::vector<std::string> notices;  // what the report says is missing or left out
  std::vector<std::string>
      input_problems;  // those of the notices about missing or unreadable inputs
  /// Non-empty when the headline cannot be given (a run's verdict: post.json; a study's
  /// critical diameters: curve.csv or study.json): why. The report is written all the same.
  std::string missing_headline;
};

/// Throws core::InputError when the input is neither a study nor a run directory, and
/// std::runtime_error when the outputs cannot be written. Missing or failed parts of the inputs
/// are reported in the document, not thrown.
[[nodiscard]] ReportResult build_report(const ReportOptions& options);

/// The figures folder of a report: report.html -> report_files/.
[[nodiscard]] std::filesystem::path figures_directory_for(const std::filesystem::path& output_html);

}  // namespace sphield::reports
