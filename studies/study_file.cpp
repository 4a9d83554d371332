#include "studies/study_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/input_error.hpp"
#include "core/material_density.hpp"
#include "core/toml_reader.hpp"
#include "core/units.hpp"
#include "studies/case_runner.hpp"

namespace sphield::studies {
namespace fs = std::filesystem;
using core::InputError;
using core::QuantityKind;
using core::TableReader;

std::string to_string(StudyMode mode) { return mode == StudyMode::grid ? "grid" : "bisection"; }
std::string to_string(ResolutionRule rule) {
  return rule == ResolutionRule::fixed ? "fixed" : "particles_across_projectile";
}

namespace {

/// One element of a quantity list; errors name the list key and the element.
double list_element(TableReader& r, const std::string& key, const toml::node& element,
                    std::size_t index, QuantityKind kind) {
  const auto* text = element.as_string();
  if (text == nullptr)
    r.fail(key, fmt::format("element {} is not a quantity string such as \"2 km/s\"", index + 1));
  try {
    return core::parse_quantity(text->get(), kind);
  } catch (const std::invalid_argument& e) {
    r.fail(key, fmt::format("element {} '{}': {}", index + 1, text->get(), e.what()));
  }
}

/// A list of quantities ["2 km/s", ...] (or, with allow_range, {from, to, count}).
std::vector<double> quantity_list(TableReader& r, const toml::table& table, const std::string& key,
                                  QuantityKind kind, bool allow_range,
                                  std::optional<std::vector<double>> fallback) {
  r.allow(key);
  const toml::node* node = table.get(key);
  if (node == nullptr) {
    if (fallback) return *fallback;
    r.fail(key, "missing required key");
  }
  std::vector<double> values;
  if (const auto* array = node->as_array()) {
    if (array->empty()) r.fail(key, "needs at least one value");
    for (std::size_t i = 0; i < array->size(); ++i)
      values.push_back(list_element(r, key, *array->get(i), i, kind));
  } else if (const auto* range = node->as_table(); range != nullptr && allow_range) {
    TableReader rr(*range, r.file(), r.path_of(key));
    const double from = rr.quantity("from", kind);
    const double to = rr.quantity("to", kind);
    const long long count = rr.integer("count");
    rr.finish();
    if (count < 1 || count > 10000) rr.fail("count", "must be in [1, 10000]");
    if (count == 1 && to != from) rr.fail("count", "count = 1 needs from == to");
    for (long long i = 0; i < count; ++i) {
      values.push_back(count == 1 ? from
                                  : from + (to - from) * static_cast<double>(i) /
                                               static_cast<double>(count - 1));
    }
  } else {
    r.fail(key, allow_range ? "expected a list of quantities or a range { from, to, count }"
                            : "expected a list of quantities such as [\"2 mm\", \"3 mm\"]");
  }
  std::set<double> seen;
  for (double v : values) {
    if (!seen.insert(v).second) r.fail(key, "lists a value twice");
  }
  return values;
}

std::vector<std::string> string_list(TableReader& r, const toml::table& table,
                                     const std::string& key) {
  r.allow(key);
  const toml::node* node = table.get(key);
  if (node == nullptr) return {};
  const auto* array = node->as_array();
  if (array == nullptr)
    r.fail(key, "expected a list of strings such as [\"case.end_time=\\\"20 us\\\"\"]");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto* s = array->get(i)->as_string();
    if (s == nullptr) r.fail(key, fmt::format("element {} is not a string", i + 1));
    if (s->get().find('=') == std::string::npos)
      r.fail(key, fmt::format("element {} is not KEY=VALUE", i + 1));
    out.push_back(s->get());
  }
  return out;
}

/// "13.78 kg/m^2" or "1.378 g/cm^2" (geometry's units have no areal density kind).
double areal_density(TableReader& r, const toml::table& table, const std::string& key) {
  const auto* s = table.get(key)->as_string();
  if (s == nullptr) r.fail(key, "expected an areal density such as \"1.378 g/cm^2\"");
  std::istringstream in(s->get());
  double value = 0;
  std::string unit;
  if (!(in >> value)) r.fail(key, "expected a number and a unit (kg/m^2 or g/cm^2)");
  in >> unit;
  std::string rest;
  if (in >> rest) r.fail(key, "expected a number and one unit");
  double si = 0;
  if (unit == "kg/m^2" || unit == "kg/m2") {
    si = value;
  } else if (unit == "g/cm^2" || unit == "g/cm2") {
    si = value * 10.0;
  } else {
    r.fail(key, "unknown unit '" + unit + "' for an areal density; use kg/m^2 or g/cm^2");
  }
  if (!(si > 0)) r.fail(key, "must be > 0");
  return si;
}

std::optional<double> optional_quantity(TableReader& r, const std::string& key, QuantityKind kind) {
  if (!r.has(key)) {
    r.allow(key);
    return std::nullopt;
  }
  const double v = r.quantity(key, kind);
  r.require_positive(key, v);
  return v;
}

}  // namespace

double StudyDefinition::ble_diameter(double velocity_m_s, double angle_rad) const {
  if (!has_ble) return std::numeric_limits<double>::quiet_NaN();
  return critical_diameter(ble, projectile_density_kg_m3, velocity_m_s, angle_rad);
}

std::vector<std::string> StudyDefinition::case_overrides_for(double diameter_m, double velocity_m_s,
                                                             double angle_rad) const {
  std::vector<std::string> o = projectile_overrides(diameter_m, velocity_m_s, angle_rad);
  if (resolution == ResolutionRule::particles_across_projectile) {
    o.push_back(fmt::format("case.spacing=\"{} m\"", diameter_m / particles_across_projectile));
  }
  if (timing == TimingRule::transit) {
    o.push_back(
        fmt::format("case.end_time=\"{:.6g} us\"", end_time_s(velocity_m_s, angle_rad) * 1e6));
  }
  o.insert(o.end(), case_overrides.begin(), case_overrides.end());
  return o;
}

double StudyDefinition::end_time_s(double velocity_m_s, double angle_rad) const {
  return transit_factor * transit_length_m / (velocity_m_s * std::cos(angle_rad)) + after_arrival_s;
}

std::string StudyDefinition::case_definition() const {
  std::string text = "case_file = " + case_file.string() + "\n";
  text += "resolution = " + to_string(resolution) + " " +
          std::to_string(particles_across_projectile) + "\n";
  if (timing == TimingRule::transit) {
    text += fmt::format("timing = transit {} {}\n", transit_factor, after_arrival_s);
  }
  for (const auto& o : case_overrides) text += "case_set = " + o + "\n";
  text += "--- base case (resolved) ---\n" + base_case.resolved_toml;
  return text;
}

std::string StudyDefinition::sweep_definition() const {
  const auto list = [](const std::vector<double>& values, double unit) {
    std::string text;
    for (const double v : values) {
      text += fmt::format("{}{:.17g}", text.empty() ? "" : ", ", v / unit);
    }
    return text;
  };
  std::string text = "mode = " + to_string(mode) + "\n";
  text += "velocities_m_s = " + list(velocities_m_s, 1.0) + "\n";
  text += "angles_deg = " + list(angles_rad, std::numbers::pi / 180.0) + "\n";
  if (mode == StudyMode::grid) text += "diameters_m = " + list(diameters_m, 1.0) + "\n";
  return text;
}

StudyDefinition read_study(const fs::path& file, const std::vector<std::string>& overrides) {
  toml::table root = core::parse_toml_file(file);
  // An override into an optional section the file leaves out (--set study.timing.rule=transit)
  // needs the section: add it empty, as the case reader does.
  for (const auto& o : overrides) {
    for (const char* section : {"bisection", "resolution", "timing", "overlay"}) {
      const std::string prefix = std::string("study.") + section + ".";
      if (o.starts_with(prefix) && root["study"].is_table() &&
          !root["study"].as_table()->contains(section)) {
        root["study"].as_table()->insert(section, toml::table{});
      }
    }
  }
  for (const auto& o : overrides) core::apply_override(root, o, file);

  StudyDefinition s;
  s.source = file;
  std::ostringstream resolved;
  resolved << root << '\n';
  s.resolved_toml = resolved.str();

  TableReader top(root, file, "");
  const toml::table& study = *top.table("study", true);
  top.finish();

  TableReader r(study, file, "study");
  s.name = r.string("name");
  if (s.name.empty() || s.name.find_first_of("/\\") != std::string::npos)
    r.fail("name", "must be a non-empty name without '/'");
  const std::string case_path = r.string("case");
  s.case_file = (fs::absolute(file).parent_path() / case_path).lexically_normal();
  s.mode = r.choice("mode", {"bisection", "grid"}, "bisection") == "grid" ? StudyMode::grid
                                                                          : StudyMode::bisection;
  s.velocities_m_s =
      quantity_list(r, study, "velocities", QuantityKind::velocity, true, std::nullopt);
  for (double v : s.velocities_m_s) {
    if (!(v > 0)) r.fail("velocities", "every velocity must be > 0");
  }
  s.angles_rad =
      quantity_list(r, study, "angles", QuantityKind::angle, false, std::vector<double>{0.0});
  for (double a : s.angles_rad) {
    if (!(a >= 0 && a < std::numbers::pi / 2))
      r.fail("angles", "every angle must be in [0 deg, 90 deg)");
  }
  if (s.mode == StudyMode::grid) {
    s.diameters_m = quantity_list(r, study, "diameters", QuantityKind::length, false, std::nullopt);
    for (double& d : s.diameters_m) {
      if (!(d > 0)) r.fail("diameters", "every diameter must be > 0");
      d = round_diameter(d);
    }
  } else if (r.has("diameters")) {
    r.fail("diameters", "only with mode = \"grid\" (bisection chooses its diameters)");
  }
  if (r.has("workers")) {
    const long long w = r.integer("workers");
    if (w < 1 || w > 4096) r.fail("workers", "must be in [1, 4096]");
    s.workers = static_cast<int>(w);
  } else {
    r.allow("workers");
  }
  s.case_overrides = string_list(r, study, "case_set");

  // [study.resolution] (read before the base case: the spacing rule affects the case check)
  std::optional<double> min_d, max_d;
  if (const toml::table* res = r.table("resolution")) {
    TableReader rr(*res, file, "study.resolution");
    const std::string rule = rr.choice("rule", {"fixed", "particles_across_projectile"}, "fixed");
    if (rule == "particles_across_projectile") {
      s.resolution = ResolutionRule::particles_across_projectile;
      const long long n = rr.integer("particles_across_projectile");
      if (n < 4 || n > 1000) rr.fail("particles_across_projectile", "must be in [4, 1000]");
      s.particles_across_projectile = static_cast<int>(n);
    } else if (rr.has("particles_across_projectile")) {
      rr.fail("particles_across_projectile", "only with rule = \"particles_across_projectile\"");
    }
    rr.finish();
  }

  // [study.timing]
  if (const toml::table* tim = r.table("timing")) {
    TableReader tr(*tim, file, "study.timing");
    const std::string rule = tr.choice("rule", {"case", "transit"}, "case");
    if (rule == "transit") {
      s.timing = TimingRule::transit;
      s.transit_factor = tr.number("transit_factor", s.transit_factor);
      tr.require_range("transit_factor", s.transit_factor, 0.5, 20.0);
      s.after_arrival_s = tr.quantity("after_arrival", QuantityKind::time, s.after_arrival_s);
      tr.require_non_negative("after_arrival", s.after_arrival_s);
    } else {
      for (const char* k : {"transit_factor", "after_arrival"}) {
        if (tr.has(k)) tr.fail(k, "only with rule = \"transit\"");
      }
    }
    tr.finish();
  }

  // [study.bisection]
  if (const toml::table* bis = r.table("bisection")) {
    if (s.mode == StudyMode::grid) r.fail("bisection", "only with mode = \"bisection\"");
    TableReader br(*bis, file, "study.bisection");
    SearchSettings& ss = s.search;
    ss.relative_tolerance = br.number("relative_tolerance", ss.relative_tolerance);
    br.require_range("relative_tolerance", ss.relative_tolerance, 1e-4, 1.0);
    ss.lower_factor = br.number("lower_factor", ss.lower_factor);
    br.require_positive("lower_factor", ss.lower_factor);
    ss.upper_factor = br.number("upper_factor", ss.upper_factor);
    if (!(ss.upper_factor > ss.lower_factor)) br.fail("upper_factor", "must be > lower_factor");
    ss.widening_factor = br.number("widening_factor", ss.widening_factor);
    if (!(ss.widening_factor > 1.0)) br.fail("widening_factor", "must be > 1");
    const long long max_runs = br.integer("max_runs", ss.max_runs);
    if (max_runs < 1 || max_runs > 100000) br.fail("max_runs", "must be in [1, 100000]");
    ss.max_runs = static_cast<int>(max_runs);
    if (br.has("diameters_per_round")) {
      const long long n = br.integer("diameters_per_round");
      if (n < 1 || n > 4096) br.fail("diameters_per_round", "must be in [1, 4096]");
      ss.diameters_per_round = static_cast<int>(n);
      s.diameters_per_round_given = true;
    } else {
      br.allow("diameters_per_round");
    }
    min_d = optional_quantity(br, "min_diameter", QuantityKind::length);
    max_d = optional_quantity(br, "max_diameter", QuantityKind::length);
    if (min_d && max_d && !(*max_d > *min_d)) br.fail("max_diameter", "must be > min_diameter");
    br.finish();
  }

  // The base case, with case_set.
  try {
    s.base_case = core::read_case(s.case_file, s.case_overrides);
  } catch (const InputError& e) {
    r.fail("case", std::string("base case: ") + e.what());
  }
  if (s.base_case.layers.empty()) r.fail("case", "the base case has no layers");
  s.transit_length_m = s.base_case.projectile.standoff_m + s.base_case.layers.back().rear_m();
  if (min_d)
    s.search.min_diameter_m = *min_d;
  else if (s.resolution == ResolutionRule::fixed)
    s.search.min_diameter_m = 4.0 * s.base_case.spacing_m;
  if (max_d) s.search.max_diameter_m = *max_d;

  // [study.ble] (required for bisection; optional for a grid, which then has no BLE column)
  const toml::table* ble_table = r.table("ble", s.mode == StudyMode::bisection);
  if (ble_table == nullptr) {
    const auto& layers = s.base_case.layers;
    try {
      const fs::path& mats = s.base_case.materials_dir;
      s.projectile_density_kg_m3 = core::material_density(mats, s.base_case.projectile.material);
      s.shield.projectile_density_kg_m3 = s.projectile_density_kg_m3;
      if (layers.size() >= 2) {
        s.shield.bumper_thickness_m = layers.front().thickness_m;
        s.shield.bumper_density_kg_m3 = core::material_density(mats, layers.front().material);
        s.shield.standoff_m = layers.back().front_m - layers.front().rear_m();
        s.shield.rear_wall_thickness_m = layers.back().thickness_m;
        s.shield.rear_wall_density_kg_m3 = core::material_density(mats, layers.back().material);
        for (std::size_t i = 1; i + 1 < layers.size(); ++i) {
          s.shield.intermediate_areal_density_kg_m2 +=
              layers[i].thickness_m * core::material_density(mats, layers[i].material);
        }
      }
    } catch (const InputError& e) {
      r.fail("case", std::string("base case: ") + e.what());
    }
  } else {
    s.has_ble = true;
    TableReader br(*ble_table, file, "study.ble");
    const std::string model = br.choice("model", {"whipple", "stuffed_whipple", "triple_wall"});
    const double yield = br.quantity("rear_wall_yield", QuantityKind::pressure);
    br.require_positive("rear_wall_yield", yield);
    const auto& layers = s.base_case.layers;
    const auto& first = layers.front();
    const auto& last = layers.back();
    const fs::path& mats = s.base_case.materials_dir;
    auto density_of = [&](const std::string& key, const std::string& material) {
      try {
        return core::material_density(mats, material);
      } catch (const InputError& e) {
        br.fail(key, std::string("not given, and the base case's material has none: ") + e.what());
      }
    };
    const auto given_rho_p = optional_quantity(br, "projectile_density", QuantityKind::density);
    const auto given_tb = optional_quantity(br, "bumper_thickness", QuantityKind::length);
    const auto given_rho_b = optional_quantity(br, "bumper_density", QuantityKind::density);
    const auto given_s = optional_quantity(br, "standoff", QuantityKind::length);
    const auto given_tw = optional_quantity(br, "rear_wall_thickness", QuantityKind::length);
    const auto given_rho_w = optional_quantity(br, "rear_wall_density", QuantityKind::density);
    std::optional<double> given_ad;
    br.allow("areal_density");
    if (br.has("areal_density")) {
      if (model != "stuffed_whipple")
        br.fail("areal_density", "only with model = \"stuffed_whipple\"");
      given_ad = areal_density(br, *ble_table, "areal_density");
    }
    double k_h = 0.6;
    if (br.has("k_h")) {
      if (model != "stuffed_whipple") br.fail("k_h", "only with model = \"stuffed_whipple\"");
      k_h = br.number("k_h");
      br.require_positive("k_h", k_h);
    } else {
      br.allow("k_h");
    }
    br.finish();

    const bool needs_layers = !(given_tb && given_rho_b && given_s && given_tw);
    if (layers.size() < 2 && needs_layers) {
      br.fail("model",
              "the base case has one layer; a BLE needs a bumper and a rear wall (or give "
              "bumper_thickness, bumper_density, standoff and rear_wall_thickness)");
    }
    if (model == "whipple" && layers.size() != 2 && needs_layers) {
      br.fail("model",
              fmt::format("the base case has {} layers; whipple takes a bumper and a rear wall "
                          "(use stuffed_whipple or triple_wall, or give the shield's values here)",
                          layers.size()));
    }
    s.projectile_density_kg_m3 =
        given_rho_p ? *given_rho_p
                    : density_of("projectile_density", s.base_case.projectile.material);

    // Front layers: all but the last.
    double front_thickness = 0, front_mass = 0, intermediate_mass = 0;
    for (std::size_t i = 0; i + 1 < layers.size(); ++i) {
      const double rho =
          density_of(i == 0 ? "bumper_density" : "areal_density", layers[i].material);
      front_thickness += layers[i].thickness_m;
      front_mass += layers[i].thickness_m * rho;
      if (i > 0) intermediate_mass += layers[i].thickness_m * rho;
    }
    const double layer_standoff = layers.size() >= 2 ? last.front_m - first.rear_m() : 0.0;
    const double tw = given_tw ? *given_tw : last.thickness_m;
    const double rho_w =
        given_rho_w ? *given_rho_w : density_of("rear_wall_density", last.material);
    const double standoff = given_s ? *given_s : layer_standoff;
    const double rho_first =
        layers.size() >= 2 ? density_of("bumper_density", first.material) : 0.0;

    ShieldSummary& sh = s.shield;
    sh.rear_wall_thickness_m = tw;
    sh.rear_wall_density_kg_m3 = rho_w;
    sh.rear_wall_yield_pa = yield;
    sh.standoff_m = standoff;
    sh.projectile_density_kg_m3 = s.projectile_density_kg_m3;
    sh.intermediate_areal_density_kg_m2 = intermediate_mass;
    sh.bumper_thickness_m = given_tb ? *given_tb : first.thickness_m;
    sh.bumper_density_kg_m3 = given_rho_b ? *given_rho_b : rho_first;

    if (model == "whipple") {
      WhippleShield w;
      w.bumper_thickness_m = sh.bumper_thickness_m;
      w.bumper_density_kg_m3 = sh.bumper_density_kg_m3;
      w.standoff_m = standoff;
      w.rear_wall_thickness_m = tw;
      w.rear_wall_yield_pa = yield;
      s.ble = w;
    } else if (model == "stuffed_whipple") {
      StuffedWhippleShield st;
      st.areal_density_kg_m2 = given_ad ? *given_ad : front_mass;
      st.standoff_m = standoff;
      st.rear_wall_thickness_m = tw;
      st.rear_wall_density_kg_m3 = rho_w;
      st.rear_wall_yield_pa = yield;
      st.k_h = k_h;
      s.ble = st;
    } else {
      TripleWallShield t;
      t.bumper_thickness_m = given_tb ? *given_tb : front_thickness;
      t.bumper_density_kg_m3 =
          given_rho_b ? *given_rho_b : (front_thickness > 0 ? front_mass / front_thickness : 0.0);
      t.standoff_m = standoff;
      t.rear_wall_thickness_m = tw;
      t.rear_wall_density_kg_m3 = rho_w;
      t.rear_wall_yield_pa = yield;
      s.ble = t;
    }
    if (!(standoff > 0))
      br.fail("model",
              "the shield's standoff (first layer's rear face to the rear wall) must be > 0");
    // Every (v, θ) must have a BLE estimate.
    for (double v : s.velocities_m_s) {
      for (double a : s.angles_rad) {
        try {
          (void)s.ble_diameter(v, a);
        } catch (const std::invalid_argument& e) {
          br.fail("model", e.what());
        }
      }
    }
  }

  // [study.overlay]
  if (const toml::table* ov = r.table("overlay")) {
    if (s.base_case.layers.size() < 2)
      r.fail("overlay", "needs a base case with a bumper and a rear wall");
    TableReader orr(*ov, file, "study.overlay");
    OverlaySettings o;
    o.csv = (fs::absolute(file).parent_path() / orr.string("csv")).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(o.csv, ec)) orr.fail("csv", "no such file: " + o.csv.string());
    auto fraction = [&](const char* key, double def) {
      const double v = orr.number(key, def);
      orr.require_range(key, v, 0.0, 10.0);
      return v;
    };
    o.thickness_tolerance = fraction("thickness_tolerance", o.thickness_tolerance);
    o.density_tolerance = fraction("density_tolerance", o.density_tolerance);
    o.standoff_tolerance = fraction("standoff_tolerance", o.standoff_tolerance);
    o.areal_density_tolerance = fraction("areal_density_tolerance", o.areal_density_tolerance);
    o.velocity_tolerance = fraction("velocity_tolerance", o.velocity_tolerance);
    o.diameter_tolerance = fraction("diameter_tolerance", o.diameter_tolerance);
    o.angle_tolerance_rad =
        orr.quantity("angle_tolerance", QuantityKind::angle, o.angle_tolerance_rad);
    orr.require_non_negative("angle_tolerance", o.angle_tolerance_rad);
    orr.finish();
    s.overlay = o;
  }
  r.finish();

  // Workers and rounds.
  if (!s.diameters_per_round_given) s.search.diameters_per_round = s.workers.value_or(1);

  // Every (v, θ) must make a valid case (e.g. axisymmetric runs take normal impact only).
  for (double v : s.velocities_m_s) {
    for (double a : s.angles_rad) {
      const double d =
          s.mode == StudyMode::grid ? s.diameters_m.front() : round_diameter(s.ble_diameter(v, a));
      try {
        (void)core::read_case(s.case_file, s.case_overrides_for(d, v, a));
      } catch (const InputError& e) {
        r.fail(a != 0.0 ? "angles" : "velocities",
               fmt::format("the case at {} m/s, {} deg: {}", v, a * 180.0 / std::numbers::pi,
                           e.what()));
      }
    }
  }
  return s;
}

}  // namespace sphield::studies
