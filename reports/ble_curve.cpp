#include "reports/ble_curve.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/material_density.hpp"
#include "core/toml_reader.hpp"

namespace sphield::reports {

namespace {

constexpr double deg = std::numbers::pi / 180.0;

double k_h_from(const std::filesystem::path& study_toml) {
  if (study_toml.empty()) return 0.6;
  try {
    const toml::table root = core::parse_toml_file(study_toml);  // size and depth capped
    return root["study"]["ble"]["k_h"].value_or(0.6);
  } catch (const core::InputError&) {
    return 0.6;
  }
}

/// The model from study.json's ble.parameters (written since the study driver records every
/// input of the BLE, overrides included); empty when a parameter is missing.
std::optional<studies::BleModel> model_from_parameters(const std::string& name,
                                                       const nlohmann::json& parameters) {
  bool complete = true;
  auto value = [&](const char* key) {
    const auto v = json_number(parameters, {key, "value"});
    if (!v) complete = false;
    return v.value_or(0);
  };
  std::optional<studies::BleModel> model;
  if (name == "whipple") {
    model = studies::WhippleShield{value("bumper_thickness"), value("bumper_density"),
                                   value("standoff"), value("rear_wall_thickness"),
                                   value("rear_wall_yield")};
  } else if (name == "stuffed_whipple") {
    model = studies::StuffedWhippleShield{value("areal_density"),       value("standoff"),
                                          value("rear_wall_thickness"), value("rear_wall_density"),
                                          value("rear_wall_yield"),     value("k_h")};
  } else if (name == "triple_wall") {
    model = studies::TripleWallShield{value("bumper_thickness"),  value("bumper_density"),
                                      value("standoff"),          value("rear_wall_thickness"),
                                      value("rear_wall_density"), value("rear_wall_yield")};
  }
  if (!complete) return std::nullopt;
  return model;
}

}  // namespace

std::string ble_label(const std::string& name) {
  if (name == "whipple") return "Christiansen Whipple BLE";
  if (name == "stuffed_whipple") return "stuffed Whipple BLE";
  if (name == "triple_wall") return "ESA triple-wall BLE";
  return name.empty() ? "BLE" : name + " BLE";
}

namespace {

/// The BLE rebuilt from study.json's ble.shield (older study files, without ble.parameters);
/// empty, with out.note saying why, when it cannot be.
std::optional<studies::BleModel> model_from_shield(const StudyInputs& study,
                                                   const nlohmann::json& ble, StudyBle& out) {
  auto shield = [&](const char* key) { return json_number(ble, {"shield", key}).value_or(0); };
  const double tb = shield("bumper_thickness_m");
  const double rho_b = shield("bumper_density_kg_m3");
  const double intermediate = shield("intermediate_areal_density_kg_m2");
  const double standoff = shield("standoff_m");
  const double tw = shield("rear_wall_thickness_m");
  const double rho_w = shield("rear_wall_density_kg_m3");
  const double yield = shield("rear_wall_yield_pa");
  if (out.name == "whipple") return studies::WhippleShield{tb, rho_b, standoff, tw, yield};
  if (out.name == "stuffed_whipple") {
    studies::StuffedWhippleShield st;
    st.areal_density_kg_m2 = tb * rho_b + intermediate;
    st.standoff_m = standoff;
    st.rear_wall_thickness_m = tw;
    st.rear_wall_density_kg_m3 = rho_w;
    st.rear_wall_yield_pa = yield;
    st.k_h = k_h_from(study.study_toml);
    out.label = fmt::format("stuffed Whipple BLE (K_H = {:g})", st.k_h);
    return st;
  }
  if (out.name != "triple_wall") {
    out.note = "unknown BLE model '" + out.name + "'";
    return std::nullopt;
  }
  // All layers but the last are bumpers: thicknesses summed, density thickness-weighted.
  studies::TripleWallShield t;
  t.standoff_m = standoff;
  t.rear_wall_thickness_m = tw;
  t.rear_wall_density_kg_m3 = rho_w;
  t.rear_wall_yield_pa = yield;
  if (!study.base_case || study.base_case->layers.size() < 2) {
    out.note =
        "the triple-wall BLE needs the base case's layers: " +
        (study.base_case_error.empty() ? std::string("no base case") : study.base_case_error);
    return std::nullopt;
  }
  double thickness = 0, mass = 0;
  const auto& layers = study.base_case->layers;
  try {
    for (std::size_t i = 0; i + 1 < layers.size(); ++i) {
      thickness += layers[i].thickness_m;
      mass +=
          layers[i].thickness_m * core::material_density(study.materials_dir, layers[i].material);
    }
  } catch (const std::exception& e) {
    out.note = std::string("the triple-wall bumpers' densities are unknown: ") + e.what();
    return std::nullopt;
  }
  t.bumper_thickness_m = thickness;
  t.bumper_density_kg_m3 = thickness > 0 ? mass / thickness : 0;
  return t;
}

/// Checks the rebuilt BLE against the study's own BLE diameters; the number of points checked,
/// or empty (out.note saying why) when one disagrees or the BLE fails at one.
std::optional<int> check_against_study(const studies::BleModel& candidate, const StudyInputs& study,
                                       StudyBle& out) {
  int checked = 0;
  for (const auto& row : study.curve) {
    if (!row.ble_diameter_m) continue;
    double d = 0;
    try {
      d = studies::critical_diameter(candidate, out.projectile_density_kg_m3, row.velocity_m_s,
                                     row.angle_deg * deg);
    } catch (const std::invalid_argument& e) {
      out.note = std::string("the rebuilt BLE fails at a study point: ") + e.what();
      return std::nullopt;
    }
    // curve.csv prints shortest round-trip decimals, so agreement is to round-off; 1e-9
    // relative leaves room for the density and yield conversions only.
    if (std::abs(d - *row.ble_diameter_m) > 1e-9 * std::abs(*row.ble_diameter_m)) {
      out.note = fmt::format(
          "the BLE rebuilt from study.json gives {:.6g} mm at {:g} km/s, {:g} deg, the study wrote "
          "{:.6g} mm (the study's [study.ble] overrides are not all in study.json); only the "
          "study's BLE points are drawn",
          d * 1e3, row.velocity_m_s * 1e-3, row.angle_deg, *row.ble_diameter_m * 1e3);
      return std::nullopt;
    }
    ++checked;
  }
  return checked;
}

}  // namespace

StudyBle study_ble(const StudyInputs& study) {
  StudyBle out;
  if (!study.study || !study.study->contains("ble") || !(*study.study)["ble"].is_object()) {
    out.note = "study.json records no BLE";
    return out;
  }
  const auto& ble = (*study.study)["ble"];
  out.name = json_string(ble, {"model"}).value_or("");
  out.label = ble_label(out.name);
  out.source = json_string(ble, {"source"}).value_or("");
  out.projectile_density_kg_m3 = json_number(ble, {"projectile_density_kg_m3"}).value_or(0);

  std::optional<studies::BleModel> candidate;
  bool from_parameters = false;
  if (ble.contains("parameters") && ble["parameters"].is_object()) {
    candidate = model_from_parameters(out.name, ble["parameters"]);
    from_parameters = candidate.has_value();
    if (auto rho = json_number(ble, {"parameters", "projectile_density", "value"}))
      out.projectile_density_kg_m3 = *rho;
    if (const auto* st =
            candidate ? std::get_if<studies::StuffedWhippleShield>(&*candidate) : nullptr) {
      out.label = fmt::format("stuffed Whipple BLE (K_H = {:g})", st->k_h);
    }
  }
  // Rebuilt from every recorded input, else from the shield (older study files); either is
  // checked against the study's points.
  if (!from_parameters) candidate = model_from_shield(study, ble, out);
  if (!candidate) return out;
  const std::optional<int> checked = check_against_study(*candidate, study, out);
  if (!checked) return out;
  out.model = candidate;
  const char* from =
      from_parameters ? "rebuilt from study.json's BLE parameters" : "rebuilt from study.json";
  out.note = *checked > 0 ? fmt::format("{}; matches the study's BLE diameter at all {} points",
                                        from, *checked)
                          : fmt::format("{} (no study point to check it against)", from);
  return out;
}

std::vector<std::pair<double, double>> sample_ble(const studies::BleModel& model,
                                                  double projectile_density_kg_m3, double angle_rad,
                                                  double v0_m_s, double v1_m_s, int n) {
  std::vector<std::pair<double, double>> out;
  for (int i = 0; i < n; ++i) {
    const double v = n == 1 ? v0_m_s : v0_m_s + (v1_m_s - v0_m_s) * i / (n - 1);
    try {
      const double d = studies::critical_diameter(model, projectile_density_kg_m3, v, angle_rad);
      if (std::isfinite(d) && d > 0) out.emplace_back(v, d);
    } catch (const std::invalid_argument&) {
      // outside the equation's domain
    }
  }
  return out;
}

}  // namespace sphield::reports
