#include "studies/validation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <ostream>

#include "core/build_info.hpp"
#include "core/case.hpp"
#include "core/input_error.hpp"
#include "studies/ble.hpp"
#include "studies/detail/driver_support.hpp"
#include "studies/process.hpp"

namespace sphield::studies {
namespace fs = std::filesystem;
using core::InputError;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double deg = std::numbers::pi / 180.0;

// The database's columns, with the unit its units row must give ("" : not checked).
struct Column {
  const char* name;
  const char* unit;
};
constexpr Column columns[] = {
    {"source", ""},
    {"shotID", ""},
    {"proj_mat", ""},
    {"proj_density", "g/cm3"},
    {"proj_diam", "cm"},
    {"angle", "deg"},
    {"velocity", "km/s"},
    {"bumper_mat", ""},
    {"bumper_density", "g/cm3"},
    {"bumper_thick", "cm"},
    {"standoff", "cm"},
    {"wall_mat", ""},
    {"wall_density", "g/cm3"},
    {"wall_yield", "ksi"},
    {"wall_thick", "cm"},
    {"result", ""},
};

std::string file_safe(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '.' || c == '_') {
      out += c;
    } else if (c != ' ' || !out.empty()) {
      out += '-';
    }
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "shot" : out;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::string verdict_word(bool perforated) { return perforated ? "perforated" : "not_perforated"; }

nlohmann::json confusion_json(const Confusion& c) {
  return {{"true_positive", c.true_positive},
          {"false_positive", c.false_positive},
          {"true_negative", c.true_negative},
          {"false_negative", c.false_negative},
          {"undecided", c.undecided},
          {"shots", c.total()},
          {"right", c.right()},
          {"share_right", c.share_right()}};
}

void count(Confusion& c, bool test_perforated, const std::string& verdict) {
  if (verdict == "undecided") {
    ++c.undecided;
  } else if (verdict == "perforated") {
    ++(test_perforated ? c.true_positive : c.false_positive);
  } else {
    ++(test_perforated ? c.false_negative : c.true_negative);
  }
}

}  // namespace

double Confusion::share_right() const {
  return total() > 0 ? static_cast<double>(right()) / total() : 0.0;
}

std::vector<WhippleShot> read_whipple_shots(const fs::path& csv,
                                            std::vector<SkippedShot>* skipped) {
  std::ifstream in(csv);
  if (!in)
    throw InputError(
        core::input_error_text(csv.string(), 0, "", "", "cannot read the test database"));
  auto fail = [&](int line, const std::string& key, const std::string& value,
                  const std::string& reason) {
    throw InputError(core::input_error_text(csv.string(), line, key, value, reason));
  };
  std::string header_line, units_line;
  if (!std::getline(in, header_line) || !std::getline(in, units_line)) {
    fail(1, "", "", "needs a header row and a units row");
  }
  if (header_line.starts_with("\xEF\xBB\xBF")) header_line.erase(0, 3);  // UTF-8 byte order mark
  const auto header = detail::split_csv_line(header_line);
  const auto units = detail::split_csv_line(units_line);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < header.size(); ++i) index[trimmed(header[i])] = i;
  for (const auto& c : columns) {
    const auto it = index.find(c.name);
    if (it == index.end())
      fail(1, c.name, "", "missing column (schema of the pyBLOSSUM Whipple database)");
    const std::string unit = it->second < units.size() ? trimmed(units[it->second]) : "";
    if (*c.unit != '\0' && unit != c.unit) {
      fail(2, c.name, unit, fmt::format("the units row must give '{}' for this column", c.unit));
    }
  }
  std::vector<WhippleShot> shots;
  std::string line;
  int line_number = 2;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" ,\r") == std::string::npos) continue;  // blank row
    const auto f = detail::split_csv_line(line);
    auto text = [&](const char* name) {
      const std::size_t i = index.at(name);
      return i < f.size() ? trimmed(f[i]) : std::string();
    };
    std::string missing;
    auto number = [&](const char* name) {
      const std::string t = text(name);
      if (t.empty()) {
        if (missing.empty()) missing = std::string("no value for ") + name;
        return 0.0;
      }
      double v = 0;
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc{} || end != t.data() + t.size() || !std::isfinite(v))
        fail(line_number, name, t, "not a number");
      return v;
    };
    WhippleShot s;
    s.line = line_number;
    s.series = text("source");
    s.shot_id = text("shotID");
    s.projectile_alloy = text("proj_mat");
    s.bumper_alloy = text("bumper_mat");
    s.wall_alloy = text("wall_mat");
    s.projectile_density_kg_m3 = number("proj_density") * 1000.0;
    s.diameter_m = number("proj_diam") * 0.01;
    s.angle_rad = number("angle") * deg;
    s.velocity_m_s = number("velocity") * 1000.0;
    s.bumper_density_kg_m3 = number("bumper_density") * 1000.0;
    s.bumper_thickness_m = number("bumper_thick") * 0.01;
    s.standoff_m = number("standoff") * 0.01;
    s.wall_density_kg_m3 = number("wall_density") * 1000.0;
    s.wall_yield_pa = number("wall_yield") * pa_per_ksi;
    s.wall_thickness_m = number("wall_thick") * 0.01;
    const std::string result = text("result");
    if (result.empty() && missing.empty()) missing = "no value for result";
    if (!missing.empty()) {
      if (skipped != nullptr) skipped->push_back({line_number, "", missing});
      continue;
    }
    if (result == "P") {
      s.perforated = true;
    } else if (result != "NP") {
      fail(line_number, "result", result, "must be P (perforated) or NP (not perforated)");
    }
    for (const auto& [name, value] : {std::pair{"proj_density", s.projectile_density_kg_m3},
                                      {"proj_diam", s.diameter_m},
                                      {"velocity", s.velocity_m_s},
                                      {"bumper_density", s.bumper_density_kg_m3},
                                      {"bumper_thick", s.bumper_thickness_m},
                                      {"standoff", s.standoff_m},
                                      {"wall_density", s.wall_density_kg_m3},
                                      {"wall_yield", s.wall_yield_pa},
                                      {"wall_thick", s.wall_thickness_m}}) {
      if (!(value > 0)) fail(line_number, name, text(name), "must be > 0");
    }
    if (!(s.angle_rad >= 0 && s.angle_rad < 90 * deg))
      fail(line_number, "angle", text("angle"), "must be in [0, 90) deg");
    shots.push_back(std::move(s));
  }
  return shots;
}

std::optional<AlloyMapping> library_alloy(const std::string& name) {
  static const std::map<std::string, AlloyMapping> known = {
      {"AA2017-T4", {"Al2017-T4", ""}},
      {"AA2024-T3", {"Al2024-T3", ""}},
      {"AA6061-T6", {"Al6061-T6", ""}},
      {"AA7075-T6", {"Al7075-T6", ""}},
      {"AA1100-O", {"Al1100-O", ""}},
      {"AA2219-T87", {"Al2219-T87", ""}},
      {"AA6061-T651",
       {"Al6061-T6", "AA6061-T651 (T6, stress-relieved by stretching) run as Al6061-T6"}},
      {"AA2219-T851",
       {"Al2219-T87",
        "AA2219-T851 (another precipitation-hardened temper of 2219) run as Al2219-T87"}},
      {"AA99.9%",
       {"Al1100-O", "AA99.9% (commercially pure aluminium) run as Al1100-O (99.0 % Al, annealed)"}},
  };
  const auto it = known.find(name);
  if (it == known.end()) return std::nullopt;
  return it->second;
}

LayerWidths layer_widths(const WhippleShot& shot) {
  const double d = shot.diameter_m;
  return {std::max(12.0 * d, 30.0 * shot.bumper_thickness_m), 2.0 * shot.standoff_m + 4.0 * d};
}

double shot_ble_diameter(const WhippleShot& shot) {
  const WhippleShield shield{shot.bumper_thickness_m, shot.bumper_density_kg_m3, shot.standoff_m,
                             shot.wall_thickness_m, shot.wall_yield_pa};
  return whipple_critical_diameter(shield, shot.projectile_density_kg_m3, shot.velocity_m_s,
                                   shot.angle_rad);
}

std::vector<PlannedShot> plan_validation(const std::vector<WhippleShot>& shots,
                                         const ValidationFilters& filters,
                                         const ValidationSettings& settings,
                                         std::vector<SkippedShot>* skipped) {
  std::vector<PlannedShot> plan;
  std::map<std::string, int> ids;
  for (const WhippleShot& s : shots) {
    if (filters.max_shots && plan.size() >= *filters.max_shots) break;
    if (s.velocity_m_s < filters.min_velocity_m_s || s.velocity_m_s > filters.max_velocity_m_s)
      continue;
    if (!filters.oblique && s.angle_rad != 0.0) continue;
    if (filters.max_standoff_m && s.standoff_m > *filters.max_standoff_m) continue;
    if (!filters.series.empty() && !filters.series.contains(s.series)) continue;
    PlannedShot p;
    p.shot = s;
    p.ble_diameter_m = shot_ble_diameter(s);
    if (filters.near_limit &&
        !(std::abs(s.diameter_m / p.ble_diameter_m - 1.0) < *filters.near_limit))
      continue;
    std::string id = file_safe(s.series) + "_" + file_safe(s.shot_id);
    if (ids[id]++ > 0) id += fmt::format("_L{}", s.line);
    p.id = id;
    std::string missing;
    for (const auto& [alloy, role, target] :
         {std::tuple{&s.projectile_alloy, "projectile", &p.projectile_material},
          {&s.bumper_alloy, "bumper", &p.bumper_material},
          {&s.wall_alloy, "rear wall", &p.wall_material}}) {
      const auto m = library_alloy(*alloy);
      if (!m) {
        if (missing.empty())
          missing = fmt::format("the {} alloy '{}' is not in the material library", role, *alloy);
        continue;
      }
      *target = m->material;
      if (!m->surrogate.empty() &&
          std::find(p.surrogates.begin(), p.surrogates.end(), m->surrogate) == p.surrogates.end()) {
        p.surrogates.push_back(m->surrogate);
      }
    }
    if (!missing.empty()) {
      if (skipped != nullptr) skipped->push_back({s.line, id, missing});
      continue;
    }
    // N particles through the bumper, and at least N through the rear wall and across the
    // projectile where those are thinner (a 9.5 mm bumper before a 1.6 mm rear wall).
    p.spacing_m = std::min({s.bumper_thickness_m, s.wall_thickness_m, s.diameter_m}) /
                  settings.bumper_particles;
    p.rear_wall_front_m = s.bumper_thickness_m + s.standoff_m;
    const double path = p.spacing_m + s.bumper_thickness_m + s.standoff_m + s.wall_thickness_m;
    p.end_time_s = settings.transit_factor * path / (s.velocity_m_s * std::cos(s.angle_rad)) +
                   settings.after_arrival_s;
    p.case_toml = shot_case_toml(p, settings);
    try {
      const core::Case c =
          core::read_case_text(p.case_toml, fs::path("shots") / (id + ".toml"), settings.case_set);
      p.estimated_particles = core::estimated_particles(c);
    } catch (const InputError& e) {
      if (skipped != nullptr)
        skipped->push_back({s.line, id, std::string("its case is refused: ") + e.what()});
      continue;
    }
    if (filters.max_particles && p.estimated_particles > *filters.max_particles) {
      if (skipped != nullptr) {
        skipped->push_back(
            {s.line, id,
             fmt::format("about {:.3g} particles, above the limit of {:.3g} (--max-particles)",
                         p.estimated_particles, *filters.max_particles)});
      }
      continue;
    }
    plan.push_back(std::move(p));
  }
  return plan;
}

std::string shot_case_toml(const PlannedShot& p, const ValidationSettings& settings) {
  const WhippleShot& s = p.shot;
  const LayerWidths w = layer_widths(s);
  std::string t = fmt::format(
      "# sphield-validate: shot {} of {} (line {} of the test database), test result {}.\n"
      "# Alloys: projectile {}, bumper {}, rear wall {} (database names).\n",
      s.shot_id, s.series, s.line, s.perforated ? "P (perforated)" : "NP (not perforated)",
      s.projectile_alloy, s.bumper_alloy, s.wall_alloy);
  for (const auto& note : p.surrogates) t += "# Surrogate: " + note + ".\n";
  const bool normal = s.angle_rad == 0.0;
  t += fmt::format(
      "[case]\n"
      "name = \"{}\"\n"
      "dimension = \"{}\"\n"
      "spacing = \"{:.9g} mm\"            # min(bumper, rear wall, projectile) / {}\n"
      "end_time = \"{:.9g} us\"\n\n",
      p.id, normal ? "axisymmetric" : "3d", p.spacing_m * 1e3, settings.bumper_particles,
      p.end_time_s * 1e6);
  t += fmt::format(
      "[projectile]\n"
      "material = \"{}\"\n"
      "shape = \"sphere\"\n"
      "diameter = \"{:.9g} mm\"\n"
      "velocity = \"{:.9g} km/s\"\n"
      "angle = \"{:.9g} deg\"\n"
      "standoff = \"{:.9g} mm\"\n\n",
      p.projectile_material, s.diameter_m * 1e3, s.velocity_m_s * 1e-3, s.angle_rad / deg,
      p.spacing_m * 1e3);
  t += fmt::format(
      "[[layer]]\n"
      "name = \"bumper\"\n"
      "material = \"{}\"\n"
      "thickness = \"{:.9g} mm\"\n"
      "width = \"{:.9g} mm\"\n\n",
      p.bumper_material, s.bumper_thickness_m * 1e3, w.bumper_m * 1e3);
  t += fmt::format(
      "[[layer]]\n"
      "name = \"rear_wall\"\n"
      "material = \"{}\"\n"
      "thickness = \"{:.9g} mm\"\n"
      "gap = \"{:.9g} mm\"\n"
      "width = \"{:.9g} mm\"\n\n",
      p.wall_material, s.wall_thickness_m * 1e3, s.standoff_m * 1e3, w.rear_wall_m * 1e3);
  t += fmt::format(
      "[output]\n"
      "snapshot_every = \"{:.9g} us\"\n"
      "vtk = false\n",
      p.end_time_s * 1e6 / settings.snapshots);
  return t;
}

std::string validation_definition(const ValidationSettings& settings) {
  std::string text =
      fmt::format("bumper_particles {}\ntransit_factor {}\nafter_arrival_s {}\nsnapshots {}\n",
                  settings.bumper_particles, settings.transit_factor, settings.after_arrival_s,
                  settings.snapshots);
  for (const auto& o : settings.case_set) text += "set " + o + "\n";
  return text;
}

std::string simulated_verdict(const CaseResult& result) {
  switch (result.verdict) {
    case Verdict::perforated:
      return "perforated";
    case Verdict::not_perforated:
      return "not_perforated";
    case Verdict::failed:
      break;
  }
  return "undecided";
}

std::string validation_csv_header() {
  return "shot,series,line,velocity_m_s,angle_deg,diameter_m,test_verdict,simulated_verdict,"
         "failure_mode,"
         "ble_verdict,ble_diameter_m,d_over_dc_ble,spacing_m,particles_through_bumper,wall_seconds,"
         "end_time_extensions,message";
}

std::string validation_csv(const ValidationOutcome& o) {
  std::string text = validation_csv_header() + "\n";
  auto quoted = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (const char c : s)
      q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return q + "\"";
  };
  for (std::size_t i = 0; i < o.plan.size(); ++i) {
    const PlannedShot& p = o.plan[i];
    const WhippleShot& s = p.shot;
    const auto& r = o.results[i];
    const double ratio = s.diameter_m / p.ble_diameter_m;
    text += fmt::format(
        "{},{},{},{:.6g},{:.6g},{:.6g},{},{},{},{},{:.6g},{:.4f},{:.6g},{:.6g},{},{},{}\n",
        quoted(p.id), quoted(s.series), s.line, s.velocity_m_s, s.angle_rad / deg, s.diameter_m,
        verdict_word(s.perforated), r ? simulated_verdict(*r) : "", r ? r->failure_mode : "",
        verdict_word(ratio >= 1.0), p.ble_diameter_m, ratio, p.spacing_m,
        s.bumper_thickness_m / p.spacing_m, r ? fmt::format("{:.1f}", r->wall_seconds) : "",
        r ? std::to_string(r->extensions) : "", r ? quoted(r->message) : "");
  }
  return text;
}

nlohmann::json validation_json(const ValidationOutcome& o, const ValidationSettings& settings,
                               const ValidationFilters& filters, const fs::path& tests_csv) {
  struct Tally {
    Confusion simulation, ble;
  };
  Tally all;
  std::map<std::string, Tally> by_series, by_regime;
  nlohmann::json shots = nlohmann::json::array();
  int finished = 0;
  for (std::size_t i = 0; i < o.plan.size(); ++i) {
    const PlannedShot& p = o.plan[i];
    const WhippleShot& s = p.shot;
    const auto& r = o.results[i];
    const double ratio = s.diameter_m / p.ble_diameter_m;
    const std::string regime(to_string(whipple_regime(s.velocity_m_s, s.angle_rad)));
    nlohmann::json shot = {{"id", p.id},
                           {"series", s.series},
                           {"shot_id", s.shot_id},
                           {"line", s.line},
                           {"velocity_m_s", s.velocity_m_s},
                           {"angle_deg", s.angle_rad / deg},
                           {"diameter_m", s.diameter_m},
                           {"regime", regime},
                           {"test_verdict", verdict_word(s.perforated)},
                           {"ble_diameter_m", p.ble_diameter_m},
                           {"d_over_dc_ble", ratio},
                           {"ble_verdict", verdict_word(ratio >= 1.0)},
                           {"spacing_m", p.spacing_m},
                           {"estimated_particles", p.estimated_particles},
                           {"materials",
                            {{"projectile", p.projectile_material},
                             {"bumper", p.bumper_material},
                             {"rear_wall", p.wall_material}}},
                           {"surrogates", p.surrogates},
                           {"case_file", "shots/" + p.id + ".toml"},
                           {"directory", "cases/" + p.id}};
    if (r) {
      ++finished;
      const std::string verdict = simulated_verdict(*r);
      shot["simulated_verdict"] = verdict;
      shot["failure_mode"] = r->failure_mode;
      shot["right"] = verdict == verdict_word(s.perforated);
      shot["wall_seconds"] = r->wall_seconds;
      shot["end_time_extensions"] = r->extensions;
      if (!r->message.empty()) shot["message"] = r->message;
      for (Tally* t : {&all, &by_series[s.series], &by_regime[regime]}) {
        count(t->simulation, s.perforated, verdict);
        count(t->ble, s.perforated, verdict_word(ratio >= 1.0));
      }
    } else {
      shot["simulated_verdict"] = nullptr;
    }
    shots.push_back(std::move(shot));
  }
  auto tally_json = [](const std::map<std::string, Tally>& m) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, t] : m) {
      j[k] = {{"shots", t.simulation.total()},
              {"simulation_right", t.simulation.right()},
              {"simulation_share_right", t.simulation.share_right()},
              {"ble_right", t.ble.right()},
              {"ble_share_right", t.ble.share_right()}};
    }
    return j;
  };
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& s : o.skipped)
    skipped.push_back({{"line", s.line}, {"id", s.id}, {"reason", s.reason}});
  nlohmann::json series = nlohmann::json::array();
  for (const auto& s : filters.series) series.push_back(s);
  return {
      {"sphield_version", core::sphield_version()},
      {"git_revision", core::git_revision()},
      {"tests_csv", tests_csv.string()},
      {"settings",
       {{"bumper_particles", settings.bumper_particles},
        {"transit_factor", settings.transit_factor},
        {"after_arrival_s", settings.after_arrival_s},
        {"snapshots", settings.snapshots},
        {"case_set", settings.case_set},
        {"dimension", filters.oblique ? "axisymmetric (normal), 3d (oblique)" : "axisymmetric"},
        {"layer_widths", "bumper max(12 d, 30 t_b); rear wall 2 S + 4 d"}}},
      {"filters",
       {{"min_velocity_m_s", filters.min_velocity_m_s},
        {"max_velocity_m_s",
         filters.max_velocity_m_s < 1e299 ? nlohmann::json(filters.max_velocity_m_s) : nullptr},
        {"oblique", filters.oblique},
        {"near_limit", filters.near_limit ? nlohmann::json(*filters.near_limit) : nullptr},
        {"max_standoff_m",
         filters.max_standoff_m ? nlohmann::json(*filters.max_standoff_m) : nullptr},
        {"series", series},
        {"max_shots", filters.max_shots ? nlohmann::json(*filters.max_shots) : nullptr},
        {"max_particles",
         filters.max_particles ? nlohmann::json(*filters.max_particles) : nullptr}}},
      {"counts",
       {{"planned", o.plan.size()},
        {"finished", finished},
        {"pending", static_cast<int>(o.plan.size()) - finished},
        {"skipped", o.skipped.size()},
        {"kept", o.kept},
        {"ran", o.ran}}},
      {"simulation", confusion_json(all.simulation)},
      {"ble", {{"model", "whipple (Christiansen 1993)"}, {"confusion", confusion_json(all.ble)}}},
      {"by_series", tally_json(by_series)},
      {"by_regime", tally_json(by_regime)},
      {"wall_seconds", o.wall_seconds},
      {"skipped", skipped},
      {"shots", shots},
  };
}

ValidationOutcome run_validation(std::vector<PlannedShot> plan, std::vector<SkippedShot> skipped,
                                 const ValidationSettings& settings,
                                 const ValidationFilters& filters, Executor& executor,
                                 const ValidationRunOptions& options) {
  const auto start = Clock::now();
  const fs::path out = options.output_directory;
  fs::create_directories(out / "cases");
  fs::create_directories(out / "shots");
  const detail::DirectoryLock lock(out, "sphield-validate");

  const fs::path definition_file = out / "validation-definition.txt";
  const std::string definition = validation_definition(settings);
  if (fs::exists(definition_file)) {
    if (detail::read_text(definition_file) != definition) {
      throw InputError(core::input_error_text(definition_file.string(), 0, "", "",
                                              "this directory holds a validation with other "
                                              "settings (bumper particles, timing or --set); "
                                              "use a new output directory"));
    }
  } else {
    write_file_atomically(definition_file, definition);
  }
  for (const PlannedShot& p : plan) {
    const fs::path file = out / "shots" / (p.id + ".toml");
    if (fs::exists(file) && detail::read_text(file) != p.case_toml) {
      throw InputError(
          core::input_error_text(file.string(), 0, "", "",
                                 "this shot's case differs from the one this directory was run "
                                 "with (another test database "
                                 "row under the same id?); use a new output directory"));
    }
  }
  for (const PlannedShot& p : plan) {
    const fs::path file = out / "shots" / (p.id + ".toml");
    if (!fs::exists(file)) write_file_atomically(file, p.case_toml);
  }

  ValidationOutcome o;
  o.plan = std::move(plan);
  o.skipped = std::move(skipped);
  o.results.resize(o.plan.size());
  std::map<std::string, std::size_t> pending;
  for (std::size_t i = 0; i < o.plan.size(); ++i) {
    const PlannedShot& p = o.plan[i];
    std::optional<CaseResult> stored = load_result(out, p.id);
    if (stored && !(options.retry_failed && stored->verdict == Verdict::failed)) {
      o.results[i] = std::move(stored);
      ++o.kept;
      continue;
    }
    CaseSpec spec;
    spec.id = p.id;
    spec.diameter_m = p.shot.diameter_m;
    spec.velocity_m_s = p.shot.velocity_m_s;
    spec.angle_rad = p.shot.angle_rad;
    spec.overrides = settings.case_set;
    spec.case_file = fs::absolute(out / "shots" / (p.id + ".toml"));
    spec.rear_wall_front_m = p.rear_wall_front_m;
    pending[p.id] = i;
    executor.submit(spec);
  }
  auto write_outputs = [&] {
    o.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    write_file_atomically(out / "validation.csv", validation_csv(o));
    write_file_atomically(out / "validation.json",
                          validation_json(o, settings, filters, options.tests_csv).dump(2) + "\n");
  };
  double case_seconds = 0;
  auto progress = [&] {
    if (options.log == nullptr) return;
    const int done = static_cast<int>(o.plan.size() - pending.size());
    int right = 0, decided = 0;
    for (std::size_t i = 0; i < o.plan.size(); ++i) {
      if (!o.results[i]) continue;
      const std::string v = simulated_verdict(*o.results[i]);
      if (v != "undecided") ++decided;
      if (v == verdict_word(o.plan[i].shot.perforated)) ++right;
    }
    const double mean = o.ran > 0 ? case_seconds / o.ran : NAN;
    const double eta = mean * static_cast<double>(pending.size()) / std::max(1, executor.slots());
    *options.log
        << fmt::format(
               "validate: {}/{} shots done ({} kept), {} running, {} queued; right so far {}/{} "
               "({} decided); ETA ~{}\n",
               done, o.plan.size(), o.kept, executor.running(), executor.queued(), right, done,
               decided, pending.empty() ? std::string("0s") : detail::duration_text(eta))
        << std::flush;
  };
  if (options.log != nullptr) {
    *options.log << fmt::format("validate: {} shot(s) planned, {} skipped, {}, output {}\n",
                                o.plan.size(), o.skipped.size(), executor.describe(), out.string());
  }
  write_outputs();
  progress();
  auto last_progress = Clock::now();
  while (!pending.empty()) {
    const std::vector<CaseResult> results = executor.collect(std::chrono::milliseconds(500));
    for (const CaseResult& r : results) {
      const auto it = pending.find(r.id);
      if (it == pending.end())
        throw std::logic_error("validate: result for a shot that was not submitted: " + r.id);
      const std::size_t i = it->second;
      pending.erase(it);
      store_result(out, r);
      o.results[i] = r;
      ++o.ran;
      case_seconds += r.wall_seconds;
      if (options.log != nullptr) {
        *options.log << fmt::format("  {} test {}, simulated {}{} ({:.1f} s)\n", r.id,
                                    verdict_word(o.plan[i].shot.perforated), simulated_verdict(r),
                                    r.message.empty() ? "" : ": " + r.message, r.wall_seconds);
      }
    }
    if (!results.empty()) write_outputs();
    const auto now = Clock::now();
    if (!results.empty() ||
        std::chrono::duration<double>(now - last_progress).count() >= options.progress_interval_s) {
      progress();
      last_progress = now;
    }
  }
  write_outputs();
  return o;
}

}  // namespace sphield::studies
