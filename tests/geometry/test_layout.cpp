// Layout generator: masses, counts through thickness, interfaces, symmetry, oblique impact,
// meshes, and the resolution warning/error. Cases are built in code with a temporary materials
// folder (no dependence on the case reader's parsing).
#include <fmt/format.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <unordered_map>

#include "core/case.hpp"
#include "core/input_error.hpp"
#include "core/lattice.hpp"
#include "core/material_density.hpp"
#include "geometry/layout.hpp"
#include "geometry/shapes.hpp"

namespace geo = sphield::geometry;
namespace core = sphield::core;
using Catch::Matchers::Contains;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double mm = 1e-3;
// Mass tolerance of the issue: each body's mass equals rho x its exact volume within 1 %.
constexpr double mass_tolerance = 0.01;

const std::filesystem::path& materials_dir() {
  static const std::filesystem::path dir = [] {
    std::random_device rd;
    const auto d = std::filesystem::temp_directory_path() /
                   ("sphield-test-layout-materials-" + std::to_string(rd()));
    std::filesystem::create_directories(d);
    const std::map<std::string, std::string> densities{
        {"TestAl", "2700 kg/m^3"}, {"TestCu", "8.96 g/cm^3"}, {"TestCFRP", "1580 kg/m^3"}};
    for (const auto& [name, density] : densities) {
      std::ofstream(d / (name + ".toml"))
          << "[material]\nname = \"" << name << "\"\nmodel = \"hydro\"\ndensity = \"" << density
          << "\"\n\n[eos]\ntype = \"mie_gruneisen\"\n";
    }
    std::ofstream(d / "NoDensity.toml") << "[material]\nname = \"NoDensity\"\n";
    std::ofstream(d / "BadUnit.toml") << "[material]\ndensity = \"2700 kg/m\"\n";
    return d;
  }();
  return dir;
}

std::filesystem::path mesh(const char* name) {
  return std::filesystem::path(SPHIELD_SOURCE_DIR) / "geometry" / "meshes" / name;
}

/// A sphere against three layers (bumper, gap, middle, no gap, rear wall).
core::Case base_case(core::Dimension d, double spacing = 0.25 * mm) {
  core::Case c;
  c.source = "test.toml";
  c.name = "test";
  c.dimension = d;
  c.spacing_m = spacing;
  c.lattice = d == core::Dimension::three_d ? core::Lattice::cubic : core::Lattice::square;
  c.materials_dir = materials_dir();
  c.resolved_toml = "[case]\nname = \"test\"\n";
  c.projectile.material = "TestAl";
  c.projectile.shape = core::ProjectileShape::sphere;
  c.projectile.diameter_m = 3 * mm;
  c.projectile.velocity_m_s = 6500;
  c.projectile.standoff_m = 0.5 * mm;
  const double width = d == core::Dimension::three_d ? 6 * mm : 20 * mm;
  c.layers = {
      {.name = "bumper", .material = "TestAl", .thickness_m = 1.0 * mm, .width_m = width},
      {.name = "middle",
       .material = "TestCFRP",
       .thickness_m = 2.0 * mm,
       .gap_m = 3.0 * mm,
       .width_m = width},
      {.name = "rear_wall", .material = "TestCu", .thickness_m = 1.5 * mm, .width_m = width},
  };
  double front = 0;
  for (auto& l : c.layers) {
    front += l.gap_m;
    l.front_m = front;
    front += l.thickness_m;
  }
  return c;
}

double density_of(const std::string& material) {
  if (material == "TestAl") return 2700;
  if (material == "TestCu") return 8960;
  return 1580;
}

/// Per body: total mass and count.
struct BodyTotals {
  double mass = 0;
  double volume = 0;
  std::size_t count = 0;
};
std::vector<BodyTotals> totals(const core::ParticleSet& p) {
  std::vector<BodyTotals> t(p.body_names.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    auto& b = t.at(static_cast<std::size_t>(p.body[i]));
    b.mass += p.mass[i];
    b.volume += p.volume[i];
    ++b.count;
  }
  return t;
}

void check_masses(const core::Case& c, const core::ParticleSet& p, const geo::LayoutReport& r) {
  const auto t = totals(p);
  REQUIRE(t.size() == r.bodies.size());
  for (std::size_t b = 0; b < t.size(); ++b) {
    INFO("body " << r.bodies[b].name);
    const double exact_mass = density_of(r.bodies[b].material) * r.bodies[b].exact_volume_m3;
    CHECK(t[b].mass == Approx(exact_mass).epsilon(mass_tolerance));
    CHECK(t[b].mass == Approx(r.bodies[b].mass_kg).epsilon(1e-12));
    CHECK(t[b].count == r.bodies[b].particles);
    // The correction stays small: the cell-centre membership itself is honest.
    CHECK(r.bodies[b].lattice_volume_m3 == Approx(r.bodies[b].exact_volume_m3).epsilon(0.03));
  }
  (void)c;
}

/// Smallest distance between two particles of different bodies (cell list, O(N)).
double min_distance_between_bodies(const core::ParticleSet& p, double cell) {
  struct Key {
    long x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(k.x * 73856093L ^ k.y * 19349663L ^ k.z * 83492791L);
    }
  };
  auto key = [&](const core::Vec3d& x) {
    return Key{std::lround(std::floor(x[0] / cell)), std::lround(std::floor(x[1] / cell)),
               std::lround(std::floor(x[2] / cell))};
  };
  std::unordered_map<Key, std::vector<std::size_t>, Hash> cells;
  for (std::size_t i = 0; i < p.size(); ++i) cells[key(p.position[i])].push_back(i);
  double best = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Key k = key(p.position[i]);
    for (long dx = -1; dx <= 1; ++dx) {
      for (long dy = -1; dy <= 1; ++dy) {
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(Key{k.x + dx, k.y + dy, k.z + dz});
          if (it == cells.end()) continue;
          for (std::size_t j : it->second) {
            if (p.body[j] == p.body[i]) continue;
            double d2 = 0;
            for (std::size_t a = 0; a < 3; ++a) {
              d2 += (p.position[i][a] - p.position[j][a]) * (p.position[i][a] - p.position[j][a]);
            }
            best = std::min(best, std::sqrt(d2));
          }
        }
      }
    }
  }
  return best;
}

/// Distinct stacking coordinates of one body's particles.
std::set<double> stacking_rows(const core::ParticleSet& p, int body) {
  const std::size_t axis = p.dimension == core::Dimension::three_d ? 2 : 1;
  std::set<double> rows;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.body[i] == body) rows.insert(std::round(p.position[i][axis] * 1e9) / 1e9);
  }
  return rows;
}

}  // namespace

TEST_CASE("lattice grids span the box and round the rows", "[unit][layout]") {
  using core::Lattice;
  const double s = 0.25 * mm;
  SECTION("square: thickness / spacing rounded, pitch adjusted") {
    const auto g =
        core::make_lattice_grid(Lattice::square, 2, s, {0, 0, 0}, {10 * mm, 0, 1.1 * mm});
    CHECK(g.cells[2] == 4);  // 1.1 / 0.25 = 4.4
    CHECK(g.cell_size[2] == Approx(1.1 * mm / 4));
    CHECK(g.cells[0] == 40);
    CHECK(g.site_measure() == Approx(0.25 * mm * 1.1 * mm / 4));
    CHECK(core::rows_through_thickness(Lattice::square, 2, s, 1.1 * mm) == 4);
  }
  SECTION("hexagonal: rows of s sqrt(3)/2, alternate rows shifted, even lateral cells") {
    const auto g =
        core::make_lattice_grid(Lattice::hexagonal, 2, s, {0, 0, 0}, {5 * mm, 0, 1 * mm});
    CHECK(g.checkerboard);
    CHECK(g.cells[2] == 5);  // 1 mm / 0.2165 mm = 4.6
    CHECK(g.cells[0] % 2 == 0);
    std::size_t sites = 0;
    std::map<int, std::set<double>> rows;
    g.for_each_site([&](const core::Vec3d& x) {
      ++sites;
      rows[static_cast<int>(std::lround(x[2] / g.cell_size[2] - 0.5))].insert(x[0]);
    });
    CHECK(sites == g.cell_count() / 2);
    CHECK(*rows[0].begin() == Approx(g.cell_size[0] / 2));
    CHECK(*rows[1].begin() == Approx(1.5 * g.cell_size[0]));  // shifted by half a spacing
    // Nearest neighbours in a row: one spacing (within the lateral adjustment).
    CHECK(*std::next(rows[0].begin()) - *rows[0].begin() == Approx(s).epsilon(0.02));
  }
  SECTION("close packed: FCC cells of s / sqrt(2), nearest neighbour at s") {
    const auto g =
        core::make_lattice_grid(Lattice::close_packed, 3, s, {0, 0, 0}, {2 * mm, 2 * mm, 1 * mm});
    CHECK(g.checkerboard);
    CHECK(g.cells[2] == static_cast<int>(std::lround(1 * mm / (s / std::sqrt(2.0)))));
    std::vector<core::Vec3d> sites;
    g.for_each_site([&](const core::Vec3d& x) { sites.push_back(x); });
    CHECK(sites.size() * 2 == g.cell_count());
    double nearest = 1;
    for (std::size_t j = 1; j < sites.size(); ++j) {
      double d2 = 0;
      for (std::size_t a = 0; a < 3; ++a) d2 += std::pow(sites[j][a] - sites[0][a], 2);
      nearest = std::min(nearest, std::sqrt(d2));
    }
    CHECK(nearest == Approx(s).epsilon(0.1));
  }
}

TEST_CASE("plate and sphere masses equal rho x exact volume (3-D, axisymmetric, planar)",
          "[unit][layout]") {
  const auto d =
      GENERATE(core::Dimension::planar, core::Dimension::axisymmetric, core::Dimension::three_d);
  const bool close_packed = GENERATE(false, true);
  INFO("dimension " << core::to_string(d) << (close_packed ? ", close packed" : ", square/cubic"));
  auto c = base_case(d, d == core::Dimension::three_d ? 0.2 * mm : 0.1 * mm);
  if (close_packed) {
    c.lattice =
        d == core::Dimension::three_d ? core::Lattice::close_packed : core::Lattice::hexagonal;
  }
  geo::LayoutReport r;
  const auto p = geo::generate_layout(c, &r);
  check_masses(c, p, r);
  const double rad = 0.5 * c.projectile.diameter_m;
  const double sphere =
      d == core::Dimension::planar ? pi * rad * rad : 4.0 / 3.0 * pi * rad * rad * rad;
  CHECK(r.bodies[0].exact_volume_m3 == Approx(sphere).epsilon(1e-12));
  const double w = c.layers[0].width_m;
  const double plate = d == core::Dimension::planar ? w * 1.0 * mm : pi * w * w / 4 * 1.0 * mm;
  CHECK(r.bodies[1].exact_volume_m3 == Approx(plate).epsilon(1e-12));
  if (d != core::Dimension::three_d && !close_packed) {
    // Square lattice plates tile their rectangle (planar) or rings (axisymmetric) exactly.
    CHECK(r.bodies[1].volume_correction == Approx(1.0).epsilon(1e-12));
  }
  CHECK(r.warnings.empty());
}

TEST_CASE("axisymmetric particles sit at r = (i + 1/2) dx with ring volumes", "[unit][layout]") {
  auto c = base_case(core::Dimension::axisymmetric, 0.25 * mm);
  geo::LayoutReport r;
  const auto p = geo::generate_layout(c, &r);
  std::set<double> radii;
  for (std::size_t i = 0; i < p.size(); ++i) {
    REQUIRE(p.position[i][0] > 0);
    CHECK(p.position[i][2] == 0);
    if (p.body[i] == 1) {
      radii.insert(std::round(p.position[i][0] / (0.125 * mm)) * 0.125 * mm);
      // Ring volume 2 pi r dA (dA = spacing x adjusted pitch through the thickness).
      CHECK(p.volume[i] ==
            Approx(2 * pi * p.position[i][0] * 0.25 * mm * r.bodies[1].stacking_pitch_m));
    }
  }
  CHECK(*radii.begin() == Approx(0.125 * mm));
  CHECK(*std::next(radii.begin()) == Approx(0.375 * mm));
  CHECK(radii.size() ==
        static_cast<std::size_t>(std::lround(c.layers[0].width_m / 2 / (0.25 * mm))));
}

TEST_CASE("cylinder masses, axis along the velocity", "[unit][layout]") {
  const auto d =
      GENERATE(core::Dimension::planar, core::Dimension::axisymmetric, core::Dimension::three_d);
  INFO("dimension " << core::to_string(d));
  auto c = base_case(d, d == core::Dimension::three_d ? 0.2 * mm : 0.1 * mm);
  c.projectile.shape = core::ProjectileShape::cylinder;
  c.projectile.diameter_m = 3 * mm;
  c.projectile.length_m = 1.5 * mm;
  geo::LayoutReport r;
  const auto p = geo::generate_layout(c, &r);
  check_masses(c, p, r);
  const double rad = 1.5 * mm;
  const double exact = d == core::Dimension::planar ? 3 * mm * 1.5 * mm : pi * rad * rad * 1.5 * mm;
  CHECK(r.bodies[0].exact_volume_m3 == Approx(exact).epsilon(1e-12));
  // The lattice is aligned with the cylinder's faces: whole rows along its axis.
  CHECK(stacking_rows(p, 0).size() ==
        static_cast<std::size_t>(
            std::lround(1.5 * mm / (d == core::Dimension::three_d ? 0.2 * mm : 0.1 * mm))));
}

TEST_CASE("shipped meshes: closed, exact polyhedron volume, mass within 1 %", "[unit][layout]") {
  SECTION("unit cube STL scaled to 3 mm, 3-D") {
    auto c = base_case(core::Dimension::three_d, 0.2 * mm);
    c.projectile.shape = core::ProjectileShape::mesh;
    c.projectile.mesh_file = mesh("unit_cube.stl");
    c.projectile.mesh_scale = 3 * mm;
    geo::LayoutReport r;
    const auto p = geo::generate_layout(c, &r);
    check_masses(c, p, r);
    CHECK(r.bodies[0].exact_volume_m3 == Approx(27 * mm * mm * mm).epsilon(1e-9));
    // A 3 mm cube at 0.2 mm holds exactly 15^3 cell centres.
    CHECK(r.bodies[0].particles == 15u * 15u * 15u);
    CHECK(r.bodies[0].volume_correction == Approx(1.0).epsilon(1e-9));
  }
  SECTION("unit cube OBJ (quads, triangulated), planar section") {
    auto c = base_case(core::Dimension::planar, 0.1 * mm);
    c.projectile.shape = core::ProjectileShape::mesh;
    c.projectile.mesh_file = mesh("unit_cube.obj");
    c.projectile.mesh_scale = 2 * mm;
    geo::LayoutReport r;
    const auto p = geo::generate_layout(c, &r);
    check_masses(c, p, r);
    CHECK(r.bodies[0].exact_volume_m3 == Approx(4 * mm * mm).epsilon(1e-9));
    CHECK(r.bodies[0].particles == 400u);
  }
  SECTION("icosphere OFF: 3-D full, half and quarter; axisymmetric; planar") {
    const double scale = 3 * mm;
    // Volume of the shipped icosphere (1280 triangles, vertices on the sphere of diameter 1).
    const double poly = 0.5190926021368799 * scale * scale * scale;
    const auto shape = geo::make_mesh_shape(mesh("icosphere.off"), scale);
    CHECK(shape->exact_volume(core::Dimension::three_d, core::Symmetry::none) ==
          Approx(poly).epsilon(1e-9));
    CHECK(shape->exact_volume(core::Dimension::three_d, core::Symmetry::half) ==
          Approx(poly / 2).epsilon(1e-9));
    CHECK(shape->exact_volume(core::Dimension::three_d, core::Symmetry::quarter) ==
          Approx(poly / 4).epsilon(1e-9));
    // Its section and revolved half section are within 1 % of the true sphere's.
    const double rad = scale / 2;
    CHECK(shape->exact_volume(core::Dimension::planar, core::Symmetry::none) ==
          Approx(pi * rad * rad).epsilon(0.01));
    CHECK(shape->exact_volume(core::Dimension::axisymmetric, core::Symmetry::none) ==
          Approx(4.0 / 3.0 * pi * rad * rad * rad).epsilon(0.015));
    for (const auto d :
         {core::Dimension::three_d, core::Dimension::axisymmetric, core::Dimension::planar}) {
      INFO("dimension " << core::to_string(d));
      auto c = base_case(d, d == core::Dimension::three_d ? 0.2 * mm : 0.1 * mm);
      c.projectile.shape = core::ProjectileShape::mesh;
      c.projectile.mesh_file = mesh("icosphere.off");
      c.projectile.mesh_scale = scale;
      geo::LayoutReport r;
      const auto p = geo::generate_layout(c, &r);
      check_masses(c, p, r);
    }
  }
}

TEST_CASE("leading extent of tilted shapes places the leading point at the standoff",
          "[unit][layout]") {
  const double t = 30 * pi / 180;
  const auto cube = geo::make_mesh_shape(mesh("unit_cube.stl"), 2 * mm);
  CHECK(cube->leading_extent(t, core::Dimension::three_d) ==
        Approx(1 * mm * (std::cos(t) + std::sin(t))));
  CHECK(cube->leading_extent(t, core::Dimension::planar) ==
        Approx(1 * mm * (std::cos(t) + std::sin(t))));
  CHECK(cube->leading_extent(0, core::Dimension::axisymmetric) == Approx(1 * mm));
  const auto cylinder = geo::make_cylinder(3 * mm, 2 * mm);
  CHECK(cylinder->leading_extent(t, core::Dimension::three_d) ==
        Approx(1 * mm * std::cos(t) + 1.5 * mm * std::sin(t)));
  CHECK(geo::make_sphere(3 * mm)->leading_extent(t, core::Dimension::three_d) == Approx(1.5 * mm));
}

TEST_CASE("mesh errors name the file", "[unit][layout]") {
  const auto dir = materials_dir();
  CHECK_THROWS_AS(geo::make_mesh_shape(dir / "absent.stl", 1.0), core::InputError);
  CHECK_THROWS_WITH(geo::make_mesh_shape(dir / "absent.stl", 1.0), Contains("absent.stl"));
  std::ofstream(dir / "open.off") << "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n";
  CHECK_THROWS_WITH(geo::make_mesh_shape(dir / "open.off", 1.0), Contains("not closed"));
  std::ofstream(dir / "garbage.stl") << "this is not a mesh\n";
  CHECK_THROWS_AS(geo::make_mesh_shape(dir / "garbage.stl", 1.0), core::InputError);
}

TEST_CASE("counts through each layer's thickness as specified", "[unit][layout]") {
  const auto d =
      GENERATE(core::Dimension::planar, core::Dimension::axisymmetric, core::Dimension::three_d);
  INFO("dimension " << core::to_string(d));
  auto c = base_case(d, 0.25 * mm);
  c.layers[0].thickness_m = 1.1 * mm;  // 4.4 -> 4 rows of 0.275 mm
  double front = 0;
  for (auto& l : c.layers) {
    front += l.gap_m;
    l.front_m = front;
    front += l.thickness_m;
  }
  geo::LayoutReport r;
  const auto p = geo::generate_layout(c, &r);
  const int expected[] = {4, 8, 6};
  for (int k = 0; k < 3; ++k) {
    INFO("layer " << c.layers[static_cast<std::size_t>(k)].name);
    const auto rows = stacking_rows(p, k + 1);
    CHECK(static_cast<int>(rows.size()) == expected[k]);
    CHECK(r.bodies[static_cast<std::size_t>(k) + 1].particles_through_thickness == expected[k]);
    const auto& l = c.layers[static_cast<std::size_t>(k)];
    const double pitch = l.thickness_m / expected[k];
    CHECK(*rows.begin() == Approx(l.front_m + pitch / 2).margin(1e-9));
    CHECK(*rows.rbegin() == Approx(l.rear_m() - pitch / 2).margin(1e-9));
  }
}

TEST_CASE("no two particles closer than 0.5 spacing across interfaces", "[unit][layout]") {
  const auto d =
      GENERATE(core::Dimension::planar, core::Dimension::axisymmetric, core::Dimension::three_d);
  const bool close_packed = GENERATE(false, true);
  const auto shape = GENERATE(core::ProjectileShape::sphere, core::ProjectileShape::cylinder,
                              core::ProjectileShape::mesh);
  INFO("dimension " << core::to_string(d) << (close_packed ? ", close packed" : ""));
  const double s = 0.25 * mm;
  auto c = base_case(d, s);
  if (close_packed) {
    c.lattice =
        d == core::Dimension::three_d ? core::Lattice::close_packed : core::Lattice::hexagonal;
  }
  c.projectile.shape = shape;
  c.projectile.length_m = 2 * mm;
  c.projectile.mesh_file = mesh("unit_cube.stl");  // a tilted cube: its edge leads
  c.projectile.mesh_scale = 2 * mm;
  c.projectile.standoff_m = 0.0;  // touching the bumper
  if (d != core::Dimension::axisymmetric) c.projectile.angle_rad = 30 * pi / 180;  // tilted
  // Layers of thicknesses that round up and down, with no gap between the last two.
  c.layers[0].thickness_m = 0.6 * mm;
  c.layers[1].gap_m = 0.0;
  c.layers[1].thickness_m = 0.87 * mm;
  double front = 0;
  for (auto& l : c.layers) {
    front += l.gap_m;
    l.front_m = front;
    front += l.thickness_m;
  }
  geo::LayoutReport r;
  const auto p = geo::generate_layout(c, &r);
  CHECK(min_distance_between_bodies(p, s) >= 0.5 * s);
}

TEST_CASE("resolution: warning below 4 particles, error below the minimum", "[unit][layout]") {
  auto c = base_case(core::Dimension::axisymmetric, 0.25 * mm);
  SECTION("3 rows: a warning naming the layer") {
    c.layers[0].thickness_m = 0.75 * mm;
    geo::LayoutReport r;
    (void)geo::generate_layout(c, &r);
    REQUIRE(r.warnings.size() == 1);
    CHECK_THAT(r.warnings[0], Contains("bumper") && Contains("3 particles"));
    CHECK(r.bodies[1].particles_through_thickness == 3);
  }
  SECTION("1 row: InputError naming the file, the key and the layer") {
    c.layers[0].thickness_m = 0.3 * mm;
    CHECK_THROWS_AS(geo::generate_layout(c), core::InputError);
    CHECK_THROWS_WITH(geo::generate_layout(c), Contains("test.toml") &&
                                                   Contains("layer[1].thickness") &&
                                                   Contains("bumper"));
  }
  SECTION("2 rows pass; a case may raise the minimum") {
    c.layers[0].thickness_m = 0.5 * mm;
    geo::LayoutReport r;
    (void)geo::generate_layout(c, &r);
    CHECK(r.bodies[1].particles_through_thickness == 2);
    c.min_particles_through_thickness = 3;
    CHECK_THROWS_AS(geo::generate_layout(c), core::InputError);
  }
}

TEST_CASE("symmetry planes halve and quarter the 3-D model", "[unit][layout]") {
  auto c = base_case(core::Dimension::three_d, 0.2 * mm);
  geo::LayoutReport full;
  geo::LayoutReport half;
  geo::LayoutReport quarter;
  (void)geo::generate_layout(c, &full);
  c.symmetry = core::Symmetry::half;
  const auto ph = geo::generate_layout(c, &half);
  c.symmetry = core::Symmetry::quarter;
  const auto pq = geo::generate_layout(c, &quarter);
  for (std::size_t b = 0; b < full.bodies.size(); ++b) {
    INFO("body " << full.bodies[b].name);
    CHECK(half.bodies[b].mass_kg == Approx(full.bodies[b].mass_kg / 2).epsilon(1e-9));
    CHECK(quarter.bodies[b].mass_kg == Approx(full.bodies[b].mass_kg / 4).epsilon(1e-9));
    // Each model's lattice starts on its symmetry planes (no particle on a plane), so the
    // counts differ a little from full / 2; the lattice volumes stay honest.
    CHECK(half.bodies[b].lattice_volume_m3 == Approx(half.bodies[b].exact_volume_m3).epsilon(0.03));
    CHECK(quarter.bodies[b].lattice_volume_m3 ==
          Approx(quarter.bodies[b].exact_volume_m3).epsilon(0.03));
  }
  for (const auto& x : ph.position) REQUIRE(x[0] > 0);
  for (const auto& x : pq.position) REQUIRE((x[0] > 0 && x[1] > 0));
}

TEST_CASE("oblique impact: velocity vector, and where it is refused", "[unit][layout]") {
  const double angle = 30 * pi / 180;
  const double v = 6500;
  SECTION("planar: V (sin, cos)") {
    auto c = base_case(core::Dimension::planar, 0.25 * mm);
    c.projectile.angle_rad = angle;
    const auto p = geo::generate_layout(c);
    CHECK(p.velocity[0][0] == Approx(v * std::sin(angle)));
    CHECK(p.velocity[0][1] == Approx(v * std::cos(angle)));
    CHECK(p.velocity[0][2] == 0);
  }
  SECTION("3-D: V (sin, 0, cos); layers at rest") {
    auto c = base_case(core::Dimension::three_d, 0.25 * mm);
    c.projectile.angle_rad = angle;
    const auto p = geo::generate_layout(c);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.body[i] == 0) {
        REQUIRE(p.velocity[i][0] == Approx(v * std::sin(angle)));
        REQUIRE(p.velocity[i][1] == 0);
        REQUIRE(p.velocity[i][2] == Approx(v * std::cos(angle)));
      } else {
        REQUIRE(p.velocity[i] == core::Vec3d{0, 0, 0});
      }
    }
  }
  SECTION("axisymmetric and symmetry planes are normal impacts only") {
    auto c = base_case(core::Dimension::axisymmetric, 0.25 * mm);
    c.projectile.angle_rad = angle;
    CHECK_THROWS_WITH(geo::generate_layout(c), Contains("projectile.angle"));
    c = base_case(core::Dimension::three_d, 0.25 * mm);
    c.symmetry = core::Symmetry::half;
    c.projectile.angle_rad = angle;
    CHECK_THROWS_AS(geo::generate_layout(c), core::InputError);
  }
}

TEST_CASE("particle fields, ids and placement", "[unit][layout]") {
  const auto d =
      GENERATE(core::Dimension::planar, core::Dimension::axisymmetric, core::Dimension::three_d);
  auto c = base_case(d, 0.25 * mm);
  c.layers[2].material = "TestAl";  // a material used twice appears once
  geo::LayoutReport r;
  const auto p = geo::generate_layout(c, &r);
  CHECK(p.dimension == d);
  CHECK(p.spacing_m == 0.25 * mm);
  CHECK(p.case_toml == c.resolved_toml);
  CHECK(p.body_names == std::vector<std::string>{"projectile", "bumper", "middle", "rear_wall"});
  CHECK(p.material_names == std::vector<std::string>{"TestAl", "TestCFRP"});
  const std::size_t axis = d == core::Dimension::three_d ? 2 : 1;
  double lead = -1e9;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto b = static_cast<std::size_t>(p.body[i]);
    const std::string& material = p.material_names.at(static_cast<std::size_t>(p.material[i]));
    REQUIRE(material == (b == 0 ? c.projectile.material : c.layers[b - 1].material));
    REQUIRE(p.density[i] == density_of(material));
    REQUIRE(p.mass[i] == Approx(p.density[i] * p.volume[i]));
    REQUIRE(p.smoothing_length[i] == Approx(1.3 * 0.25 * mm));
    REQUIRE(p.pressure[i] == 0);
    if (b == 0) {
      lead = std::max(lead, p.position[i][axis]);
      REQUIRE(std::abs(p.position[i][0]) <= 1.5 * mm);
    } else {
      REQUIRE(p.position[i][axis] > c.layers[b - 1].front_m);
      REQUIRE(p.position[i][axis] < c.layers[b - 1].rear_m());
    }
  }
  // The sphere's leading point is standoff ahead of the bumper; its first row half a cell behind.
  CHECK(lead <= -c.projectile.standoff_m);
  CHECK(lead >= -c.projectile.standoff_m - 0.25 * mm);
}

TEST_CASE("material density lookup", "[unit][layout]") {
  CHECK(core::material_density(materials_dir(), "TestAl") == Approx(2700));
  CHECK(core::material_density(materials_dir(), "TestCu") == Approx(8960));
  CHECK_THROWS_WITH(core::material_density(materials_dir(), "Absent"), Contains("Absent.toml"));
  CHECK_THROWS_WITH(core::material_density(materials_dir(), "NoDensity"),
                    Contains("material.density") && Contains("missing"));
  CHECK_THROWS_WITH(core::material_density(materials_dir(), "BadUnit"),
                    Contains("BadUnit.toml:2") && Contains("material.density"));
  CHECK_THROWS_AS(core::material_density(materials_dir(), "../etc/passwd"), core::InputError);
}

TEST_CASE("the particle count is estimated from the geometry, close to the layout's",
          "[unit][layout]") {
  const auto d =
      GENERATE(core::Dimension::planar, core::Dimension::axisymmetric, core::Dimension::three_d);
  const bool close_packed = GENERATE(false, true);
  const auto shape = GENERATE(core::ProjectileShape::sphere, core::ProjectileShape::cylinder,
                              core::ProjectileShape::mesh);
  INFO("dimension " << core::to_string(d) << (close_packed ? ", close packed" : "") << ", shape "
                    << core::to_string(shape));
  auto c = base_case(d, 0.25 * mm);
  if (close_packed) {
    c.lattice =
        d == core::Dimension::three_d ? core::Lattice::close_packed : core::Lattice::hexagonal;
  }
  c.projectile.shape = shape;
  c.projectile.length_m = 2 * mm;
  c.projectile.mesh_file = mesh("unit_cube.stl");
  c.projectile.mesh_scale = 2 * mm;
  const double n = static_cast<double>(geo::generate_layout(c).size());
  // Within 10 %: the bodies are 8 to 80 spacings across, so their boundary rows are a few
  // per cent of the sites either side of the exact measure. The reader's estimate leaves a
  // mesh out (it is sized once read); the layout's own check counts it.
  if (shape != core::ProjectileShape::mesh) {
    CHECK(core::estimated_particles(c) == Approx(n).epsilon(0.1));
  }
  c.max_particles = static_cast<long long>(1.1 * n);
  CHECK_NOTHROW(geo::generate_layout(c));
  // A limit below the count refuses the layout, naming the estimate and the limit.
  c.max_particles = static_cast<long long>(0.9 * n);
  CHECK_THROWS_WITH(geo::generate_layout(c),
                    Contains("test.toml") && Contains("case.spacing") &&
                        Contains(fmt::format("case.max_particles = {}", c.max_particles)) &&
                        Contains("--set case.max_particles="));
}

TEST_CASE("hostile sizes are refused before any lattice is made", "[unit][layout]") {
  SECTION("a 1 m sphere at 2 mm in 3-D (it grew to 2.9 GB)") {
    auto c = base_case(core::Dimension::three_d, 2 * mm);
    c.projectile.diameter_m = 1.0;
    for (auto& l : c.layers) l.width_m = 2.0;
    // pi/6 x 500^3 = 6.5e7 for the sphere, pi/4 x 1000^2 x (1 + 1 + 1) rows for the layers.
    CHECK_THROWS_WITH(geo::generate_layout(c), Contains("about 6.78e+07 particles") &&
                                                   Contains("case.max_particles = 10000000"));
  }
  SECTION("spacing 1e-300 mm is not '1 particle row'") {
    auto c = base_case(core::Dimension::axisymmetric, 1e-303);
    CHECK_THROWS_WITH(geo::generate_layout(c), Contains("more than 1e18 particles"));
  }
  SECTION("a layer fewer than min_particles_through_thickness spacings wide") {
    auto c = base_case(core::Dimension::axisymmetric, 0.25 * mm);
    c.projectile.diameter_m = 0.3 * mm;
    c.layers[2].width_m = 0.4 * mm;  // radius 0.8 spacings: 3 particles through, 1 across
    CHECK_THROWS_WITH(geo::generate_layout(c),
                      Contains("layer[3].width") && Contains("0.8 particle spacings in radius"));
    c.dimension = core::Dimension::planar;
    c.layers[2].width_m = 0.45 * mm;  // 1.8 spacings wide
    CHECK_THROWS_WITH(geo::generate_layout(c), Contains("1.8 particle spacings wide"));
    c.layers[2].width_m = 0.5 * mm;  // 2: the minimum passes
    CHECK_NOTHROW(geo::generate_layout(c));
  }
  SECTION("a projectile wider than a layer") {
    auto c = base_case(core::Dimension::axisymmetric, 0.25 * mm);
    c.layers[2].width_m = 2.5 * mm;
    CHECK_THROWS_WITH(geo::generate_layout(c),
                      Contains("layer[3].width") && Contains("narrower than the projectile"));
    c.projectile.shape = core::ProjectileShape::mesh;  // the mesh's size is known once read
    c.projectile.mesh_file = mesh("unit_cube.stl");
    c.projectile.mesh_scale = 3 * mm;
    c.layers[2].width_m = 2.9 * mm;
    CHECK_THROWS_WITH(geo::generate_layout(c), Contains("narrower than the projectile (0.003 m"));
    c.layers[2].width_m = 3.0 * mm;
    CHECK_NOTHROW(geo::generate_layout(c));
  }
}
