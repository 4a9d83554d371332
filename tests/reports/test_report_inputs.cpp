// Reading the toolchain's outputs (curve.csv, damage maps, run and study folders), the BLE
// rebuilt from study.json, and the particle scenes the figures draw.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "core/input_error.hpp"
#include "postproc/shield_frame.hpp"
#include "reports/ble_curve.hpp"
#include "reports/particle_render.hpp"
#include "reports/particle_scene.hpp"
#include "reports/run_inputs.hpp"
#include "reports/study_inputs.hpp"
#include "studies/ballistic_search.hpp"
#include "studies/ble.hpp"
#include "synthetic_inputs.hpp"

namespace fs = std::filesystem;
using namespace sphield::reports;
using namespace sphield::reports::testing;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("sphield-report-inputs-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("curve.csv is read by column name, empty fields are missing values", "[unit]") {
  const fs::path dir = temp_dir("curve");
  write_text(dir / "curve.csv",
             "velocity_m_s,angle_deg,critical_diameter_m,lower_m,upper_m,runs,ble_diameter_m\n"
             "3000,0,0.00223607,0.002,0.0025,5,0.0021\n"
             "7000,0,,,,2,0.0031\n");
  const auto rows = read_curve_csv(dir / "curve.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].velocity_m_s == 3000);
  CHECK(*rows[0].critical_diameter_m == Approx(0.00223607));
  CHECK(rows[0].runs == 5);
  CHECK_FALSE(rows[1].critical_diameter_m);
  CHECK_FALSE(rows[1].lower_m);
  CHECK(*rows[1].ble_diameter_m == Approx(0.0031));

  write_text(dir / "bad.csv",
             "velocity_m_s,angle_deg,critical_diameter_m,lower_m,upper_m,runs,ble_diameter_m\n3000,"
             "0,x,,,1,\n");
  CHECK_THROWS_WITH(read_curve_csv(dir / "bad.csv"),
                    Catch::Contains("bad.csv:2") && Catch::Contains("critical_diameter_m"));
  write_text(dir / "short.csv", "velocity_m_s,angle_deg\n3000,0\n");
  CHECK_THROWS_AS(read_curve_csv(dir / "short.csv"), sphield::core::InputError);
  fs::remove_all(dir);
}

TEST_CASE("a run directory without post.json or snapshots says what is missing", "[unit]") {
  const fs::path dir = temp_dir("run");
  write_text(dir / "summary.json",
             R"({"status": "failed: time step below min_dt_s at t = 3 us", "wall_seconds": 4})");
  const auto run = load_run(dir);
  CHECK(run.summary);
  CHECK_FALSE(run.post);
  CHECK(run.solver_failed());
  CHECK(run.snapshots.empty());
  std::string all;
  for (const auto& m : run.missing) all += m + "\n";
  CHECK_THAT(all, Catch::Contains("post.json is missing"));
  CHECK_THAT(all, Catch::Contains("no particle snapshots"));
  CHECK_THAT(all, Catch::Contains("failed: time step"));
  CHECK_THROWS_AS(load_run(dir / "nowhere"), sphield::core::InputError);
  fs::remove_all(dir);
}

TEST_CASE("the damage-map CSV of sphield-post is read by column name", "[unit]") {
  const fs::path dir = temp_dir("map");
  write_text(dir / "m.csv",
             "lateral_min_m,lateral_max_m,particles,mass_kg,failed_fraction,damaged_fraction,mean_"
             "damage,max_damage\n"
             "0,0.0005,4,1e-05,0.5,0.75,0.6,1\n");
  const auto rows = read_damage_map_csv(dir / "m.csv");
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].lateral_max_m == 0.0005);
  CHECK(rows[0].damaged_fraction == 0.75);
  write_text(dir / "b.csv", "lateral_min_m,lateral_max_m\n0,1\n");
  CHECK_THROWS_WITH(read_damage_map_csv(dir / "b.csv"), Catch::Contains("particles"));
  fs::remove_all(dir);
}

TEST_CASE("the Whipple BLE is rebuilt from study.json and checked against the study's points",
          "[unit]") {
  const sphield::studies::WhippleShield shield{1.27e-3, 2713, 0.102, 3.2e-3,
                                               57 * sphield::studies::pa_per_ksi};
  const double rho_p = 2796;
  StudyInputs study;
  study.study = nlohmann::json{{"ble",
                                {{"model", "whipple"},
                                 {"source", "Christiansen 1993"},
                                 {"projectile_density_kg_m3", rho_p},
                                 {"shield",
                                  {{"bumper_thickness_m", shield.bumper_thickness_m},
                                   {"bumper_density_kg_m3", shield.bumper_density_kg_m3},
                                   {"intermediate_areal_density_kg_m2", 0.0},
                                   {"standoff_m", shield.standoff_m},
                                   {"rear_wall_thickness_m", shield.rear_wall_thickness_m},
                                   {"rear_wall_density_kg_m3", 2851.0},
                                   {"rear_wall_yield_pa", shield.rear_wall_yield_pa}}}}}};
  for (double v : {2000.0, 5000.0, 8000.0}) {
    CurveRow row;
    row.velocity_m_s = v;
    row.ble_diameter_m = sphield::studies::whipple_critical_diameter(shield, rho_p, v, 0.0);
    study.curve.push_back(row);
  }
  const auto ble = study_ble(study);
  REQUIRE(ble.model);
  CHECK(ble.label == "Christiansen Whipple BLE");
  CHECK_THAT(ble.note, Catch::Contains("all 3 points"));
  const auto dense = sample_ble(*ble.model, rho_p, 0.0, 1000, 9000, 81);
  REQUIRE(dense.size() == 81);
  CHECK(dense[10].first == Approx(2000));
  CHECK(dense[10].second == Approx(study.curve[0].ble_diameter_m.value()).epsilon(1e-12));

  // A study whose BLE differs from what study.json says (an override the report cannot see).
  study.curve[1].ble_diameter_m = *study.curve[1].ble_diameter_m * 1.01;
  const auto mismatch = study_ble(study);
  CHECK_FALSE(mismatch.model);
  CHECK_THAT(mismatch.note, Catch::Contains("only the study's BLE points are drawn"));

  StudyInputs none;
  CHECK_FALSE(study_ble(none).model);
}

TEST_CASE("the BLE is rebuilt from study.json's ble.parameters, overrides and k_h included",
          "[unit]") {
  // A stuffed Whipple whose standoff and K_H were given in [study.ble]: the shield summary
  // (from the layers) does not describe it, the recorded parameters do.
  const sphield::studies::StuffedWhippleShield shield{
      15.0, 0.12, 3.2e-3, 2851.0, 57 * sphield::studies::pa_per_ksi, 0.45};
  const double rho_p = 2800;
  nlohmann::json parameters = nlohmann::json::object();
  parameters["projectile_density"] = {{"value", rho_p}, {"unit", "kg/m^3"}};
  for (const auto& p : sphield::studies::ble_parameters(shield))
    parameters[p.name] = {{"value", p.value}, {"unit", p.unit}};
  StudyInputs study;
  study.study =
      nlohmann::json{{"ble",
                      {{"model", "stuffed_whipple"},
                       {"projectile_density_kg_m3", rho_p},
                       {"shield", {{"standoff_m", 0.102}, {"rear_wall_thickness_m", 3.2e-3}}},
                       {"parameters", parameters}}}};
  for (double v : {2000.0, 5000.0, 8000.0}) {
    CurveRow row;
    row.velocity_m_s = v;
    row.ble_diameter_m = sphield::studies::stuffed_whipple_critical_diameter(shield, rho_p, v, 0.0);
    study.curve.push_back(row);
  }
  const auto ble = study_ble(study);
  INFO(ble.note);
  REQUIRE(ble.model);
  CHECK(ble.label == "stuffed Whipple BLE (K_H = 0.45)");
  CHECK_THAT(ble.note, Catch::Contains("BLE parameters") && Catch::Contains("all 3 points"));
  // One parameter missing: back to the shield summary, which does not match this study.
  study.study->at("ble").at("parameters").erase("k_h");
  CHECK_FALSE(study_ble(study).model);
}

TEST_CASE("particle scenes: axisymmetric runs are mirrored, 3-D runs sliced, states counted",
          "[unit]") {
  auto c = whipple_case();
  const auto first = synthetic_snapshot(c, 0);
  const auto frame = sphield::postproc::frame_from_particles(first);
  const auto g = scene_geometry(frame, first);
  CHECK(g.mirrored);
  const auto pts = speed_points(first, g, Orientation::axial_horizontal);
  std::size_t off_axis = 0;
  for (const auto& x : first.position) off_axis += x[0] > 0 ? 1 : 0;
  CHECK(pts.xyz.size() == first.size() + off_axis);
  CHECK(max_value(pts) == Approx(3.0));  // km/s: the projectile
  const ViewBox whole = whole_view(g);
  CHECK(whole.x0 < g.projectile_axial_min_m);
  CHECK(whole.x1 > frame.rear_wall().rear_m);
  CHECK(whole.y0 < -frame.rear_wall().half_width_m);  // mirrored: both sides of the axis
  CHECK(whole.y1 > frame.rear_wall().half_width_m);
  const ViewBox close = layer_view(g, frame.rear_wall_index());
  CHECK(close.width() > 2 * frame.rear_wall().half_width_m);
  CHECK(close.y1 > -frame.rear_wall().front_m);  // the impact comes from the top
  CHECK(layer_outlines(g, Orientation::axial_horizontal).size() == 2);

  const auto later = synthetic_snapshot(c, c.end_time_s);
  StateCounts counts;
  const auto states = state_points(later, g, Orientation::axial_horizontal, 0.9, &counts);
  CHECK(counts.total() == later.size());
  CHECK(counts.failed > 0);
  CHECK(counts.damaged > 0);
  CHECK(counts.intact > 0);
  for (std::size_t i = 0; i < states.values.size(); ++i) {
    CHECK(states.xyz[i][2] == Approx(1e-4 * states.values[i]));  // failed drawn on top
  }

  // A 3-D set: only the slice through the axis is drawn.
  sphield::core::ParticleSet p3 = first;
  p3.dimension = sphield::core::Dimension::three_d;
  for (std::size_t i = 0; i < p3.size(); ++i) {
    p3.position[i] = {first.position[i][0], (i % 2 == 0 ? 0.25 : 3.0) * c.spacing_m,
                      first.position[i][1]};
  }
  const auto frame3 = sphield::postproc::frame_from_particles(p3);
  const auto g3 = scene_geometry(frame3, p3);
  const auto sliced = speed_points(p3, g3, Orientation::axial_horizontal);
  std::size_t in_slice = 0;
  for (std::size_t i = 0; i < p3.size(); i += 2) in_slice += p3.position[i][0] > 0 ? 2 : 1;
  CHECK(sliced.xyz.size() == in_slice);
}

TEST_CASE("colour maps and scale bars", "[unit]") {
  const auto low = colour_of(ColourMap::turbo, 0.0), high = colour_of(ColourMap::turbo, 1.0);
  CHECK(low[2] > low[0]);  // material at rest: blue
  CHECK(low[2] > low[1]);
  const auto quarter = colour_of(ColourMap::turbo, 0.25);
  CHECK(quarter[2] > quarter[0]);  // blue side
  CHECK(high[0] > high[2]);        // dark red
  const auto v0 = colour_of(ColourMap::viridis, 0.0), v1 = colour_of(ColourMap::viridis, 1.0);
  CHECK(v0[0] == Approx(0.267).margin(0.02));
  CHECK(v1[1] == Approx(0.906).margin(0.02));
  CHECK(colour_of(ColourMap::viridis, 2.0) == v1);
  CHECK(scale_bar_length(0.1) == Approx(0.02));
  CHECK(scale_bar_length(0.04) == Approx(0.005));
  CHECK(scale_bar_length(0.012) == Approx(0.002));
  const auto vp = grid_viewports(2, 3, 5);
  REQUIRE(vp.size() == 5);
  CHECK(vp[0][1] == Approx(0.5));
  CHECK(vp[4][0] == Approx(1.0 / 3));
  CHECK(vp[4][3] == Approx(0.5));
}

TEST_CASE("study.json's verdicts are read as typed verdicts; unfinished cases have none",
          "[unit]") {
  using sphield::studies::Verdict;
  const fs::path dir = temp_dir("verdicts");
  write_text(dir / "study.json", R"({"name": "verdicts", "runs": [
      {"id": "a", "diameter_m": 0.002, "velocity_m_s": 3000, "verdict": "perforated"},
      {"id": "b", "diameter_m": 0.001, "velocity_m_s": 3000, "verdict": "not_perforated"},
      {"id": "c", "diameter_m": 0.003, "velocity_m_s": 3000, "verdict": "failed",
       "message": "sphield-solve: exit status 1"},
      {"id": "d", "diameter_m": 0.004, "velocity_m_s": 3000},
      {"id": "e", "diameter_m": 0.005, "velocity_m_s": 3000, "verdict": "maybe"}]})");
  fs::create_directories(dir / "cases" / "f");
  write_text(dir / "cases" / "g" / "result.json",
             R"({"diameter_m": 0.006, "velocity_m_s": 3000, "verdict": "perforated"})");
  const auto study = load_study(dir);
  REQUIRE(study.runs.size() == 7);
  CHECK(study.runs[0].verdict == Verdict::perforated);
  CHECK(study.runs[1].verdict == Verdict::not_perforated);
  CHECK(study.runs[2].verdict == Verdict::failed);
  CHECK(study.runs[2].message == "sphield-solve: exit status 1");
  CHECK(study.runs[3].verdict == Verdict::failed);  // no verdict recorded: the run failed
  CHECK_FALSE(study.runs[4].verdict);               // not one of the three: none, and said
  CHECK_THAT(study.runs[4].message,
             Catch::Contains("verdict 'maybe' is not perforated, not_perforated or failed"));
  CHECK(study.runs[5].id == "f");
  CHECK_FALSE(study.runs[5].verdict);  // a case folder without result.json: unfinished
  CHECK_THAT(study.runs[5].message, Catch::Contains("no result.json"));
  CHECK(study.runs[6].id == "g");
  CHECK(study.runs[6].verdict == Verdict::perforated);
  fs::remove_all(dir);
}
