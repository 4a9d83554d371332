// The layout fingerprint (core/layout_fingerprint.hpp): every key the layout depends on moves
// the hash, settings the layout ignores do not, the text round trips, and the differences name
// the keys with both values.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "core/layout_fingerprint.hpp"

namespace core = sphield::core;
using Catch::Matchers::Contains;

namespace {

core::Case base_case(const std::filesystem::path& materials) {
  std::filesystem::create_directories(materials);
  std::ofstream(materials / "TestAl.toml") << "[material]\ndensity = \"2700 kg/m^3\"\n";
  std::ofstream(materials / "TestCu.toml") << "[material]\ndensity = \"8960 kg/m^3\"\n";
  core::Case c;
  c.source = "case.toml";
  c.dimension = core::Dimension::axisymmetric;
  c.spacing_m = 0.1e-3;
  c.end_time_s = 1e-6;
  c.materials_dir = materials;
  c.projectile.material = "TestAl";
  c.projectile.diameter_m = 1e-3;
  c.projectile.velocity_m_s = 6500;
  c.projectile.standoff_m = 0.2e-3;
  c.layers = {{.name = "bumper", .material = "TestAl", .thickness_m = 0.5e-3, .width_m = 8e-3},
              {.name = "rear_wall",
               .material = "TestCu",
               .thickness_m = 1e-3,
               .gap_m = 5e-3,
               .width_m = 8e-3,
               .front_m = 5.5e-3}};
  return c;
}

}  // namespace

TEST_CASE("the layout fingerprint follows every key the layout reads, and only those",
          "[unit][fingerprint]") {
  std::random_device rd;
  const auto dir =
      std::filesystem::temp_directory_path() / ("sphield-fingerprint-" + std::to_string(rd()));
  const core::Case c = base_case(dir / "materials");
  const auto base = core::layout_fingerprint(c);
  CHECK(base.hash.rfind("fnv1a64:", 0) == 0);
  CHECK(base.hash.size() == 8 + 16);
  CHECK(core::layout_fingerprint(c).hash == base.hash);  // stable

  const std::vector<std::pair<std::string, std::function<void(core::Case&)>>> changes = {
      {"case.dimension", [](core::Case& k) { k.dimension = core::Dimension::planar; }},
      {"case.spacing", [](core::Case& k) { k.spacing_m = 0.05e-3; }},
      {"case.lattice", [](core::Case& k) { k.lattice = core::Lattice::hexagonal; }},
      {"case.smoothing_length_factor", [](core::Case& k) { k.smoothing_length_factor = 1.5; }},
      {"projectile.material", [](core::Case& k) { k.projectile.material = "TestCu"; }},
      {"projectile.shape",
       [](core::Case& k) { k.projectile.shape = core::ProjectileShape::cylinder; }},
      {"projectile.diameter", [](core::Case& k) { k.projectile.diameter_m = 2e-3; }},
      {"projectile.velocity", [](core::Case& k) { k.projectile.velocity_m_s = 1000; }},
      {"projectile.angle", [](core::Case& k) { k.projectile.angle_rad = 0.1; }},
      {"projectile.standoff", [](core::Case& k) { k.projectile.standoff_m = 0.3e-3; }},
      {"layers", [](core::Case& k) { k.layers.pop_back(); }},
      {"layer[1].name", [](core::Case& k) { k.layers[0].name = "front"; }},
      {"layer[2].material", [](core::Case& k) { k.layers[1].material = "TestAl"; }},
      {"layer[1].thickness", [](core::Case& k) { k.layers[0].thickness_m = 0.6e-3; }},
      {"layer[2].gap", [](core::Case& k) { k.layers[1].gap_m = 4e-3; }},
      {"layer[2].width", [](core::Case& k) { k.layers[1].width_m = 9e-3; }},
  };
  for (const auto& [key, change] : changes) {
    INFO(key);
    core::Case k = c;
    change(k);
    const auto f = core::layout_fingerprint(k);
    CHECK(f.hash != base.hash);
    const auto diff = core::fingerprint_differences(f, base, "layout");
    REQUIRE_FALSE(diff.empty());
    CHECK_THAT(diff.front(), Contains(key));
  }
  SECTION("a material's density is part of it") {
    std::ofstream(dir / "materials" / "TestCu.toml") << "[material]\ndensity = \"8900 kg/m^3\"\n";
    const auto f = core::layout_fingerprint(c);
    CHECK(f.hash != base.hash);
    CHECK_THAT(core::fingerprint_differences(f, base, "layout").front(),
               Contains("layer[2].density = 8900 kg/m^3 (layout: 8960 kg/m^3)"));
  }
  SECTION("settings the layout does not read leave it alone") {
    core::Case k = c;
    k.end_time_s = 5e-6;
    k.solver.cfl = 0.2;
    k.output.snapshot_every_s = 0.5e-6;
    k.layers[1].layup_angle_rad = 0.5;
    k.name = "renamed";
    CHECK(core::layout_fingerprint(k).hash == base.hash);
  }
  SECTION("the text round trips and the differences carry both values") {
    const auto back = core::LayoutFingerprint::from_text(base.text());
    CHECK(back.hash == base.hash);
    CHECK(back.keys == base.keys);
    core::Case k = c;
    k.projectile.velocity_m_s = 1000;
    const auto diff = core::fingerprint_differences(core::layout_fingerprint(k), back, "layout");
    REQUIRE(diff.size() == 1);
    CHECK(diff.front() == "projectile.velocity = 1000 m/s (layout: 6500 m/s)");
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}
