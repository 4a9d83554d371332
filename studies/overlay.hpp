#pragma once
// Test shots beside a study: read a CSV in the schema of the pyBLOSSUM hypervelocity test
// database (S. Ryan; a header row, then a units row, then one shot per row; the columns are
// listed in overlay.cpp and docs/study-reference.md), keep the shots fired at a shield close to
// the study's, and put each beside the study's verdict for the same conditions.
//
// Close (each a relative tolerance of OverlaySettings, defaults in study_file.hpp):
//   bumper thickness and rear-wall thickness within thickness_tolerance,
//   bumper and rear-wall density within density_tolerance,
//   standoff within standoff_tolerance,
//   stuffing + MLI areal density within areal_density_tolerance of the study's intermediate
//   layers (a study without intermediate layers takes shots without stuffing only).
// The verdict for a close shot: a run of the study at the same velocity (velocity_tolerance),
// angle (angle_tolerance) and diameter (diameter_tolerance), the nearest in diameter; else the
// curve's prediction: the critical diameter at the shot's angle, interpolated linearly in
// velocity between the two nearest points around the shot's velocity (or the nearest point if
// within velocity_tolerance), d >= d_c meaning perforated. Shots whose projectile density
// differs from the study's (density_tolerance) are listed but left out of the agreement count.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "studies/case_runner.hpp"
#include "studies/study_file.hpp"

namespace sphield::studies {

struct TestShot {
  int line = 0;  // in the CSV file
  std::string source, shot_id, projectile_material;
  double projectile_density_kg_m3 = 0;
  double diameter_m = 0;
  double angle_rad = 0;
  double velocity_m_s = 0;
  double mli_areal_density_kg_m2 = 0;
  double bumper_thickness_m = 0;
  double bumper_density_kg_m3 = 0;
  double stuffing_areal_density_kg_m2 = 0;
  double standoff_m = 0;
  double rear_wall_thickness_m = 0;
  double rear_wall_density_kg_m3 = 0;
  double rear_wall_yield_pa = 0;  // 0 when the row leaves it empty
  bool perforated = false;
};

/// A data row left out (a required value is empty, e.g. a shot without its angle).
struct SkippedShot {
  int line = 0;
  std::string reason;
};

/// Reads the CSV; a missing column, a units row that differs from the schema's (cm, g/cm3,
/// km/s, deg, g/cm2, ksi) or an unreadable number is a core::InputError naming the line.
/// Rows with an empty required value are left out and listed in *skipped (if given).
[[nodiscard]] std::vector<TestShot> read_test_shots(const std::filesystem::path& csv,
                                                    std::vector<SkippedShot>* skipped = nullptr);

/// Whether a shot's shield is close to the study's (see above).
[[nodiscard]] bool shield_is_close(const TestShot& shot, const ShieldSummary& shield,
                                   const OverlaySettings& o);

/// One point of the simulated curve, for the prediction.
struct CurvePoint {
  double velocity_m_s = 0;
  double angle_rad = 0;
  std::optional<double> critical_diameter_m;
};

/// The overlay section of study.json: settings, counts and one entry per close shot.
[[nodiscard]] nlohmann::json overlay_json(const StudyDefinition& study,
                                          const std::vector<TestShot>& shots,
                                          const std::vector<SkippedShot>& skipped,
                                          const std::vector<CaseResult>& runs,
                                          const std::vector<CurvePoint>& curve);

}  // namespace sphield::studies
