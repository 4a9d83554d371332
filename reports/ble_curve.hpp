#pragma once
// The empirical ballistic limit equation of a study, for drawing it densely beside the
// simulated curve. study.json records the BLE's name, source, the shield summary and (since
// the driver writes them) ble.parameters, every input of the model with its unit. The model is
// rebuilt from ble.parameters when all are there, else from the shield summary (with the base
// case's layers for the triple wall's summed bumpers and study.toml's k_h for the stuffed
// Whipple) as studies/study_file.cpp builds it, then
// checked against the BLE diameters the study itself wrote beside every point (curve.csv's
// ble_diameter_m). When the check fails the dense curve is not drawn; the study's own BLE
// points are, with a note saying why.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/case.hpp"
#include "reports/study_inputs.hpp"
#include "studies/ble.hpp"

namespace sphield::reports {

struct StudyBle {
  std::string name;    // "whipple" | "stuffed_whipple" | "triple_wall" | ""
  std::string label;   // for legends: "Christiansen Whipple BLE"
  std::string source;  // study.json's ble.source
  double projectile_density_kg_m3 = 0;
  std::optional<studies::BleModel> model;  // rebuilt and checked, else empty
  std::string note;                        // why there is no model, or how it was checked
};

/// The BLE of a study. Never throws.
[[nodiscard]] StudyBle study_ble(const StudyInputs& study);

/// d_c(v) of the model at one angle, at n velocities evenly spaced over [v0, v1] (m/s, m).
/// Points where the equation throws (outside its domain) are left out.
[[nodiscard]] std::vector<std::pair<double, double>> sample_ble(const studies::BleModel& model,
                                                                double projectile_density_kg_m3,
                                                                double angle_rad, double v0_m_s,
                                                                double v1_m_s, int n);

/// "Christiansen Whipple BLE", "stuffed Whipple BLE (K_H = 0.6)", "ESA triple-wall BLE".
[[nodiscard]] std::string ble_label(const std::string& name);

}  // namespace sphield::reports
