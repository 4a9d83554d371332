#pragma once
// The report's plots, drawn by gnuplot (gnuplot.hpp) as PNG (pngcairo) and SVG from plain data
// structures (filled from the study and run inputs by report_builder.cpp):
//   ballistic limit curve   critical diameter (mm) vs velocity (km/s): the simulated points with
//                           the bisection bracket as error bars, the BLE drawn densely (or its
//                           points), the runs as perforated / held markers, test shots likewise
//   rear-wall damage map    failed / damaged fractions and mean / max damage vs lateral position
//   rear-wall history       deflection and failed fraction vs time, the first failure marked
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reports/document.hpp"
#include "reports/run_inputs.hpp"

namespace sphield::reports {

struct FigureSize {
  int width = 0;
  int height = 0;
};
inline constexpr FigureSize ballistic_limit_size{1200, 800};
inline constexpr FigureSize damage_map_size{1200, 600};
inline constexpr FigureSize history_size{1200, 600};

struct CurvePointPlot {
  double velocity_m_s = 0;
  std::optional<double> critical_diameter_m;
  std::optional<double> lower_m;
  std::optional<double> upper_m;
};

struct CurveSeries {
  double angle_deg = 0;
  std::vector<CurvePointPlot> points;
  std::vector<std::pair<double, double>> ble;  // (v m/s, d m)
  bool ble_dense = false;  // sampled from the equation (else the study's points)
};

struct ShotMarker {
  double velocity_m_s = 0;
  double diameter_m = 0;
  bool perforated = false;
};

struct BallisticLimitPlot {
  std::string title;
  std::string ble_label;
  std::vector<CurveSeries> series;                     // one per angle
  std::vector<ShotMarker> runs;                        // the study's runs with a verdict
  std::vector<std::pair<double, double>> failed_runs;  // (v m/s, d m) of runs without a verdict
  std::vector<ShotMarker> shots;                       // experimental overlay shots
};

inline constexpr FigureSize validation_size{1200, 800};

/// One shot of a validation (sphield-validate): where it sits against the BLE and whether the
/// simulation got it right.
struct ValidationMarker {
  double velocity_m_s = 0;
  double d_over_dc = 0;  // projectile diameter / the BLE's critical diameter
  bool test_perforated = false;
  std::optional<bool> right;  // nullopt: no simulated verdict (run failed or not run yet)
};

struct ValidationPlot {
  std::string title;
  std::vector<ValidationMarker> shots;
};

/// d / d_c(BLE) against velocity, the BLE's limit (1) as a line, each shot marked by its test
/// result (triangle up: perforated, down: held) and by the simulation's (filled green: right,
/// red: wrong, grey open: no verdict). Throws std::runtime_error with no shot or if gnuplot fails.
[[nodiscard]] Figure plot_validation(const ValidationPlot& plot,
                                     const std::filesystem::path& directory, const std::string& id,
                                     const std::string& caption);

/// Draws the ballistic-limit figure into directory/<id>.png and <id>.svg. Throws
/// std::runtime_error when there is nothing to draw or gnuplot fails.
[[nodiscard]] Figure plot_ballistic_limit(const BallisticLimitPlot& plot,
                                          const std::filesystem::path& directory,
                                          const std::string& id, const std::string& caption);

struct DamageMapPlot {
  std::string title;
  std::string lateral_label;  // "radius r (mm)" or "lateral position x (mm)"
  std::vector<DamageMapRow> rows;
  double damage_threshold = 0.9;
};
[[nodiscard]] Figure plot_damage_map(const DamageMapPlot& plot,
                                     const std::filesystem::path& directory, const std::string& id,
                                     const std::string& caption);

struct HistoryPoint {
  double time_s = 0;
  double deflection_m = 0;
  double failed_fraction = 0;
};
struct HistoryPlot {
  std::string title;
  std::vector<HistoryPoint> points;
  std::optional<double> failure_time_s;
};
[[nodiscard]] Figure plot_history(const HistoryPlot& plot, const std::filesystem::path& directory,
                                  const std::string& id, const std::string& caption);

}  // namespace sphield::reports
