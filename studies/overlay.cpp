#include "studies/overlay.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>

#include "core/input_error.hpp"
#include "studies/ble.hpp"
#include "studies/detail/driver_support.hpp"

namespace sphield::studies {
namespace fs = std::filesystem;
using core::InputError;

using detail::split_csv_line;

namespace {

constexpr double deg = std::numbers::pi / 180.0;

// Columns the overlay reads, with the unit the schema's units row must give (empty: no unit).
struct Column {
  const char* name;
  const char* unit;
  bool required;
};
constexpr Column columns[] = {
    {"source", "-", false},          {"shotID", "-", false},
    {"proj_mat", "", false},         {"proj_density", "g/cm3", true},
    {"proj_diam", "cm", true},       {"angle", "deg", true},
    {"velocity", "km/s", true},      {"MLI_AD", "g/cm2", false},
    {"bumper_thick", "cm", true},    {"bumper_density", "g/cm3", true},
    {"stuffing_AD", "g/cm2", false}, {"standoff", "cm", true},
    {"wall_thick", "cm", true},      {"wall_density", "g/cm3", true},
    {"wall_yield", "ksi", false},    {"result", "", true},
};

/// "source, shotID, proj_mat, proj_density [g/cm3], ..." for the messages.
std::string column_list() {
  std::string out;
  for (const auto& c : columns) {
    out += (out.empty() ? "" : ", ") + std::string(c.name);
    if (c.unit[0] != '\0' && std::string(c.unit) != "-") out += " [" + std::string(c.unit) + "]";
  }
  return out;
}

double relative_difference(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

std::vector<TestShot> read_test_shots(const fs::path& csv, std::vector<SkippedShot>* skipped) {
  std::ifstream in(csv);
  if (!in)
    throw InputError(
        core::input_error_text(csv.string(), 0, "", "", "cannot read the test-shot CSV"));
  auto fail = [&](int line, const std::string& key, const std::string& value,
                  const std::string& reason) {
    throw InputError(core::input_error_text(csv.string(), line, key, value, reason));
  };
  std::string header_line, units_line;
  if (!std::getline(in, header_line) || !std::getline(in, units_line))
    fail(1, "", "", "needs a header row and a units row");
  if (header_line.starts_with("\xEF\xBB\xBF")) header_line.erase(0, 3);  // UTF-8 byte order mark
  const auto header = split_csv_line(header_line);
  const auto units = split_csv_line(units_line);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < header.size(); ++i) index[header[i]] = i;
  for (const auto& c : columns) {
    const auto it = index.find(c.name);
    if (it == index.end())
      fail(1, c.name, "", "missing column (the columns read: " + column_list() + ")");
    const std::string unit = it->second < units.size() ? units[it->second] : "";
    if (std::string(c.unit) != "-" && unit != c.unit) {
      fail(2, c.name, unit, fmt::format("the units row must give '{}' for this column", c.unit));
    }
  }
  std::vector<TestShot> shots;
  std::string line;
  int line_number = 2;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" ,\r") == std::string::npos) continue;  // blank row
    const auto f = split_csv_line(line);
    auto text = [&](const char* name) -> std::string {
      const std::size_t i = index.at(name);
      return i < f.size() ? f[i] : std::string();
    };
    std::string missing;
    auto number = [&](const char* name, bool required) {
      const std::string t = text(name);
      if (t.empty()) {
        if (required && missing.empty()) missing = std::string("no value for ") + name;
        return 0.0;
      }
      double v = 0;
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc{} || end != t.data() + t.size() || !std::isfinite(v))
        fail(line_number, name, t, "not a number");
      return v;
    };
    TestShot s;
    s.line = line_number;
    s.source = text("source");
    s.shot_id = text("shotID");
    s.projectile_material = text("proj_mat");
    s.projectile_density_kg_m3 = number("proj_density", true) * 1000.0;
    s.diameter_m = number("proj_diam", true) * 0.01;
    s.angle_rad = number("angle", true) * deg;
    s.velocity_m_s = number("velocity", true) * 1000.0;
    s.mli_areal_density_kg_m2 = number("MLI_AD", false) * 10.0;
    s.bumper_thickness_m = number("bumper_thick", true) * 0.01;
    s.bumper_density_kg_m3 = number("bumper_density", true) * 1000.0;
    s.stuffing_areal_density_kg_m2 = number("stuffing_AD", false) * 10.0;
    s.standoff_m = number("standoff", true) * 0.01;
    s.rear_wall_thickness_m = number("wall_thick", true) * 0.01;
    s.rear_wall_density_kg_m3 = number("wall_density", true) * 1000.0;
    s.rear_wall_yield_pa = number("wall_yield", false) * pa_per_ksi;
    const std::string result = text("result");
    if (result.empty() && missing.empty()) missing = "no value for result";
    if (!missing.empty()) {
      if (skipped != nullptr) skipped->push_back({line_number, missing});
      continue;
    }
    if (result == "P") {
      s.perforated = true;
    } else if (result == "NP") {
      s.perforated = false;
    } else {
      fail(line_number, "result", result, "must be P or NP");
    }
    shots.push_back(s);
  }
  return shots;
}

bool shield_is_close(const TestShot& shot, const ShieldSummary& sh, const OverlaySettings& o) {
  if (relative_difference(shot.bumper_thickness_m, sh.bumper_thickness_m) > o.thickness_tolerance)
    return false;
  if (relative_difference(shot.rear_wall_thickness_m, sh.rear_wall_thickness_m) >
      o.thickness_tolerance)
    return false;
  if (relative_difference(shot.bumper_density_kg_m3, sh.bumper_density_kg_m3) > o.density_tolerance)
    return false;
  if (relative_difference(shot.rear_wall_density_kg_m3, sh.rear_wall_density_kg_m3) >
      o.density_tolerance)
    return false;
  if (relative_difference(shot.standoff_m, sh.standoff_m) > o.standoff_tolerance) return false;
  const double shot_ad = shot.stuffing_areal_density_kg_m2 + shot.mli_areal_density_kg_m2;
  if (sh.intermediate_areal_density_kg_m2 <= 0) return shot_ad <= 0;
  return relative_difference(shot_ad, sh.intermediate_areal_density_kg_m2) <=
         o.areal_density_tolerance;
}

namespace {

/// The closest run (in diameter) at the shot's velocity, angle and diameter within the
/// tolerances, a failed run never; nullptr when there is none.
const CaseResult* matching_run(const TestShot& shot, const std::vector<CaseResult>& runs,
                               const OverlaySettings& o) {
  const CaseResult* best = nullptr;
  for (const auto& r : runs) {
    if (r.verdict == Verdict::failed) continue;
    if (relative_difference(r.velocity_m_s, shot.velocity_m_s) > o.velocity_tolerance) continue;
    if (std::abs(r.angle_rad - shot.angle_rad) > o.angle_tolerance_rad) continue;
    if (relative_difference(r.diameter_m, shot.diameter_m) > o.diameter_tolerance) continue;
    if (best == nullptr ||
        std::abs(r.diameter_m - shot.diameter_m) < std::abs(best->diameter_m - shot.diameter_m))
      best = &r;
  }
  return best;
}

/// The simulated critical diameter at the shot's angle and velocity: the curve interpolated in
/// velocity, else its point at the shot's velocity within the tolerance; `how` says which.
std::optional<double> curve_diameter(const TestShot& shot, const std::vector<CurvePoint>& curve,
                                     const OverlaySettings& o, std::string& how) {
  std::vector<CurvePoint> same_angle;
  for (const auto& p : curve) {
    if (p.critical_diameter_m && std::abs(p.angle_rad - shot.angle_rad) <= o.angle_tolerance_rad)
      same_angle.push_back(p);
  }
  std::sort(same_angle.begin(), same_angle.end(), [](const CurvePoint& a, const CurvePoint& b) {
    return a.velocity_m_s < b.velocity_m_s;
  });
  std::optional<double> dc;
  for (std::size_t i = 0; i + 1 < same_angle.size(); ++i) {
    const auto& a = same_angle[i];
    const auto& b = same_angle[i + 1];
    if (shot.velocity_m_s >= a.velocity_m_s && shot.velocity_m_s <= b.velocity_m_s) {
      const double f = (shot.velocity_m_s - a.velocity_m_s) / (b.velocity_m_s - a.velocity_m_s);
      dc = *a.critical_diameter_m + f * (*b.critical_diameter_m - *a.critical_diameter_m);
      how = "curve interpolation";
    }
  }
  if (!dc) {
    for (const auto& p : same_angle) {
      if (relative_difference(p.velocity_m_s, shot.velocity_m_s) <= o.velocity_tolerance) {
        dc = p.critical_diameter_m;
        how = "nearest curve point";
      }
    }
  }
  return dc;
}

/// The simulated verdict of a shot into e["simulated"]: from a run at the same conditions, else
/// from the curve; empty (null) when neither gives one.
std::optional<bool> simulated_verdict_of(const TestShot& shot, const std::vector<CaseResult>& runs,
                                         const std::vector<CurvePoint>& curve,
                                         const OverlaySettings& o, nlohmann::json& e) {
  if (const CaseResult* best = matching_run(shot, runs, o)) {
    const bool perforated = best->verdict == Verdict::perforated;
    e["simulated"] = {{"from", "run"},
                      {"id", best->id},
                      {"perforated", perforated},
                      {"failure_mode", best->failure_mode}};
    return perforated;
  }
  std::string how;
  const std::optional<double> dc = curve_diameter(shot, curve, o, how);
  if (!dc) {
    e["simulated"] = nullptr;
    return std::nullopt;
  }
  const bool perforated = shot.diameter_m >= *dc;
  e["simulated"] = {{"from", how}, {"critical_diameter_m", *dc}, {"perforated", perforated}};
  return perforated;
}

/// A close shot's entry: the shot, the BLE for its own projectile density, the simulated
/// verdict and whether they agree.
nlohmann::json shot_entry(const StudyDefinition& study, const TestShot& shot,
                          const std::vector<CaseResult>& runs, const std::vector<CurvePoint>& curve,
                          bool& compared, bool& agrees) {
  const OverlaySettings& o = *study.overlay;
  nlohmann::json e = {{"line", shot.line},
                      {"source", shot.source},
                      {"shot_id", shot.shot_id},
                      {"projectile_material", shot.projectile_material},
                      {"projectile_density_kg_m3", shot.projectile_density_kg_m3},
                      {"diameter_m", shot.diameter_m},
                      {"velocity_m_s", shot.velocity_m_s},
                      {"angle_deg", shot.angle_rad / deg},
                      {"test_perforated", shot.perforated}};
  const bool same_projectile =
      relative_difference(shot.projectile_density_kg_m3, study.projectile_density_kg_m3) <=
      o.density_tolerance;
  e["same_projectile_density"] = same_projectile;
  // The BLE for the shot's own projectile density (the shot's d_c, not the study's).
  e["ble_diameter_m"] = nullptr;
  if (study.has_ble) {
    try {
      const double dc = critical_diameter(study.ble, shot.projectile_density_kg_m3,
                                          shot.velocity_m_s, shot.angle_rad);
      e["ble_diameter_m"] = dc;
      e["ble_perforated"] = shot.diameter_m >= dc;
    } catch (const std::invalid_argument&) {
      // outside the equation's domain (e.g. 90 deg): no BLE verdict
    }
  }
  const std::optional<bool> simulated = simulated_verdict_of(shot, runs, curve, o, e);
  compared = simulated && same_projectile;
  agrees = compared && *simulated == shot.perforated;
  if (compared) e["agrees"] = agrees;
  return e;
}

}  // namespace

nlohmann::json overlay_json(const StudyDefinition& study, const std::vector<TestShot>& shots,
                            const std::vector<SkippedShot>& skipped,
                            const std::vector<CaseResult>& runs,
                            const std::vector<CurvePoint>& curve) {
  const OverlaySettings& o = *study.overlay;
  nlohmann::json out;
  out["csv"] = o.csv.string();
  out["rule"] = {
      {"thickness_tolerance", o.thickness_tolerance},
      {"density_tolerance", o.density_tolerance},
      {"standoff_tolerance", o.standoff_tolerance},
      {"areal_density_tolerance", o.areal_density_tolerance},
      {"velocity_tolerance", o.velocity_tolerance},
      {"angle_tolerance_deg", o.angle_tolerance_rad / deg},
      {"diameter_tolerance", o.diameter_tolerance},
      {"description",
       "shield close: bumper and rear-wall thickness, density, standoff and stuffing+MLI areal "
       "density within the relative tolerances; verdict from a run at the same velocity, angle and "
       "diameter, else from the simulated curve (d >= d_c interpolated in velocity)"}};
  out["shots_in_file"] = shots.size();
  nlohmann::json skipped_rows = nlohmann::json::array();
  for (const auto& k : skipped) skipped_rows.push_back({{"line", k.line}, {"reason", k.reason}});
  out["skipped_rows"] = skipped_rows;
  nlohmann::json listed = nlohmann::json::array();
  int compared = 0, agree = 0;
  for (const auto& shot : shots) {
    if (!shield_is_close(shot, study.shield, o)) continue;
    bool shot_compared = false, shot_agrees = false;
    listed.push_back(shot_entry(study, shot, runs, curve, shot_compared, shot_agrees));
    compared += shot_compared ? 1 : 0;
    agree += shot_agrees ? 1 : 0;
  }
  out["close_shots"] = listed.size();
  out["compared"] = compared;
  out["agreeing"] = agree;
  out["shots"] = listed;
  return out;
}

}  // namespace sphield::studies
