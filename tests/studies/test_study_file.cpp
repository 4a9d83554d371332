// Study files: the schema of studies/study_file.hpp, strict keys, units, overrides, the BLE
// parameters taken from the base case, and the case identifiers and overrides of each run.
#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "core/case.hpp"
#include "core/input_error.hpp"
#include "studies/case_runner.hpp"
#include "studies/study_file.hpp"
#include "study_fixture.hpp"

namespace st = sphield::studies;
using sphield::studies::testing::mock_study_toml;
using sphield::studies::testing::StudyFixture;

namespace {
constexpr double deg = std::numbers::pi / 180.0;

std::string error_of(const std::filesystem::path& file,
                     const std::vector<std::string>& overrides = {}) {
  try {
    (void)st::read_study(file, overrides);
  } catch (const sphield::core::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("a study file is read into SI with the BLE shield taken from the base case",
          "[unit][study_file]") {
  StudyFixture fx;
  const auto file =
      fx.write_study("s.toml", mock_study_toml("workers = 3\nangles = [\"0 deg\"]\n"));
  const st::StudyDefinition s = st::read_study(file);
  CHECK(s.name == "mock");
  CHECK(s.mode == st::StudyMode::bisection);
  REQUIRE(s.velocities_m_s.size() == 3);
  CHECK(s.velocities_m_s[1] == Approx(5000.0));
  CHECK(s.angles_rad == std::vector<double>{0.0});
  CHECK(s.workers == 3);
  CHECK(s.search.diameters_per_round == 3);  // default: the worker count
  CHECK(s.search.relative_tolerance == 0.05);
  CHECK(s.search.min_diameter_m == Approx(4 * 0.1e-3));  // 4 x spacing with rule fixed
  CHECK(s.case_file == (fx.root() / "cases" / "mock-whipple.toml").lexically_normal());
  const auto* w = std::get_if<st::WhippleShield>(&s.ble);
  REQUIRE(w != nullptr);
  CHECK(w->bumper_thickness_m == Approx(1.27e-3));
  CHECK(w->bumper_density_kg_m3 == Approx(2713.0));
  CHECK(w->standoff_m == Approx(0.102));
  CHECK(w->rear_wall_thickness_m == Approx(3.2e-3));
  CHECK(w->rear_wall_yield_pa == Approx(57 * st::pa_per_ksi));
  CHECK(s.projectile_density_kg_m3 == Approx(2800.0));
  // Christiansen (1993) Whipple BLE: d_c(7 km/s, 0 deg) = 0.6442 cm for this shield.
  CHECK(s.ble_diameter(7000.0, 0.0) == Approx(0.6442e-2).epsilon(1e-3));
  CHECK(s.shield.rear_wall_density_kg_m3 == Approx(2851.0));
  CHECK(s.shield.intermediate_areal_density_kg_m2 == 0.0);
}

TEST_CASE("study velocities as a range, grid diameters, the particles-across rule",
          "[unit][study_file]") {
  StudyFixture fx;
  const auto file = fx.write_study("g.toml", R"([study]
name = "grid"
case = "cases/mock-whipple.toml"
mode = "grid"
velocities = { from = "2 km/s", to = "7 km/s", count = 6 }
diameters = ["2 mm", "3.1234567 mm"]
case_set = ["case.end_time=\"20 us\""]

[study.resolution]
rule = "particles_across_projectile"
particles_across_projectile = 10

[study.ble]
model = "whipple"
rear_wall_yield = "57 ksi"
)");
  const st::StudyDefinition s = st::read_study(file);
  REQUIRE(s.velocities_m_s.size() == 6);
  for (int i = 0; i < 6; ++i)
    CHECK(s.velocities_m_s[static_cast<std::size_t>(i)] == Approx(2000.0 + 1000.0 * i));
  CHECK(s.mode == st::StudyMode::grid);
  CHECK(s.diameters_m == std::vector<double>{2e-3, 3.12346e-3});  // rounded to 6 digits
  CHECK(s.search.min_diameter_m == 0.0);
  const auto o = s.case_overrides_for(2e-3, 3000.0, 0.0);
  REQUIRE(o.size() == 5);
  CHECK(o[0] == "projectile.diameter=\"0.002 m\"");
  CHECK(o[1] == "projectile.velocity=\"3000 m/s\"");
  CHECK(o[2] == "projectile.angle=\"0 rad\"");
  CHECK(o[3] == "case.spacing=\"0.0002 m\"");  // d / 10
  CHECK(o[4] == "case.end_time=\"20 us\"");
  CHECK(s.case_definition().find("particles_across_projectile 10") != std::string::npos);
}

TEST_CASE("study --set overrides are applied and checked like the file", "[unit][study_file]") {
  StudyFixture fx;
  const auto file = fx.write_study("s.toml", mock_study_toml());
  const st::StudyDefinition s =
      st::read_study(file, {"study.bisection.relative_tolerance=0.02", "study.workers=2"});
  CHECK(s.search.relative_tolerance == 0.02);
  CHECK(s.search.diameters_per_round == 2);
  // An optional section the file leaves out is created for the override.
  const st::StudyDefinition t = st::read_study(file, {"study.timing.rule=\"transit\""});
  CHECK(t.timing == st::TimingRule::transit);
  const std::string e = error_of(file, {"study.bisection.relative_tolerance=2"});
  CHECK(e.find("study.bisection.relative_tolerance") != std::string::npos);
  CHECK(e.find("--set") != std::string::npos);
}

TEST_CASE("study files reject unknown keys, bad units and impossible shields with one line",
          "[unit][study_file]") {
  StudyFixture fx;
  SECTION("unknown key, with file and line") {
    const auto file = fx.write_study("u.toml", mock_study_toml("", "[study.overlay]\n"));
    std::string text = sphield::studies::testing::read_file(file);
    text.replace(text.find("relative_tolerance"), 18, "relative_tolerence");
    sphield::studies::testing::write_file(file, text);
    const std::string e = error_of(file);
    CHECK(e.find(file.string() + ":") == 0);
    CHECK(e.find("study.bisection.relative_tolerence") != std::string::npos);
    CHECK(e.find("unknown key") != std::string::npos);
    CHECK(e.find('\n') == std::string::npos);
  }
  SECTION("a velocity with a length unit") {
    std::string text = mock_study_toml();
    text.replace(text.find("\"5 km/s\""), 8, "\"5 mm\"");
    const std::string e = error_of(fx.write_study("v.toml", text));
    CHECK(e.find("study.velocities") != std::string::npos);
    CHECK(e.find("element 2") != std::string::npos);
  }
  SECTION("diameters in a bisection study") {
    const std::string e =
        error_of(fx.write_study("d.toml", mock_study_toml("diameters = [\"1 mm\"]\n")));
    CHECK(e.find("study.diameters") != std::string::npos);
  }
  SECTION("a missing base case names study.case") {
    std::string text = mock_study_toml();
    text.replace(text.find("cases/mock-whipple.toml"), 23, "cases/nothing-here.toml");
    const std::string e = error_of(fx.write_study("c.toml", text));
    CHECK(e.find("study.case") != std::string::npos);
  }
  SECTION("whipple on a three-layer case") {
    std::string c = sphield::studies::testing::mock_case_toml;
    c += "\n[[layer]]\nname = \"wall2\"\nmaterial = \"MockAl2219\"\nthickness = \"1 mm\"\ngap = "
         "\"10 mm\"\nwidth = \"80 mm\"\n";
    sphield::studies::testing::write_file(fx.root() / "cases" / "three.toml", c);
    std::string text = mock_study_toml();
    text.replace(text.find("cases/mock-whipple.toml"), 23, "cases/three.toml");
    const std::string e = error_of(fx.write_study("t.toml", text));
    CHECK(e.find("study.ble.model") != std::string::npos);
    CHECK(e.find("3 layers") != std::string::npos);
    // The same case is a triple wall: bumpers summed, thickness-weighted density.
    text.replace(text.find("model = \"whipple\""), 17, "model = \"triple_wall\"");
    const st::StudyDefinition s = st::read_study(fx.write_study("t2.toml", text));
    const auto* t = std::get_if<st::TripleWallShield>(&s.ble);
    REQUIRE(t != nullptr);
    CHECK(t->bumper_thickness_m == Approx(1.27e-3 + 3.2e-3));
    CHECK(t->bumper_density_kg_m3 == Approx((1.27 * 2713 + 3.2 * 2851) / (1.27 + 3.2)));
    CHECK(t->rear_wall_thickness_m == Approx(1e-3));
  }
  SECTION("stuffed_whipple keys only with that model") {
    const std::string e = error_of(fx.write_study("k.toml", mock_study_toml("", "k_h = 0.45\n")));
    CHECK(e.find("study.ble.k_h") != std::string::npos);
  }
}

TEST_CASE("stuffed Whipple parameters: areal density of the front layers, or given",
          "[unit][study_file]") {
  StudyFixture fx;
  std::string text = mock_study_toml();
  text.replace(text.find("model = \"whipple\""), 17, "model = \"stuffed_whipple\"\nk_h = 0.45\n");
  const st::StudyDefinition s = st::read_study(fx.write_study("sw.toml", text));
  const auto* sw = std::get_if<st::StuffedWhippleShield>(&s.ble);
  REQUIRE(sw != nullptr);
  CHECK(sw->areal_density_kg_m2 == Approx(1.27e-3 * 2713));
  CHECK(sw->k_h == 0.45);
  CHECK(sw->rear_wall_density_kg_m3 == Approx(2851.0));
  text.replace(text.find("k_h = 0.45"), 10, "k_h = 0.6\nareal_density = \"1.378 g/cm^2\"");
  const st::StudyDefinition s2 = st::read_study(fx.write_study("sw2.toml", text));
  CHECK(std::get<st::StuffedWhippleShield>(s2.ble).areal_density_kg_m2 == Approx(13.78));
}

TEST_CASE("case identifiers and projectile overrides are exact and stable", "[unit][study_file]") {
  CHECK(st::case_id(6500.0, 0.0, 3.125e-3) == "v6500_a0_d3.125mm");
  CHECK(st::case_id(2000.0, 45 * deg, 0.0123456e-3 * 100) == "v2000_a45_d1.23456mm");
  const auto o = st::projectile_overrides(0.1 + 0.2, 7000.0, 0.5);
  CHECK(o[0] == "projectile.diameter=\"0.30000000000000004 m\"");  // shortest round-trip
}

TEST_CASE("timing rule transit sets each case's end time from its velocity", "[unit][study_file]") {
  StudyFixture fx;
  const st::StudyDefinition s = st::read_study(fx.write_study(
      "t.toml", mock_study_toml("",
                                "\n[study.timing]\nrule = \"transit\"\ntransit_factor = "
                                "1.2\nafter_arrival = \"10 us\"\n")));
  // Path: 0.5 mm standoff + 1.27 mm bumper + 102 mm gap + 3.2 mm wall = 106.97 mm.
  CHECK(s.transit_length_m == Approx(0.10697));
  CHECK(s.end_time_s(5000.0, 0.0) == Approx(1.2 * 0.10697 / 5000.0 + 10e-6));
  const auto o = s.case_overrides_for(3e-3, 5000.0, 0.0);
  CHECK(o.back() == "case.end_time=\"35.6728 us\"");  // 1.2 * 106.97 mm / 5 km/s + 10 us
  CHECK(s.case_definition().find("timing = transit") != std::string::npos);
}

TEST_CASE("the shipped example studies read against the shipped cases and materials",
          "[unit][study_file]") {
  const std::filesystem::path examples =
      std::filesystem::path(SPHIELD_SOURCE_DIR) / "studies" / "examples";
  const st::StudyDefinition c93 = st::read_study(examples / "whipple-c93.toml");
  CHECK(c93.mode == st::StudyMode::bisection);
  CHECK(c93.base_case.dimension == sphield::core::Dimension::axisymmetric);
  int in_range = 0;
  for (double v : c93.velocities_m_s)
    in_range += (v >= 2000.0 - 1e-9 && v <= 7000.0 + 1e-9) ? 1 : 0;
  CHECK(in_range >= 5);
  REQUIRE(std::holds_alternative<st::WhippleShield>(c93.ble));
  // The case's materials give densities close to the BLE's test shield (2.713 bumper, 2.8
  // projectile):
  // d_c(7 km/s) = 0.6442 cm within 2 %.
  CHECK(c93.ble_diameter(7000.0, 0.0) == Approx(0.6442e-2).epsilon(0.02));
  const st::StudyDefinition demo = st::read_study(examples / "whipple-c93-demo.toml");
  CHECK(demo.velocities_m_s.size() <= 3);
  CHECK(demo.base_case.spacing_m == Approx(0.25e-3));
}

// Every TOML file shipped under studies/ must load: a study file (with a [study] table) through
// the study reader, anything else as a case (the base cases kept beside their studies). The
// test above names the examples one by one and so missed calibration/spall-6061.study.toml,
// whose [study.ble] the reader rejected (one-layer base case); this one walks the folder.
TEST_CASE("every shipped TOML file under studies/ loads", "[unit][study_file]") {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(SPHIELD_SOURCE_DIR) / "studies";
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file() && entry.path().extension() == ".toml")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  int studies = 0;
  bool spall_seen = false;
  for (const auto& file : files) {
    INFO(file.string());
    const toml::table root_table = toml::parse_file(file.string());
    if (root_table.contains("study")) {
      ++studies;
      spall_seen = spall_seen || file.filename() == "spall-6061.study.toml";
      CHECK(error_of(file) == "");  // on failure, shows the reader's one-line reason
    } else {
      CHECK(root_table.contains("case"));  // neither a study nor a case: unknown
      CHECK_NOTHROW((void)sphield::core::read_case(file));
    }
  }
  CHECK(studies >= 3);  // examples/whipple-c93, examples/whipple-c93-demo, calibration/spall-6061
  CHECK(spall_seen);
}

TEST_CASE("a run whose debris never reached the rear wall is inconclusive", "[unit][study_file]") {
  const nlohmann::json short_run = nlohmann::json::parse(R"({"perforated": false,
      "debris_cloud": {"leading_edge_position_m": 0.073, "leading_edge_velocity_m_s": 1540.0},
      "rear_wall_loading": {"peak_debris_mass_kg": 0.0}})");
  const auto why = st::inconclusive_reason(short_run, 0.10327);
  REQUIRE(why);
  CHECK(why->find("73.0 mm of 103.3 mm") != std::string::npos);
  nlohmann::json reached = short_run;
  reached["rear_wall_loading"]["peak_debris_mass_kg"] = 1e-6;
  CHECK_FALSE(st::inconclusive_reason(reached, 0.10327));
  nlohmann::json stopped = short_run;
  stopped["debris_cloud"]["leading_edge_velocity_m_s"] = 0.0;  // stopped short: a real "held"
  CHECK_FALSE(st::inconclusive_reason(stopped, 0.10327));
  CHECK_FALSE(st::inconclusive_reason(nlohmann::json::parse(R"({"perforated": false})"), 0.10327));
}

TEST_CASE("study files: nesting and size are capped before toml++ parses", "[unit]") {
  StudyFixture fx;
  std::string deep = "[study.a";
  for (int i = 0; i < 31000; ++i) deep += ".a";
  deep += "]\n";
  // A header 31,000 tables deep overflowed toml++'s stack (SIGSEGV).
  const auto file = fx.write_study("deep.toml", mock_study_toml("", deep));
  CHECK_THROWS_WITH(st::read_study(file),
                    Catch::Matchers::Contains(file.string() + ":") &&
                        Catch::Matchers::Contains("TOML nested deeper than 64"));
  const auto big =
      fx.write_study("big.toml", mock_study_toml() + "# " + std::string(1 << 20, 'x') + "\n");
  CHECK_THROWS_WITH(st::read_study(big), Catch::Matchers::Contains("larger than the TOML limit"));
  // --set values too.
  CHECK_THROWS_WITH(st::read_study(fx.write_study("s.toml", mock_study_toml()),
                                   {"study.name=" + std::string(100, '[') + std::string(100, ']')}),
                    Catch::Matchers::Contains("TOML nested deeper than 64"));
}
