// The case reader: a full case read back field by field, --set overrides through the same
// checks, and each bad input giving a one-line InputError with file, key, line and value.
// Material files are written to a temporary folder, so these tests do not depend on materials/.
#include <toml++/toml.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "core/input_error.hpp"
#include "core/particle_set.hpp"
#include "core/toml_reader.hpp"

namespace fs = std::filesystem;
using sphield::core::Case;
using sphield::core::Dimension;
using sphield::core::InputError;
using sphield::core::read_case;
using sphield::core::read_case_text;

namespace {

constexpr double round_off = 1e-12;  // SI conversions are exact decimal scalings
constexpr double deg = std::numbers::pi / 180.0;

bool close(double actual, double expected) {
  return std::abs(actual - expected) <= round_off * std::max(std::abs(expected), 1e-300);
}

// A fresh folder with materials/ (the test materials) and cases/, removed afterwards.
class TestFolder {
 public:
  TestFolder() {
    std::random_device seed;
    root_ = fs::temp_directory_path() / ("sphield-case-test-" + std::to_string(seed()));
    fs::create_directories(root_ / "materials");
    fs::create_directories(root_ / "cases");
    for (const char* name :
         {"Al7075-T6", "Al1100-O", "CFRP-AS4-3501-6", "Al6061-T6", "Al2219-T87", "Al2017-T4"}) {
      write(fs::path("materials") / (std::string(name) + ".toml"),
            "[material]\nname = \"" + std::string(name) + "\"\ndensity = \"2700 kg/m^3\"\n");
    }
  }
  ~TestFolder() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  TestFolder(const TestFolder&) = delete;
  TestFolder& operator=(const TestFolder&) = delete;

  fs::path write(const fs::path& relative, const std::string& text) const {
    const fs::path path = root_ / relative;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path;
  }
  [[nodiscard]] fs::path materials() const { return root_ / "materials"; }
  [[nodiscard]] const fs::path& root() const { return root_; }

 private:
  fs::path root_;
};

// Sets SPHIELD_MATERIALS for one test and restores it (other tests in this binary rely on it).
class MaterialsEnvironment {
 public:
  explicit MaterialsEnvironment(const fs::path& dir) {
    if (const char* old = std::getenv("SPHIELD_MATERIALS")) old_ = old;
    ::setenv("SPHIELD_MATERIALS", dir.c_str(), 1);
  }
  ~MaterialsEnvironment() {
    if (old_) {
      ::setenv("SPHIELD_MATERIALS", old_->c_str(), 1);
    } else {
      ::unsetenv("SPHIELD_MATERIALS");
    }
  }
  MaterialsEnvironment(const MaterialsEnvironment&) = delete;
  MaterialsEnvironment& operator=(const MaterialsEnvironment&) = delete;

 private:
  std::optional<std::string> old_;
};

// The seed's shield with every section, most keys away from their defaults.
const std::string good_case = R"([case]
name = "test-shield"
dimension = "axisymmetric"
spacing = "0.25 mm"
end_time = "150 us"
lattice = "hexagonal"
smoothing_length_factor = 1.5
symmetry = "none"
min_particles_through_thickness = 3
max_particles = 5000000

[projectile]
material = "Al1100-O"
shape = "sphere"
diameter = "15 mm"
velocity = "1.5 km/s"
angle = "0 deg"
standoff = "0.5 mm"

[[layer]]
name = "bumper"
material = "Al7075-T6"
thickness = "2.5 mm"
gap = "0 mm"
width = "100 mm"

[[layer]]
name = "cfrp"
material = "CFRP-AS4-3501-6"
thickness = "10 mm"
gap = "70 mm"
width = "150 mm"
layup_angle = "45 deg"

[[layer]]
name = "rear_wall"
material = "Al7075-T6"
thickness = "5 mm"
gap = "40 mm"
width = "150 mm"

[solver]
kernel = "cubic_spline"
cfl = 0.25
artificial_viscosity_alpha = 1.5
artificial_viscosity_beta = 3.0
artificial_stress = false
artificial_stress_epsilon = 0.2
variable_smoothing_length = false
neighbour_skin = 0.1
min_dt = "1e-13 s"
initial_temperature = "20 C"
heat_conduction = 0
material_model = "elastic_plastic"
gradient_correction = true
force_correction = true
stop_when_settled = true
shock_heating = false
molten_spall = false
skip_resting_bodies = false

[output]
snapshot_every = "2 us"
vtk = false
checkpoint_every = "10 us"
)";

// Only the required keys.
const std::string minimal_case = R"([case]
name = "minimal"
spacing = "0.5 mm"
end_time = "10 us"

[projectile]
material = "Al1100-O"
diameter = "3 mm"
velocity = "6.5 km/s"

[[layer]]
name = "plate"
material = "Al7075-T6"
thickness = "2 mm"
width = "40 mm"
)";

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  return text;
}

// 1-based line of the first line containing needle.
int line_of(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find(needle) != std::string::npos) return number;
  }
  FAIL("'" << needle << "' not in the case text");
  return 0;
}

// Reads text (written as cases/bad.toml) and returns the InputError's message.
std::string error_of(const TestFolder& folder, const std::string& text,
                     const std::vector<std::string>& overrides = {}) {
  const fs::path file = folder.write("cases/bad.toml", text);
  try {
    (void)read_case(file, overrides, folder.materials());
  } catch (const InputError& error) {
    const std::string message = error.what();
    INFO(message);
    CHECK(message.find('\n') == std::string::npos);  // one line
    return message;
  }
  FAIL("no InputError for:\n" << text);
  return {};
}

// The message names the file with the line, the key, the value and the reason.
void check_error(const TestFolder& folder, const std::string& text, const std::string& line_needle,
                 const std::string& key, const std::string& value, const std::string& reason) {
  const std::string message = error_of(folder, text);
  INFO(message);
  const std::string where = (folder.root() / "cases/bad.toml").string() + ":" +
                            std::to_string(line_of(text, line_needle)) + ": ";
  CHECK(message.rfind(where, 0) == 0);
  CHECK(message.find("key '" + key + "'") != std::string::npos);
  if (!value.empty()) CHECK(message.find("= '" + value + "'") != std::string::npos);
  CHECK(message.find(reason) != std::string::npos);
}

// Every key path present in a TOML document, arrays of tables written "layer[].key".
void collect_keys(const toml::table& table, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& [key, node] : table) {
    const std::string path =
        prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    out.insert(path);
    if (const auto* sub = node.as_table()) collect_keys(*sub, path, out);
    if (node.is_array_of_tables()) {
      for (const auto& element : *node.as_array())
        collect_keys(*element.as_table(), path + "[]", out);
    }
  }
}

}  // namespace

TEST_CASE("a full case reads back field by field", "[unit]") {
  const TestFolder folder;
  const MaterialsEnvironment environment(folder.materials());
  const fs::path file = folder.write("cases/good.toml", good_case);
  const Case c = read_case(file);

  CHECK(c.source == file);
  CHECK(c.materials_dir == folder.materials());
  CHECK(c.name == "test-shield");
  CHECK(c.dimension == Dimension::axisymmetric);
  CHECK(close(c.spacing_m, 0.25e-3));
  CHECK(close(c.end_time_s, 150e-6));
  CHECK(c.lattice == sphield::core::Lattice::hexagonal);
  CHECK(c.smoothing_length_factor == 1.5);
  CHECK(c.symmetry == sphield::core::Symmetry::none);
  CHECK(c.min_particles_through_thickness == 3);
  CHECK(c.max_particles == 5000000);

  CHECK(c.projectile.material == "Al1100-O");
  CHECK(c.projectile.shape == sphield::core::ProjectileShape::sphere);
  CHECK(close(c.projectile.diameter_m, 15e-3));
  CHECK(c.projectile.length_m == 0.0);
  CHECK(c.projectile.mesh_file.empty());
  CHECK(c.projectile.mesh_scale == 1.0);
  CHECK(close(c.projectile.velocity_m_s, 1500.0));
  CHECK(c.projectile.angle_rad == 0.0);
  CHECK(close(c.projectile.standoff_m, 0.5e-3));

  REQUIRE(c.layers.size() == 3);
  CHECK(c.layers[0].name == "bumper");
  CHECK(c.layers[0].material == "Al7075-T6");
  CHECK(close(c.layers[0].thickness_m, 2.5e-3));
  CHECK(c.layers[0].gap_m == 0.0);
  CHECK(close(c.layers[0].width_m, 0.1));
  CHECK(c.layers[0].layup_angle_rad == 0.0);
  CHECK(c.layers[0].front_m == 0.0);
  CHECK(c.layers[1].name == "cfrp");
  CHECK(c.layers[1].material == "CFRP-AS4-3501-6");
  CHECK(close(c.layers[1].thickness_m, 10e-3));
  CHECK(close(c.layers[1].gap_m, 70e-3));
  CHECK(close(c.layers[1].width_m, 0.15));
  CHECK(close(c.layers[1].layup_angle_rad, 45 * deg));
  CHECK(close(c.layers[1].front_m, 72.5e-3));
  CHECK(c.layers[2].name == "rear_wall");
  CHECK(close(c.layers[2].front_m, 122.5e-3));
  CHECK(close(c.layers[2].rear_m(), 127.5e-3));
  // The seed's 120 mm from the bumper's rear face to the rear wall's front face.
  CHECK(close(c.layers[2].front_m - c.layers[0].rear_m(), 120e-3));

  CHECK(c.solver.kernel == sphield::core::KernelKind::cubic_spline);
  CHECK(c.solver.cfl == 0.25);
  CHECK(c.solver.artificial_viscosity_alpha == 1.5);
  CHECK(c.solver.artificial_viscosity_beta == 3.0);
  CHECK_FALSE(c.solver.artificial_stress);
  CHECK(c.solver.artificial_stress_epsilon == 0.2);
  CHECK_FALSE(c.solver.variable_smoothing_length);
  CHECK(c.solver.neighbour_skin == 0.1);
  CHECK(close(c.solver.min_dt_s, 1e-13));
  CHECK(close(c.solver.initial_temperature_k, 293.15));
  CHECK(c.solver.heat_conduction == 0.0);
  CHECK(c.solver.material_model == "elastic_plastic");
  CHECK(c.solver.gradient_correction);
  CHECK(c.solver.force_correction);
  CHECK_FALSE(c.solver.shock_heating);  // both on by default
  CHECK_FALSE(c.solver.molten_spall);
  CHECK_FALSE(c.solver.skip_resting_bodies);  // on by default

  CHECK(close(c.output.snapshot_every_s, 2e-6));
  CHECK_FALSE(c.output.vtk);
  CHECK(close(c.output.checkpoint_every_s, 10e-6));

  const toml::table resolved = toml::parse(c.resolved_toml);
  CHECK(resolved["case"]["name"].value_or(std::string()) == "test-shield");
  CHECK(resolved["layer"][2]["gap"].value_or(std::string()) == "40 mm");
}

TEST_CASE("omitted keys take the declared defaults, which match the structs'", "[unit]") {
  const TestFolder folder;
  const Case c =
      read_case_text(minimal_case, folder.root() / "cases/minimal.toml", {}, folder.materials());
  const Case blank;
  CHECK(c.dimension == Dimension::axisymmetric);
  CHECK(c.lattice == sphield::core::Lattice::square);
  CHECK(c.smoothing_length_factor == blank.smoothing_length_factor);
  CHECK(c.symmetry == blank.symmetry);
  CHECK(c.min_particles_through_thickness == blank.min_particles_through_thickness);
  CHECK(c.max_particles == blank.max_particles);
  CHECK(c.projectile.shape == sphield::core::ProjectileShape::sphere);
  CHECK(c.projectile.angle_rad == 0.0);
  CHECK(c.projectile.standoff_m == c.spacing_m);  // one spacing
  CHECK(c.layers[0].gap_m == 0.0);
  CHECK(c.layers[0].layup_angle_rad == 0.0);

  const sphield::core::SolverSettings s;
  CHECK(c.solver.kernel == s.kernel);
  CHECK(c.solver.cfl == s.cfl);
  CHECK(c.solver.artificial_viscosity_alpha == s.artificial_viscosity_alpha);
  CHECK(c.solver.artificial_viscosity_beta == s.artificial_viscosity_beta);
  CHECK(c.solver.artificial_stress == s.artificial_stress);
  CHECK(c.solver.artificial_stress_epsilon == s.artificial_stress_epsilon);
  CHECK(c.solver.variable_smoothing_length == s.variable_smoothing_length);
  CHECK(c.solver.neighbour_skin == s.neighbour_skin);
  CHECK(close(c.solver.min_dt_s, s.min_dt_s));
  CHECK(c.solver.initial_temperature_k == s.initial_temperature_k);
  CHECK(c.solver.heat_conduction == s.heat_conduction);
  CHECK(c.solver.material_model == s.material_model);
  CHECK(c.solver.gradient_correction == s.gradient_correction);
  CHECK(c.solver.force_correction == s.force_correction);
  CHECK(c.solver.shock_heating == s.shock_heating);
  CHECK(c.solver.molten_spall == s.molten_spall);
  CHECK(c.solver.skip_resting_bodies == s.skip_resting_bodies);
  const sphield::core::OutputSettings o;
  CHECK(close(c.output.snapshot_every_s, o.snapshot_every_s));
  CHECK(c.output.vtk == o.vtk);
  CHECK(c.output.checkpoint_every_s == o.checkpoint_every_s);

  // The resolved case writes the defaults out, and reads back to itself.
  const toml::table resolved = toml::parse(c.resolved_toml);
  CHECK(resolved["case"]["lattice"].value_or(std::string()) == "square");
  CHECK(resolved["projectile"]["standoff"].value_or(std::string()) == "0.5 mm");
  CHECK(resolved["solver"]["kernel"].value_or(std::string()) == "wendland_c2");
  CHECK(resolved["solver"]["cfl"].value_or(0.0) == s.cfl);
  CHECK(resolved["output"]["vtk"].value_or(false));
  CHECK(resolved["layer"][0]["gap"].value_or(std::string()) == "0 mm");
  CHECK_FALSE(resolved["projectile"]["scale"]);  // mesh only
  const Case again =
      read_case_text(c.resolved_toml, folder.root() / "cases/minimal.toml", {}, folder.materials());
  CHECK(again.resolved_toml == c.resolved_toml);
  CHECK(again.projectile.standoff_m == c.projectile.standoff_m);
  CHECK(again.solver.min_dt_s == c.solver.min_dt_s);
}

TEST_CASE("3d cases default to the cubic lattice and take symmetry and oblique impact", "[unit]") {
  const TestFolder folder;
  const fs::path source = folder.root() / "cases/minimal.toml";
  const Case c =
      read_case_text(minimal_case, source, {"case.dimension=3d", "projectile.angle=\"30 deg\""},
                     folder.materials());
  CHECK(c.dimension == Dimension::three_d);
  CHECK(c.lattice == sphield::core::Lattice::cubic);
  CHECK(close(c.projectile.angle_rad, 30 * deg));
  const Case quarter =
      read_case_text(minimal_case, source,
                     {"case.dimension=3d", "case.symmetry=quarter", "case.lattice=close_packed"},
                     folder.materials());
  CHECK(quarter.symmetry == sphield::core::Symmetry::quarter);
  CHECK(quarter.lattice == sphield::core::Lattice::close_packed);
  const Case planar =
      read_case_text(minimal_case, source, {"case.dimension=planar"}, folder.materials());
  CHECK(planar.dimension == Dimension::planar);
  CHECK(planar.lattice == sphield::core::Lattice::square);
}

TEST_CASE("cylinder and mesh projectiles", "[unit]") {
  const TestFolder folder;
  const std::string cylinder =
      replace_once(minimal_case, "diameter = \"3 mm\"",
                   "shape = \"cylinder\"\ndiameter = \"3 mm\"\nlength = \"6 mm\"");
  const Case c = read_case_text(cylinder, folder.root() / "cases/c.toml", {}, folder.materials());
  CHECK(c.projectile.shape == sphield::core::ProjectileShape::cylinder);
  CHECK(close(c.projectile.length_m, 6e-3));

  folder.write("cases/meshes/cube.stl", "solid cube\nendsolid cube\n");
  const std::string mesh =
      replace_once(minimal_case, "diameter = \"3 mm\"",
                   "shape = \"mesh\"\nfile = \"meshes/cube.stl\"\nscale = \"1 mm\"");
  const Case m = read_case_text(mesh, folder.root() / "cases/m.toml", {}, folder.materials());
  CHECK(m.projectile.shape == sphield::core::ProjectileShape::mesh);
  CHECK(m.projectile.mesh_file == folder.root() / "cases/meshes/cube.stl");
  CHECK(close(m.projectile.mesh_scale, 1e-3));
  CHECK(m.projectile.diameter_m == 0.0);

  // An absolute path is taken as it is.
  const std::string absolute =
      replace_once(mesh, "meshes/cube.stl", (folder.root() / "cases/meshes/cube.stl").string());
  const Case a =
      read_case_text(absolute, folder.root() / "elsewhere/a.toml", {}, folder.materials());
  CHECK(a.projectile.mesh_file == folder.root() / "cases/meshes/cube.stl");

  using Catch::Matchers::Contains;
  CHECK_THAT(error_of(folder, replace_once(mesh, "meshes/cube.stl", "meshes/sphere.stl")),
             Contains("key 'projectile.file' = 'meshes/sphere.stl': no such mesh file"));
  CHECK_THAT(error_of(folder, replace_once(mesh, "meshes/cube.stl", "../cases/meshes/cube.stl")),
             Contains("must stay inside the case file's folder"));
  CHECK_THAT(error_of(folder, replace_once(mesh, "meshes/cube.stl", "meshes/cube.step")),
             Contains("must be an .stl, .off, .obj or .ply mesh"));
  CHECK_THAT(error_of(folder, replace_once(mesh, "scale = \"1 mm\"", "diameter = \"3 mm\"")),
             Contains("key 'projectile.diameter'") && Contains("only used with"));
  CHECK_THAT(error_of(folder, replace_once(minimal_case, "diameter = \"3 mm\"",
                                           "diameter = \"3 mm\"\nlength = \"6 mm\"")),
             Contains("key 'projectile.length' = '6 mm': only used with shape = \"cylinder\""));
  CHECK_THAT(error_of(folder, replace_once(cylinder, "length = \"6 mm\"\n", "")),
             Contains("key 'projectile.length': missing required key"));
}

TEST_CASE("--set overrides change the case", "[unit]") {
  const TestFolder folder;
  const fs::path file = folder.write("cases/good.toml", good_case);
  const Case c = read_case(file,
                           {"projectile.diameter=4 mm", "layer.2.thickness=\"3 mm\"",
                            "case.name = renamed", "output.vtk=true", "solver.cfl=0.2"},
                           folder.materials());
  CHECK(close(c.projectile.diameter_m, 4e-3));
  CHECK(close(c.layers[1].thickness_m, 3e-3));
  CHECK(close(c.layers[2].front_m, (2.5 + 70 + 3 + 40) * 1e-3));  // stacking follows
  CHECK(c.name == "renamed");
  CHECK(c.output.vtk);
  CHECK(c.solver.cfl == 0.2);

  // The resolved TOML holds the overrides and reads back to the same case.
  const Case again = read_case_text(c.resolved_toml, file, {}, folder.materials());
  CHECK(again.projectile.diameter_m == c.projectile.diameter_m);
  CHECK(again.layers[1].thickness_m == c.layers[1].thickness_m);
  CHECK(again.name == "renamed");
  CHECK(again.resolved_toml == c.resolved_toml);

  // An optional section the file leaves out is created for the override.
  const Case minimal =
      read_case_text(minimal_case, file, {"solver.kernel=cubic_spline"}, folder.materials());
  CHECK(minimal.solver.kernel == sphield::core::KernelKind::cubic_spline);
}

TEST_CASE("--set overrides go through the same checks", "[unit]") {
  const TestFolder folder;
  using Catch::Matchers::Contains;
  const std::string bad_toml = (folder.root() / "cases/bad.toml").string();
  // Quoted as TOML, or bare as a shell leaves it: the same range check.
  for (const std::string assignment : {"layer.1.thickness=\"-1 mm\"", "layer.1.thickness=-1 mm"}) {
    const std::string message = error_of(folder, good_case, {assignment});
    CHECK_THAT(message, Contains(bad_toml + " (--set " + assignment +
                                 "): key 'layer[1].thickness' "
                                 "= '-1 mm': must be > 0"));
  }
  CHECK_THAT(error_of(folder, good_case, {"projectile.diameter=4 km/s"}),
             Contains("--set") && Contains("key 'projectile.diameter' = '4 km/s'") &&
                 Contains("unit of velocity"));
  CHECK_THAT(error_of(folder, good_case, {"case.dimension=3d"}),
             Contains("key 'case.lattice' = 'hexagonal': a 3d case needs cubic or close_packed"));
  CHECK_THAT(error_of(folder, good_case, {"projectile.colour=red"}),
             Contains("key 'projectile.colour' = 'red': unknown key"));
}

TEST_CASE("--set on a path the case does not have names --set and the assignment", "[unit]") {
  const TestFolder folder;
  using Catch::Matchers::Contains;
  const std::string bad_toml = (folder.root() / "cases/bad.toml").string();
  CHECK_THAT(error_of(folder, good_case, {"projectiel.diameter=4 mm"}),
             Contains(bad_toml + ": --set 'projectiel.diameter=4 mm': no table 'projectiel'"));
  CHECK_THAT(error_of(folder, good_case, {"layer.4.thickness=1 mm"}),
             Contains("--set 'layer.4.thickness=1 mm': 'layer' has 3 element(s)"));
  CHECK_THAT(error_of(folder, good_case, {"layer.bumper.thickness=1 mm"}),
             Contains("--set 'layer.bumper.thickness=1 mm'") && Contains("index them from 1"));
  CHECK_THAT(error_of(folder, good_case, {"case.name.first=x"}),
             Contains("--set 'case.name.first=x': 'case.name' is a value, not a table"));
  CHECK_THAT(error_of(folder, good_case, {"projectile.diameter"}),
             Contains("--set 'projectile.diameter': expected KEY=VALUE"));
  CHECK_THAT(error_of(folder, good_case, {"projectile..diameter=1 mm"}),
             Contains("empty key segment"));
}

TEST_CASE("bad inputs: each a one-line error naming file, line, key and value", "[unit]") {
  const TestFolder folder;

  SECTION("unknown key") {
    const std::string text = replace_once(good_case, "velocity = \"1.5 km/s\"",
                                          "velocity = \"1.5 km/s\"\ncolour = \"red\"");
    check_error(folder, text, "colour", "projectile.colour", "red", "unknown key");
  }
  SECTION("misspelt key: reported as unknown, with a suggestion") {
    const std::string text =
        replace_once(good_case, "thickness = \"10 mm\"", "thicknes = \"10 mm\"");
    check_error(folder, text, "thicknes =", "layer[2].thicknes", "10 mm",
                "unknown key; did you mean 'thickness'?");
  }
  SECTION("unknown section") {
    const std::string text = replace_once(good_case, "[output]", "[outptu]");
    check_error(folder, text, "[outptu]", "outptu", "", "did you mean 'output'?");
  }
  SECTION("missing key: the line of its table") {
    const std::string text = replace_once(good_case, "velocity = \"1.5 km/s\"\n", "");
    check_error(folder, text, "[projectile]", "projectile.velocity", "", "missing required key");
  }
  SECTION("missing layer key") {
    const std::string text = replace_once(good_case, "width = \"100 mm\"\n", "");
    check_error(folder, text, "[[layer]]", "layer[1].width", "", "missing required key");
  }
  SECTION("wrong unit") {
    const std::string text = replace_once(good_case, "\"2.5 mm\"", "\"2.5 km/s\"");
    check_error(folder, text, "2.5 km/s", "layer[1].thickness", "2.5 km/s",
                "'km/s' is a unit of velocity, not length");
  }
  SECTION("unknown unit") {
    const std::string text = replace_once(good_case, "\"150 us\"", "\"150 usec\"");
    check_error(folder, text, "150 usec", "case.end_time", "150 usec", "unknown unit 'usec'");
  }
  SECTION("quantity without a unit") {
    const std::string text = replace_once(good_case, "spacing = \"0.25 mm\"", "spacing = 0.25");
    check_error(folder, text, "spacing", "case.spacing", "0.25", "missing unit for length");
  }
  SECTION("quantity of the wrong type") {
    const std::string text = replace_once(good_case, "spacing = \"0.25 mm\"", "spacing = true");
    check_error(folder, text, "spacing", "case.spacing", "true", "expected a length");
  }
  SECTION("non-positive thickness") {
    for (const std::string bad : {"0 mm", "-1 mm"}) {
      const std::string text = replace_once(good_case, "\"10 mm\"", "\"" + bad + "\"");
      check_error(folder, text, "thickness = \"" + bad, "layer[2].thickness", bad, "must be > 0");
    }
  }
  SECTION("non-positive diameter, spacing, end time, width, velocity") {
    check_error(folder, replace_once(good_case, "\"15 mm\"", "\"0 mm\""), "diameter",
                "projectile.diameter", "0 mm", "must be > 0");
    check_error(folder, replace_once(good_case, "\"0.25 mm\"", "\"-0.25 mm\""), "spacing",
                "case.spacing", "-0.25 mm", "must be > 0");
    check_error(folder, replace_once(good_case, "\"150 us\"", "\"0 us\""), "end_time",
                "case.end_time", "0 us", "must be > 0");
    check_error(folder, replace_once(good_case, "\"100 mm\"", "\"0 m\""), "\"0 m\"",
                "layer[1].width", "0 m", "must be > 0");
    check_error(folder, replace_once(good_case, "\"1.5 km/s\"", "\"-1.5 km/s\""), "velocity",
                "projectile.velocity", "-1.5 km/s", "must be > 0");
  }
  SECTION("overlapping layers") {
    const std::string text = replace_once(good_case, "\"40 mm\"", "\"-11 mm\"");
    check_error(folder, text, "-11 mm", "layer[3].gap", "-11 mm",
                "must be >= 0: a negative gap overlaps layer 'cfrp'");
  }
  SECTION("a gap before the first layer") {
    const std::string text = replace_once(good_case, "gap = \"0 mm\"", "gap = \"5 mm\"");
    check_error(folder, text, "gap = \"5 mm", "layer[1].gap", "5 mm",
                "must be 0 for the first layer");
  }
  SECTION("duplicate layer names, or the projectile's") {
    // (The trailing blank only tells the two lines apart for line_of.)
    check_error(folder, replace_once(good_case, "\"cfrp\"", "\"bumper\" "), "\"bumper\" ",
                "layer[2].name", "bumper", "duplicate layer name");
    check_error(folder, replace_once(good_case, "\"rear_wall\"", "\"projectile\""),
                "name = \"projectile\"", "layer[3].name", "projectile", "projectile's body name");
  }
  SECTION("projectile starting inside a layer") {
    const std::string text = replace_once(good_case, "\"0.5 mm\"", "\"-1 mm\"");
    check_error(folder, text, "standoff", "projectile.standoff", "-1 mm",
                "must be >= 0: the projectile would start inside layer 'bumper'");
  }
  SECTION("missing material") {
    const std::string text = replace_once(good_case, "\"Al1100-O\"", "\"Unobtainium\"");
    check_error(folder, text, "Unobtainium", "projectile.material", "Unobtainium",
                "no material file '" + (folder.materials() / "Unobtainium.toml").string() + "'");
  }
  SECTION("a material name that is a path") {
    const std::string text = replace_once(good_case, "\"CFRP-AS4-3501-6\"", "\"../cases/good\"");
    check_error(folder, text, "../cases/good", "layer[2].material", "../cases/good",
                "not a material name");
  }
  SECTION("choices") {
    check_error(folder, replace_once(good_case, "\"axisymmetric\"", "\"2d\""), "dimension",
                "case.dimension", "2d", "must be one of planar, axisymmetric, 3d");
    check_error(folder, replace_once(good_case, "\"cubic_spline\"", "\"gaussian\""), "kernel",
                "solver.kernel", "gaussian", "must be one of cubic_spline, wendland_c2");
  }
  SECTION("the force correction needs the gradient correction") {
    check_error(
        folder,
        replace_once(good_case, "gradient_correction = true", "gradient_correction = false"),
        "force_correction", "solver.force_correction", "true",
        "needs solver.gradient_correction = true");
  }
  SECTION("hourglass control: planar or 3-D without symmetry, in range") {
    check_error(folder,
                replace_once(good_case, "force_correction = true",
                             "force_correction = true\nhourglass_stiffness = 1"),
                "hourglass_stiffness", "solver.hourglass_stiffness", "1",
                "works in planar and 3-D cases without symmetry planes only (case.dimension = "
                "\"axisymmetric\"");
    const std::string planar = replace_once(good_case, "\"axisymmetric\"", "\"planar\"");
    check_error(folder,
                replace_once(planar, "force_correction = true",
                             "force_correction = true\nhourglass_stiffness = 20"),
                "hourglass_stiffness", "solver.hourglass_stiffness", "20", "must be in [0, 10]");
  }
  SECTION("lattice and symmetry must fit the dimension") {
    check_error(folder, replace_once(good_case, "\"hexagonal\"", "\"cubic\""), "lattice",
                "case.lattice", "cubic", "needs square or hexagonal");
    check_error(folder, replace_once(good_case, "symmetry = \"none\"", "symmetry = \"half\""),
                "symmetry", "case.symmetry", "half", "need case.dimension = \"3d\"");
  }
  SECTION("angles") {
    check_error(folder, replace_once(good_case, "\"0 deg\"", "\"30 deg\""), "angle",
                "projectile.angle", "30 deg", "must be 0 deg in an axisymmetric case");
    const std::string three_d = replace_once(replace_once(good_case, "\"axisymmetric\"", "\"3d\""),
                                             "\"hexagonal\"", "\"cubic\"");
    check_error(folder, replace_once(three_d, "\"0 deg\"", "\"90 deg\""), "angle",
                "projectile.angle", "90 deg", "must be in [0 deg, 90 deg)");
    check_error(folder, replace_once(three_d, "\"0 deg\"", "\"-5 deg\""), "angle",
                "projectile.angle", "-5 deg", "must be in [0 deg, 90 deg)");
    const std::string quarter = replace_once(three_d, "\"none\"", "\"quarter\"");
    check_error(folder, replace_once(quarter, "\"0 deg\"", "\"10 deg\""), "angle",
                "projectile.angle", "10 deg", "breaks the symmetry");
  }
  SECTION("numbers out of range, and of the wrong type") {
    check_error(folder, replace_once(good_case, "= 1.5\n", "= 3.0\n"), "smoothing_length_factor",
                "case.smoothing_length_factor", "3.0", "must be in [1.0, 2.5]");
    check_error(folder, replace_once(good_case, "cfl = 0.25", "cfl = 0"), "cfl", "solver.cfl", "0",
                "must be in (0, 1]");
    check_error(folder, replace_once(good_case, "cfl = 0.25", "cfl = 1.1"), "cfl", "solver.cfl",
                "1.1", "must be in (0, 1]");  // as written, not 1.1000000000000001
    check_error(folder, replace_once(good_case, "cfl = 0.25", "cfl = \"fast\""), "cfl",
                "solver.cfl", "fast", "expected a number");
    check_error(folder, replace_once(good_case, "vtk = false", "vtk = \"yes\""), "vtk",
                "output.vtk", "yes", "expected true or false");
    check_error(folder, replace_once(good_case, "thickness = 3", "thickness = 1"), "min_particles",
                "case.min_particles_through_thickness", "1", "must be in [2, 100]");
    check_error(folder, replace_once(good_case, "thickness = 3", "thickness = 2.5"),
                "min_particles", "case.min_particles_through_thickness", "2.5",
                "expected an integer");
  }
  SECTION("an empty name") {
    check_error(folder, replace_once(good_case, "\"test-shield\"", "\" \""), "name = \" \"",
                "case.name", " ", "must not be empty");
  }
  SECTION("missing sections") {
    const std::string no_case = good_case.substr(good_case.find("[projectile]"));
    const std::string message = error_of(folder, no_case);
    CHECK_THAT(message, Catch::Matchers::Contains("key 'case': missing required table [case]"));
    const std::string no_layers = good_case.substr(0, good_case.find("[[layer]]"));
    CHECK_THAT(
        error_of(folder, no_layers),
        Catch::Matchers::Contains("key 'layer': missing required array of tables [[layer]]"));
    CHECK_THAT(error_of(folder, "solver = 3\n" + minimal_case),
               Catch::Matchers::Contains("key 'solver' = '3': expected a table [solver]"));
  }
  SECTION("TOML syntax error") {
    const std::string text = replace_once(good_case, "cfl = 0.25", "cfl = = 0.25");
    const std::string message = error_of(folder, text);
    CHECK_THAT(message, Catch::Matchers::StartsWith((folder.root() / "cases/bad.toml").string() +
                                                    ":" + std::to_string(line_of(text, "cfl = =")) +
                                                    ": TOML syntax error"));
  }
}

TEST_CASE("a missing case file is an InputError naming it", "[unit]") {
  const TestFolder folder;
  CHECK_THROWS_WITH(read_case(folder.root() / "nope.toml", {}, folder.materials()),
                    Catch::Matchers::Contains("nope.toml: cannot read: no such file"));
  CHECK_THROWS_AS(read_case(folder.root(), {}, folder.materials()), InputError);
}

TEST_CASE("the materials folder: environment, beside the case, then the source tree", "[unit]") {
  const TestFolder folder;
  const fs::path file = folder.write("cases/good.toml", good_case);
  {
    const MaterialsEnvironment environment(folder.root() / "elsewhere");
    CHECK(sphield::core::find_materials_dir(file) == folder.root() / "elsewhere");
  }
  const MaterialsEnvironment environment("");  // empty counts as unset
  CHECK(sphield::core::find_materials_dir(file) == folder.materials());
  CHECK(read_case(file).materials_dir == folder.materials());
  const fs::path lone = folder.write("deep/er/case.toml", good_case);
  CHECK(sphield::core::find_materials_dir(lone) == fs::path(SPHIELD_SOURCE_DIR) / "materials");
}

TEST_CASE("case_keys() lists every key the reader accepts, once", "[unit]") {
  const auto& keys = sphield::core::case_keys();
  std::set<std::string> declared;
  for (const auto& key : keys) {
    INFO(key.path);
    CHECK(declared.insert(key.path).second);
    CHECK_FALSE(key.description.empty());
    CHECK_FALSE(key.type.empty());
    CHECK((key.type == "quantity") == (key.kind != sphield::core::QuantityKind::dimensionless));
  }
  // The good cases (sphere, cylinder, mesh) read fine and together use every declared key;
  // any other key is rejected (the unknown-key tests above).
  const TestFolder folder;
  folder.write("cases/cube.off", "OFF\n0 0 0\n");
  const std::vector<std::string> texts{
      good_case,
      replace_once(replace_once(good_case, "\"axisymmetric\"", "\"planar\""),
                   "force_correction = true", "force_correction = true\nhourglass_stiffness = 1.5"),
      replace_once(minimal_case, "diameter = \"3 mm\"",
                   "shape = \"cylinder\"\ndiameter = \"3 mm\"\nlength = \"6 mm\""),
      replace_once(minimal_case, "diameter = \"3 mm\"",
                   "shape = \"mesh\"\nfile = \"cube.off\"\nscale = \"2 mm\""),
  };
  std::set<std::string> used;
  for (const auto& text : texts) {
    CHECK_NOTHROW(read_case_text(text, folder.root() / "cases/k.toml", {}, folder.materials()));
    collect_keys(toml::parse(text), "", used);
  }
  CHECK(used == declared);
}

TEST_CASE("declared defaults parse for their kind and lie in their range", "[unit]") {
  const TestFolder folder;
  for (const auto& key : sphield::core::case_keys()) {
    if (key.default_value.empty() || key.type == "table" || key.type == "string") continue;
    if (key.path == "projectile.standoff") continue;  // a rule: one spacing (tested above)
    if (key.path == "projectile.scale") continue;     // mesh only (the mesh test sets it)
    INFO(key.path << " = " << key.default_value);
    // Setting the default explicitly reads the same as leaving the key out.
    std::string value = key.default_value;
    if (key.type == "quantity") value = "\"" + value + "\"";
    std::string path = key.path;
    if (path.rfind("layer[].", 0) == 0) path = "layer.1." + path.substr(8);
    CHECK_NOTHROW(read_case_text(minimal_case, folder.root() / "cases/d.toml", {path + "=" + value},
                                 folder.materials()));
  }
}

TEST_CASE("TableReader on its own: types, ranges and unknown keys", "[unit]") {
  using Catch::Matchers::Contains;
  using sphield::core::TableReader;
  const toml::table table = sphield::core::parse_toml_text(
      "density = \"2.7 g/cm^3\"\ncount = 3\nratio = 0.5\nflag = true\nmodel = \"hydro\"\n"
      "source = \"a book\"\nextra = 1\n[eos]\nc0 = \"5.24 km/s\"\n",
      "mat.toml");
  TableReader r(table, "mat.toml", "material");
  CHECK(r.quantity("density", sphield::core::QuantityKind::density) == 2700.0);
  CHECK(r.integer("count") == 3);
  CHECK(r.number("ratio") == 0.5);
  CHECK(r.number("count") == 3.0);
  CHECK(r.quantity("ratio", sphield::core::QuantityKind::dimensionless) == 0.5);
  CHECK(r.boolean("flag"));
  CHECK(r.choice("model", {"hydro", "elastic_plastic"}) == "hydro");
  CHECK(r.string("absent", "fallback") == "fallback");
  CHECK(r.quantity("absent_q", sphield::core::QuantityKind::length, 2.0) == 2.0);
  CHECK(r.table("eos") != nullptr);
  CHECK(r.table("no_such_table") == nullptr);
  CHECK(r.table_array("no_such_array").empty());
  r.allow("source");
  CHECK(r.has("extra"));
  CHECK_THROWS_WITH(r.finish(), Contains("mat.toml:7: key 'material.extra' = '1': unknown key"));
  r.allow("extra");
  CHECK_NOTHROW(r.finish());
  CHECK_THROWS_WITH(r.require_positive("ratio", -0.5),
                    Contains("mat.toml:3: key 'material.ratio' = '0.5': must be > 0"));
  CHECK_THROWS_WITH(r.require_non_negative("ratio", -1.0), Contains("must be >= 0"));
  CHECK_THROWS_WITH(r.require_range("ratio", 0.5, 1.0, 2.0), Contains("must be in [1, 2]"));
  CHECK_NOTHROW(r.require_range("ratio", 0.5, 0.0, 1.0));
  CHECK_THROWS_WITH(r.choice("model", {"metal_damage"}), Contains("must be one of metal_damage"));
  CHECK_THROWS_WITH(r.integer("missing"),
                    Contains("mat.toml:1: key 'material.missing': missing required key"));
  CHECK(r.path_of("eos") == "material.eos");
}

TEST_CASE("input_error_text drops what it is not given", "[unit]") {
  using sphield::core::input_error_text;
  CHECK(input_error_text("case.toml", 12, "layer[2].thickness", "-1 mm", "must be > 0") ==
        "case.toml:12: key 'layer[2].thickness' = '-1 mm': must be > 0");
  CHECK(input_error_text("case.toml", 0, "case.name", "", "missing required key") ==
        "case.toml: key 'case.name': missing required key");
  CHECK(input_error_text("case.toml", 3, "", "", "TOML syntax error: x") ==
        "case.toml:3: TOML syntax error: x");
  CHECK(input_error_text("", 0, "", "", "bad") == "bad");
}

TEST_CASE("dimension and option names round-trip", "[unit]") {
  using namespace sphield::core;
  for (const auto d : {Dimension::planar, Dimension::axisymmetric, Dimension::three_d}) {
    CHECK(dimension_from_string(to_string(d)) == d);
  }
  CHECK(to_string(Dimension::three_d) == "3d");
  CHECK(spatial_dimension(Dimension::planar) == 2);
  CHECK(spatial_dimension(Dimension::axisymmetric) == 2);
  CHECK(spatial_dimension(Dimension::three_d) == 3);
  CHECK_THROWS_AS(dimension_from_string("3D"), std::invalid_argument);
  CHECK(to_string(Lattice::close_packed) == "close_packed");
  CHECK(to_string(ProjectileShape::cylinder) == "cylinder");
  CHECK(to_string(Symmetry::quarter) == "quarter");
  CHECK(to_string(KernelKind::wendland_c2) == "wendland_c2");
}

TEST_CASE("ParticleSet resizes its base fields and checks every field's length", "[unit]") {
  sphield::core::ParticleSet set;
  set.resize(5);
  CHECK(set.size() == 5);
  CHECK(set.position.size() == 5);
  CHECK(set.body.size() == 5);
  CHECK(set.position[4] == sphield::core::Vec3d{0.0, 0.0, 0.0});
  CHECK_NOTHROW(set.check_consistent());
  set.scalars["volume_damage"] = std::vector<double>(5, 0.0);
  set.tensors["deviatoric_stress"].resize(5);
  CHECK_NOTHROW(set.check_consistent());
  set.scalars["temperature"] = std::vector<double>(4, 293.0);
  CHECK_THROWS_WITH(set.check_consistent(), Catch::Matchers::Contains("'temperature' has 4"));
  set.scalars["temperature"].push_back(293.0);
  set.tensors["deviatoric_stress"].pop_back();
  CHECK_THROWS_AS(set.check_consistent(), std::logic_error);
  set.tensors["deviatoric_stress"].resize(5);
  set.pressure.pop_back();
  CHECK_THROWS_WITH(set.check_consistent(), Catch::Matchers::Contains("'pressure'"));
}

TEST_CASE("the shipped cases read and keep their geometry", "[unit]") {
  const TestFolder folder;  // stand-in material files: these tests check geometry, not materials
  const fs::path cases = fs::path(SPHIELD_SOURCE_DIR) / "cases";
  const Case seed = read_case(cases / "seed-al-cfrp-al.toml", {}, folder.materials());
  REQUIRE(seed.layers.size() == 3);
  CHECK(seed.layers[0].material == "Al7075-T6");
  CHECK(close(seed.layers[0].thickness_m, 2.5e-3));
  CHECK(seed.layers[1].material == "CFRP-AS4-3501-6");
  CHECK(close(seed.layers[1].thickness_m, 10e-3));
  CHECK(seed.layers[2].material == "Al7075-T6");
  CHECK(close(seed.layers[2].thickness_m, 5e-3));
  CHECK(close(seed.layers[2].front_m - seed.layers[0].rear_m(), 120e-3));
  CHECK(seed.projectile.material == "Al1100-O");
  CHECK(close(seed.projectile.diameter_m, 15e-3));
  CHECK(close(seed.projectile.velocity_m_s, 1500.0));
  CHECK(seed.projectile.angle_rad == 0.0);
  CHECK(seed.dimension == Dimension::axisymmetric);
  for (const std::string dimension : {"planar", "3d"}) {
    // In full 3-D at its 0.25 mm spacing the seed has 1.8e7 particles: past the default limit.
    const Case other = read_case(cases / "seed-al-cfrp-al.toml",
                                 {"case.dimension=" + dimension, "case.max_particles=20000000"},
                                 folder.materials());
    CHECK(to_string(other.dimension) == dimension);
  }
  // The 3-D variant the case file's comment suggests.
  const Case quarter = read_case(
      cases / "seed-al-cfrp-al.toml",
      {"case.dimension=3d", "case.symmetry=quarter", "case.spacing=\"1 mm\""}, folder.materials());
  CHECK(quarter.lattice == sphield::core::Lattice::cubic);
  CHECK(quarter.symmetry == sphield::core::Symmetry::quarter);

  const Case whipple = read_case(cases / "whipple-c93.toml", {}, folder.materials());
  REQUIRE(whipple.layers.size() == 2);
  CHECK(whipple.layers[0].material == "Al6061-T6");
  CHECK(close(whipple.layers[0].thickness_m, 1.27e-3));
  CHECK(whipple.layers[1].material == "Al2219-T87");
  CHECK(close(whipple.layers[1].thickness_m, 3.2e-3));
  CHECK(close(whipple.layers[1].gap_m, 102e-3));
  CHECK(whipple.projectile.material == "Al2017-T4");
  CHECK(read_case(cases / "whipple-c93.toml",
                  {"case.dimension=3d", "projectile.angle=\"45 deg\"", "case.spacing=\"0.3 mm\""},
                  folder.materials())
            .dimension == Dimension::three_d);
}

TEST_CASE("hostile TOML: nesting and size are capped before toml++ parses", "[unit]") {
  using sphield::core::check_toml_limits;
  using sphield::core::max_toml_bytes;
  using sphield::core::max_toml_depth;
  const TestFolder folder;
  const auto repeat = [](const std::string& piece, int n) {
    std::string text;
    for (int i = 0; i < n; ++i) text += piece;
    return text;
  };
  SECTION("a header 31,000 tables deep (toml++ overflowed the stack) is refused with its line") {
    const std::string text = minimal_case + "\n[a" + repeat(".a", 31000) + "]\nx = 1\n";
    const std::string message = error_of(folder, text);
    CHECK_THAT(message, Catch::Matchers::StartsWith((folder.root() / "cases/bad.toml").string() +
                                                    ":" + std::to_string(line_of(text, "[a.a")) +
                                                    ": TOML nested deeper than 64"));
  }
  SECTION("dotted keys, arrays and inline tables count") {
    CHECK_THAT(error_of(folder, "a" + repeat(".a", 31000) + " = 1\n" + minimal_case),
               Catch::Matchers::Contains("bad.toml:1: TOML nested deeper than 64"));
    CHECK_THAT(error_of(folder, "x = " + repeat("[", 200) + repeat("]", 200) + "\n" + minimal_case),
               Catch::Matchers::Contains("TOML nested deeper than 64"));
    CHECK_THAT(error_of(folder, "x = " + repeat("{a = ", 100) + "1" + repeat("}", 100) + "\n" +
                                    minimal_case),
               Catch::Matchers::Contains("TOML nested deeper than 64"));
  }
  SECTION("the limit is 64 levels, counted across header, key and value") {
    const std::string header = "[" + repeat("a.", 29) + "a]\n";  // 30
    CHECK_NOTHROW(check_toml_limits(
        header + repeat("b.", 29) + "b = " + repeat("[", 4) + repeat("]", 4) + "\n",
        "t.toml"));  // 30 + 30 + 4 = 64
    CHECK_THROWS_AS(
        check_toml_limits(
            header + repeat("b.", 29) + "b = " + repeat("[", 5) + repeat("]", 5) + "\n", "t.toml"),
        InputError);
    CHECK_NOTHROW(check_toml_limits(repeat("a.", max_toml_depth - 1) + "a = 1\n", "t.toml"));
    CHECK_THROWS_AS(check_toml_limits(repeat("a.", max_toml_depth) + "a = 1\n", "t.toml"),
                    InputError);
  }
  SECTION("strings, quoted keys, comments, numbers and [[layer]] headers are not nesting") {
    CHECK_NOTHROW(check_toml_limits("x = \"" + repeat("[{a.", 500) + "\"\n", "t.toml"));
    CHECK_NOTHROW(check_toml_limits("x = '" + repeat("[{a.", 500) + "'\n", "t.toml"));
    CHECK_NOTHROW(
        check_toml_limits("x = \"\"\"\n" + repeat("[{\"a.\n", 500) + "\"\"\"\n", "t.toml"));
    CHECK_NOTHROW(check_toml_limits("x = '''\n" + repeat("[{a.\n", 500) + "'''\n", "t.toml"));
    CHECK_NOTHROW(check_toml_limits("\"" + repeat("a.", 500) + "\" = 1\n", "t.toml"));
    CHECK_NOTHROW(check_toml_limits("# " + repeat("[a.", 500) + "\nx = 1\n", "t.toml"));
    CHECK_NOTHROW(check_toml_limits("x = [" + repeat("1.5, ", 500) + "]\n", "t.toml"));
    CHECK_NOTHROW(check_toml_limits(repeat("[[layer]]\nname = \"a\"\n", 500), "t.toml"));
    CHECK_NOTHROW(check_toml_limits("x = \"a\\\"" + repeat("[", 100) + "\"\n", "t.toml"));
    // Many inline tables side by side are not nested.
    CHECK_NOTHROW(check_toml_limits("x = [" + repeat("{a.b = [1]}, ", 500) + "]\n", "t.toml"));
  }
  SECTION("a file over 1 MiB is refused before it is read") {
    const std::string text = minimal_case + "# " + std::string(max_toml_bytes, 'x') + "\n";
    CHECK_THAT(error_of(folder, text), Catch::Matchers::Contains("larger than the TOML limit"));
    CHECK_THROWS_WITH(read_case_text(text, "big.toml", {}, folder.materials()),
                      Catch::Matchers::Contains("big.toml: TOML text of"));
  }
  SECTION("--set values are checked the same way") {
    const fs::path file = folder.write("cases/ok.toml", minimal_case);
    CHECK_THROWS_WITH(
        read_case(file, {"case.name=" + repeat("[", 300) + repeat("]", 300)}, folder.materials()),
        Catch::Matchers::Contains("TOML nested deeper than 64"));
    CHECK_THROWS_WITH(
        read_case(file, {"case.name={" + repeat("a.", 100) + "a = 1}"}, folder.materials()),
        Catch::Matchers::Contains("--set"));
  }
  SECTION("the shipped TOML files are within the limits") {
    for (const char* folder_name : {"cases", "studies/examples", "materials", "bench"}) {
      for (const auto& entry :
           fs::recursive_directory_iterator(fs::path(SPHIELD_SOURCE_DIR) / folder_name)) {
        if (entry.path().extension() != ".toml") continue;
        INFO(entry.path());
        std::ifstream in(entry.path());
        std::stringstream text;
        text << in.rdbuf();
        CHECK_NOTHROW(check_toml_limits(text.str(), entry.path()));
      }
    }
  }
}

TEST_CASE("hostile sizes: the reader refuses them before any layout is made", "[unit]") {
  const TestFolder folder;
  const fs::path file = folder.write("cases/ok.toml", minimal_case);
  const auto read = [&](const std::vector<std::string>& overrides) {
    return read_case(file, overrides, folder.materials());
  };
  SECTION("a 1 m sphere at 2 mm in 3-D: the estimate, the limit and how to raise it") {
    const std::vector<std::string> huge{"case.dimension=3d", "projectile.diameter=\"1 m\"",
                                        "case.spacing=\"2 mm\"", "layer.1.width=\"2 m\""};
    // pi/6 x 500^3 for the sphere, pi/4 x 1000^2 x 1 row for the plate.
    const std::string where = file.string() + ": key 'case.spacing' = '0.002 m'";
    CHECK_THROWS_WITH(read(huge), Catch::Matchers::Contains(where) &&
                                      Catch::Matchers::Contains("about 6.62e+07 particles") &&
                                      Catch::Matchers::Contains("case.max_particles = 10000000") &&
                                      Catch::Matchers::Contains("--set case.max_particles=N"));
    std::vector<std::string> raised = huge;
    raised.emplace_back("case.max_particles=100000000");
    CHECK(read(raised).max_particles == 100000000);
    check_error(folder, replace_once(good_case, "max_particles = 5000000", "max_particles = 0"),
                "max_particles", "case.max_particles", "0", "must be in [1, 1000000000]");
  }
  SECTION("spacing = \"1e-300 mm\" is refused, not one particle row") {
    CHECK_THROWS_WITH(read({"case.spacing=\"1e-300 mm\""}),
                      Catch::Matchers::Contains("more than 1e18 particles"));
  }
  SECTION("a layer narrower than two spacings, a projectile wider than a layer") {
    CHECK_THROWS_WITH(read({"layer.1.width=\"1.5 mm\"", "projectile.diameter=\"1 mm\""}),
                      Catch::Matchers::Contains("key 'layer[1].width' = '0.0015 m'") &&
                          Catch::Matchers::Contains("1.5 particle spacings in radius"));
    CHECK_NOTHROW(read({"layer.1.width=\"1.5 mm\"", "projectile.diameter=\"1 mm\"",
                        "case.dimension=planar"}));  // 3 spacings wide
    CHECK_THROWS_WITH(read({"layer.1.width=\"2.5 mm\""}),
                      Catch::Matchers::Contains("key 'layer[1].width' = '0.0025 m'") &&
                          Catch::Matchers::Contains("narrower than the projectile (0.003 m"));
  }
}
