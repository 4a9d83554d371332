// HDF5 particle files (round trip field by field, errors, value validation, optional root text,
// atomic writes under a write failure), the VTU/PVD writers, and the sphield-layout binary end
// to end on the shipped cases.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/case.hpp"
#include "core/input_error.hpp"
#include "core/particle_file.hpp"
#include "geometry/layout.hpp"
#include "geometry/vtu_writer.hpp"

namespace geo = sphield::geometry;
namespace core = sphield::core;
using Catch::Matchers::Contains;

namespace {

constexpr double mm = 1e-3;

/// A fresh folder under the temporary directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("sphield-test-particle-file-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const {
    return path_ / name;
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A small layout of the given dimension with snapshot-like extra fields.
core::ParticleSet sample_set(core::Dimension d, const std::filesystem::path& materials) {
  std::ofstream(materials / "TestAl.toml") << "[material]\ndensity = \"2700 kg/m^3\"\n";
  std::ofstream(materials / "TestCu.toml") << "[material]\ndensity = \"8960 kg/m^3\"\n";
  core::Case c;
  c.source = "sample.toml";
  c.dimension = d;
  c.spacing_m = d == core::Dimension::three_d ? 0.25 * mm : 0.1 * mm;
  c.lattice =
      d == core::Dimension::three_d ? core::Lattice::close_packed : core::Lattice::hexagonal;
  c.materials_dir = materials;
  c.resolved_toml = "[case]\nname = \"sample – ünïcode\"\nspacing = \"0.5 mm\"\n";
  c.projectile.material = "TestAl";
  c.projectile.shape = core::ProjectileShape::sphere;
  c.projectile.diameter_m = 2 * mm;
  c.projectile.velocity_m_s = 5000;
  c.projectile.standoff_m = 0.5 * mm;
  c.layers = {{.name = "bumper", .material = "TestCu", .thickness_m = 1 * mm, .width_m = 6 * mm},
              {.name = "rear_wall",
               .material = "TestAl",
               .thickness_m = 2 * mm,
               .gap_m = 3 * mm,
               .width_m = 6 * mm,
               .front_m = 4 * mm}};
  if (d == core::Dimension::planar) c.projectile.angle_rad = 0.3;
  auto p = geo::generate_layout(c);
  p.time_s = 1.25e-6;
  const std::size_t n = p.size();
  auto& damage = p.scalars["volume_damage"];
  auto& temperature = p.scalars["temperature"];
  auto& stress = p.tensors["deviatoric_stress"];
  for (std::size_t i = 0; i < n; ++i) {
    damage.push_back(static_cast<double>(i % 7) / 7.0);
    temperature.push_back(293.0 + 1e-3 * static_cast<double>(i));
    stress.push_back({1.0 * i, 2.0, 3.0, -4.0 * i, 5.5, 6.25e9});
    p.pressure[i] = 1e5 * static_cast<double>(i % 13);
  }
  return p;
}

void check_equal(const core::ParticleSet& a, const core::ParticleSet& b) {
  CHECK(a.dimension == b.dimension);
  CHECK(a.time_s == b.time_s);
  CHECK(a.spacing_m == b.spacing_m);
  CHECK(a.case_toml == b.case_toml);
  CHECK(a.body_names == b.body_names);
  CHECK(a.material_names == b.material_names);
  REQUIRE(a.size() == b.size());
  // Bit-for-bit: the files store IEEE doubles and int32 exactly.
  CHECK(a.position == b.position);
  CHECK(a.velocity == b.velocity);
  CHECK(a.mass == b.mass);
  CHECK(a.volume == b.volume);
  CHECK(a.smoothing_length == b.smoothing_length);
  CHECK(a.density == b.density);
  CHECK(a.pressure == b.pressure);
  CHECK(a.material == b.material);
  CHECK(a.body == b.body);
  CHECK(a.scalars == b.scalars);
  CHECK(a.tensors == b.tensors);
}

/// Replaces the first occurrence of `from` (same length as `to`) in a binary file.
void patch_bytes(const std::filesystem::path& file, const std::string& from,
                 const std::string& to) {
  std::string bytes = read_text(file);
  const auto at = bytes.find(from);
  REQUIRE(at != std::string::npos);
  bytes.replace(at, from.size(), to);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

struct RunResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

/// Runs a program with an argument vector (no shell), capturing its output.
RunResult run_program(const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  RunResult r;
  int status = 0;
  if (pid > 0 && waitpid(pid, &status, 0) == pid && WIFEXITED(status))
    r.status = WEXITSTATUS(status);
  r.output = read_text(log);
  return r;
}

std::string layout_binary() { return std::string(SPHIELD_BINARY_DIR) + "/bin/sphield-layout"; }
std::string shipped_case(const char* name) {
  return std::string(SPHIELD_SOURCE_DIR) + "/cases/" + name;
}

}  // namespace

TEST_CASE("particle files round trip field by field in every dimension", "[unit][particle_file]") {
  const auto d =
      GENERATE(core::Dimension::planar, core::Dimension::axisymmetric, core::Dimension::three_d);
  INFO("dimension " << core::to_string(d));
  TempDir tmp;
  const auto p = sample_set(d, tmp.path());
  REQUIRE(p.size() > 1024);  // large enough for the chunked, compressed datasets
  const auto file = tmp / "layout.h5";
  core::write_particle_file(file, p);
  CHECK_FALSE(std::filesystem::exists(tmp / "layout.h5.tmp"));
  check_equal(core::read_particle_file(file), p);

  // Uncompressed files read back the same.
  core::write_particle_file(tmp / "raw.h5", p,
                            core::ParticleFileOptions{0, core::particle_schema_version, {}});
  check_equal(core::read_particle_file(tmp / "raw.h5"), p);
}

TEST_CASE("an empty particle set round trips", "[unit][particle_file]") {
  TempDir tmp;
  core::ParticleSet p;
  p.dimension = core::Dimension::axisymmetric;
  core::write_particle_file(tmp / "empty.h5", p);
  const auto q = core::read_particle_file(tmp / "empty.h5");
  CHECK(q.size() == 0);
  CHECK(q.dimension == core::Dimension::axisymmetric);
  CHECK(q.body_names.empty());
}

TEST_CASE("unreadable particle files give one-line InputErrors naming the file",
          "[unit][particle_file]") {
  TempDir tmp;
  const auto p = sample_set(core::Dimension::axisymmetric, tmp.path());
  auto one_line = [](const std::string& s) { return s.find('\n') == std::string::npos; };

  SECTION("missing file") {
    try {
      (void)core::read_particle_file(tmp / "absent.h5");
      FAIL("no exception");
    } catch (const core::InputError& e) {
      CHECK_THAT(e.what(), Contains("absent.h5") && Contains("no such"));
      CHECK(one_line(e.what()));
    }
  }
  SECTION("not an HDF5 file") {
    std::ofstream(tmp / "text.h5") << "position,velocity\n1,2\n";
    CHECK_THROWS_WITH(core::read_particle_file(tmp / "text.h5"),
                      Contains("text.h5") && Contains("not an HDF5 file"));
  }
  SECTION("truncated file") {
    core::write_particle_file(tmp / "cut.h5", p);
    std::filesystem::resize_file(tmp / "cut.h5", std::filesystem::file_size(tmp / "cut.h5") / 2);
    try {
      (void)core::read_particle_file(tmp / "cut.h5");
      FAIL("no exception");
    } catch (const core::InputError& e) {
      CHECK_THAT(e.what(), Contains("cut.h5"));
      CHECK(one_line(e.what()));
    }
  }
  SECTION("missing dataset") {
    core::write_particle_file(tmp / "nopressure.h5", p);
    // Rename the link (same length, same sort order among its siblings).
    patch_bytes(tmp / "nopressure.h5", std::string("pressure\0", 9), std::string("pressurX\0", 9));
    CHECK_THROWS_WITH(core::read_particle_file(tmp / "nopressure.h5"),
                      Contains("nopressure.h5") && Contains("missing dataset /particles/pressure"));
  }
  SECTION("schema version mismatch") {
    core::write_particle_file(tmp / "future.h5", p,
                              core::ParticleFileOptions{1, core::particle_schema_version + 1, {}});
    CHECK_THROWS_WITH(core::read_particle_file(tmp / "future.h5"),
                      Contains("future.h5") && Contains("schema_version"));
  }
}

TEST_CASE("VTU files carry every field; PVD collections list the series", "[unit][particle_file]") {
  TempDir tmp;
  const auto p = sample_set(core::Dimension::three_d, tmp.path());
  geo::write_vtu(tmp / "layout.vtu", p);
  const std::string vtu = read_text(tmp / "layout.vtu");
  CHECK(vtu.rfind("<VTKFile", 0) == 0);
  CHECK_THAT(vtu, Contains("type=\"UnstructuredGrid\"") && Contains("vtkZLibDataCompressor") &&
                      Contains("format=\"appended\""));
  for (const char* field :
       {"velocity", "mass", "volume", "smoothing_length", "density", "pressure", "material", "body",
        "volume_damage", "temperature", "deviatoric_stress", "TimeValue", "body_names"}) {
    INFO(field);
    CHECK_THAT(vtu, Contains(std::string("Name=\"") + field + "\""));
  }
  CHECK_THAT(vtu, Contains("Name=\"deviatoric_stress\" NumberOfComponents=\"6\""));
  CHECK_THAT(vtu, Contains("Name=\"velocity\" NumberOfComponents=\"3\""));
  CHECK_THAT(vtu, Contains("NumberOfPoints=\"" + std::to_string(p.size()) + "\""));

  geo::write_pvd(tmp / "particles.pvd", {{0.0, "vtk/000000.vtu"}, {1.5e-6, "vtk/000001.vtu"}});
  const std::string pvd = read_text(tmp / "particles.pvd");
  CHECK_THAT(pvd, Contains("type=\"Collection\"") && Contains("timestep=\"1.5e-06\"") &&
                      Contains("file=\"vtk/000001.vtu\""));
}

TEST_CASE("sphield-layout writes the shipped cases in all three dimensions", "[unit][cli]") {
  REQUIRE(std::filesystem::exists(layout_binary()));
  struct Run {
    const char* case_file;
    std::vector<std::string> overrides;
  };
  const std::vector<Run> runs{
      {"seed-al-cfrp-al.toml", {}},
      {"seed-al-cfrp-al.toml", {"case.dimension=planar"}},
      {"seed-al-cfrp-al.toml", {"case.dimension=3d", "case.symmetry=quarter", "case.spacing=1 mm"}},
      {"whipple-c93.toml", {}},
      {"whipple-c93.toml", {"case.dimension=planar"}},
      {"whipple-c93.toml", {"case.dimension=3d", "case.symmetry=quarter", "case.spacing=0.5 mm"}},
  };
  TempDir tmp;
  for (const auto& run : runs) {
    std::vector<std::string> args{
        layout_binary(), shipped_case(run.case_file),  "-o", (tmp / "layout.h5").string(),
        "--vtk",         (tmp / "layout.vtu").string()};
    std::string label = run.case_file;
    for (const auto& o : run.overrides) {
      args.push_back("--set");
      args.push_back(o);
      label += " --set " + o;
    }
    INFO(label);
    const auto result = run_program(args, tmp / "log.txt");
    INFO(result.output);
    REQUIRE(result.status == 0);
    CHECK_THAT(result.output, Contains("projectile") && Contains("rear_wall"));

    // The file holds exactly what the library generates in-process for the same case.
    const auto c = core::read_case(shipped_case(run.case_file), run.overrides);
    geo::LayoutReport report;
    const auto expected = geo::generate_layout(c, &report);
    const auto p = core::read_particle_file(tmp / "layout.h5");
    check_equal(p, expected);
    CHECK(p.dimension == c.dimension);
    CHECK(p.body_names.front() == "projectile");
    CHECK(p.body_names.back() == "rear_wall");
    CHECK(p.body_names.size() == c.layers.size() + 1);
    CHECK(p.case_toml == c.resolved_toml);
    CHECK_FALSE(p.case_toml.empty());
    // Masses: rho x exact volume per body; the projectile moves at the case's speed along +y/+z.
    for (std::size_t b = 0; b < report.bodies.size(); ++b) {
      double mass = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.body[i] == static_cast<int>(b)) mass += p.mass[i];
      }
      CHECK(
          mass ==
          Approx(report.bodies[b].density_kg_m3 * report.bodies[b].exact_volume_m3).epsilon(0.01));
    }
    const std::size_t axis = c.dimension == core::Dimension::three_d ? 2 : 1;
    CHECK(p.velocity.front()[axis] == Approx(c.projectile.velocity_m_s));
    CHECK(std::filesystem::file_size(tmp / "layout.vtu") > 1000);
  }
}

TEST_CASE("sphield-layout: bad input is one line 'error: ...' with exit status 2", "[unit][cli]") {
  REQUIRE(std::filesystem::exists(layout_binary()));
  TempDir tmp;
  const auto out = (tmp / "layout.h5").string();
  auto one_error_line = [](const std::string& s) {
    return s.rfind("error: ", 0) == 0 && s.find('\n') == s.size() - 1;
  };
  SECTION("missing case file") {
    const auto r =
        run_program({layout_binary(), (tmp / "absent.toml").string(), "-o", out}, tmp / "log.txt");
    CHECK(r.status == 2);
    CHECK(one_error_line(r.output));
    CHECK_THAT(r.output, Contains("absent.toml"));
  }
  SECTION("a layer too thin for the spacing") {
    const auto r = run_program({layout_binary(), shipped_case("whipple-c93.toml"), "-o", out,
                                "--set", "layer.1.thickness=0.1 mm"},
                               tmp / "log.txt");
    CHECK(r.status == 2);
    CHECK(one_error_line(r.output));
    CHECK_THAT(r.output, Contains("layer[1].thickness") && Contains("bumper"));
    CHECK_FALSE(std::filesystem::exists(out));
  }
  SECTION("missing -o") {
    const auto r =
        run_program({layout_binary(), shipped_case("whipple-c93.toml")}, tmp / "log.txt");
    CHECK(r.status == 2);
    CHECK(one_error_line(r.output));
  }
  SECTION("--help and --version") {
    auto r = run_program({layout_binary(), "--help"}, tmp / "log.txt");
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Contains("--vtk") && Contains("--set"));
    r = run_program({layout_binary(), "--version"}, tmp / "log.txt");
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Contains("sphield-layout"));
  }
}

TEST_CASE("sphield-layout with a shipped mesh projectile (3-D half model, axisymmetric)",
          "[unit][cli]") {
  REQUIRE(std::filesystem::exists(layout_binary()));
  // A case outside the source tree finds the materials through $SPHIELD_MATERIALS.
  setenv("SPHIELD_MATERIALS", SPHIELD_SOURCE_DIR "/materials", 0);
  TempDir tmp;
  const auto mesh = std::filesystem::path(SPHIELD_SOURCE_DIR) / "geometry/meshes/icosphere.off";
  std::ofstream(tmp / "mesh.toml") << "[case]\nname = \"icosphere\"\ndimension = \"3d\"\n"
                                      "spacing = \"0.25 mm\"\nend_time = \"1 us\"\n"
                                      "symmetry = \"half\"\n\n"
                                      "[projectile]\nmaterial = \"Al2017-T4\"\nshape = \"mesh\"\n"
                                   << "file = \"" << mesh.string() << "\"\n"
                                   << "scale = \"3 mm\"\nvelocity = \"6.5 km/s\"\n"
                                      "standoff = \"0.5 mm\"\n\n"
                                      "[[layer]]\nname = \"bumper\"\nmaterial = \"Al6061-T6\"\n"
                                      "thickness = \"1 mm\"\nwidth = \"10 mm\"\n";
  const std::vector<std::vector<std::string>> variants{
      {}, {"case.dimension=axisymmetric", "case.symmetry=none"}};
  for (const auto& overrides : variants) {
    std::vector<std::string> args{layout_binary(), (tmp / "mesh.toml").string(), "-o",
                                  (tmp / "mesh.h5").string()};
    for (const auto& o : overrides) {
      args.push_back("--set");
      args.push_back(o);
    }
    const auto result = run_program(args, tmp / "log.txt");
    INFO(result.output);
    REQUIRE(result.status == 0);
    const auto p = core::read_particle_file(tmp / "mesh.h5");
    const auto c = core::read_case(tmp / "mesh.toml", overrides);
    geo::LayoutReport report;
    check_equal(p, geo::generate_layout(c, &report));
    // The icosphere's volume (polyhedron, half model; revolved section) times rho.
    const double scale3 = 27e-9;
    const double exact = c.dimension == core::Dimension::three_d ? 0.5190926021368799 * scale3 / 2
                                                                 : 0.5235987755982988 * scale3;
    double mass = 0;
    for (std::size_t i = 0; i < p.size(); ++i) mass += p.body[i] == 0 ? p.mass[i] : 0.0;
    CHECK(mass == Approx(report.bodies[0].density_kg_m3 * exact).epsilon(0.015));
    CHECK(report.bodies[0].volume_correction == Approx(1.0).epsilon(0.03));
  }
}

TEST_CASE("reading validates every value: the file, the dataset and the first bad index",
          "[unit][particle_file]") {
  TempDir tmp;
  const auto good = sample_set(core::Dimension::axisymmetric, tmp.path());
  const double nan = std::nan("");
  struct Damage {
    const char* what;
    std::function<void(core::ParticleSet&)> apply;
    const char* expected;
  };
  const std::vector<Damage> damages = {
      {"NaN mass", [&](core::ParticleSet& p) { p.mass[17] = nan; }, "/particles/mass[17]"},
      {"negative mass", [](core::ParticleSet& p) { p.mass[5] = -1e-9; }, "/particles/mass[5]"},
      {"zero volume", [](core::ParticleSet& p) { p.volume[2] = 0; }, "/particles/volume[2]"},
      {"zero density", [](core::ParticleSet& p) { p.density[3] = 0; }, "/particles/density[3]"},
      {"negative h", [](core::ParticleSet& p) { p.smoothing_length[4] = -1; },
       "/particles/smoothing_length[4]"},
      {"NaN position", [&](core::ParticleSet& p) { p.position[9][1] = nan; },
       "/particles/position[9][1]"},
      {"infinite velocity", [](core::ParticleSet& p) { p.velocity[1][0] = INFINITY; },
       "/particles/velocity[1][0]"},
      {"NaN pressure", [&](core::ParticleSet& p) { p.pressure[6] = nan; },
       "/particles/pressure[6]"},
      {"NaN damage", [&](core::ParticleSet& p) { p.scalars["volume_damage"][8] = nan; },
       "/particles/volume_damage[8]"},
      {"NaN stress", [&](core::ParticleSet& p) { p.tensors["deviatoric_stress"][7][5] = nan; },
       "/particles/deviatoric_stress[7][5]"},
      {"body id outside body_names", [](core::ParticleSet& p) { p.body[11] = 7; },
       "/particles/body[11]"},
      {"negative material id", [](core::ParticleSet& p) { p.material[12] = -1; },
       "/particles/material[12]"},
      {"NaN time", [&](core::ParticleSet& p) { p.time_s = nan; }, "time_s"},
  };
  for (const auto& d : damages) {
    INFO(d.what);
    auto p = good;
    d.apply(p);
    const auto file = tmp / "bad.h5";
    core::write_particle_file(file, p);  // the writer stores what it is given
    try {
      (void)core::read_particle_file(file);
      FAIL("no exception");
    } catch (const core::InputError& e) {
      const std::string what = e.what();
      CHECK_THAT(what, Contains("bad.h5") && Contains(d.expected));
      CHECK(what.find('\n') == std::string::npos);
    }
  }
}

TEST_CASE("optional root text round trips; files written before it read without it",
          "[unit][particle_file]") {
  TempDir tmp;
  const auto p = sample_set(core::Dimension::planar, tmp.path());
  core::ParticleFileOptions options;
  options.root_text = {{"run_id", "0123456789abcdef"}, {"layout_keys", "a = 1 m\nb = x\n"}};
  core::write_particle_file(tmp / "tagged.h5", p, options);
  std::map<std::string, std::string> text;
  check_equal(core::read_particle_file(tmp / "tagged.h5", &text), p);
  CHECK(text == options.root_text);
  core::write_particle_file(tmp / "plain.h5", p);
  (void)core::read_particle_file(tmp / "plain.h5", &text);
  CHECK(text.empty());
  options.root_text = {{"time_s", "clash"}};
  CHECK_THROWS_AS(core::write_particle_file(tmp / "clash.h5", p, options), std::invalid_argument);
}

TEST_CASE("a failed write keeps the previous file and leaves no temporary file",
          "[unit][particle_file]") {
  // The write fails deterministically: a child process under a file-size limit (EFBIG) writes
  // over an existing, smaller file. Its exit status says what it saw.
  TempDir tmp;
  const auto small = sample_set(core::Dimension::axisymmetric, tmp.path());
  auto large = small;
  for (int k = 0; k < 40; ++k) {  // distinct values: the compressed VTU must grow too
    auto& extra = large.scalars["extra_" + std::to_string(k)];
    for (std::size_t i = 0; i < large.size(); ++i)
      extra.push_back(std::sin(1e3 * k + static_cast<double>(i)));
  }
  const auto file = tmp / "kept.h5";
  core::write_particle_file(file, small);
  const std::string before = read_text(file);
  const auto limit = static_cast<rlim_t>(before.size() + 4096);
  for (const char* writer : {"hdf5", "vtu"}) {
    INFO(writer);
    const auto target = std::string(writer) == "vtu" ? tmp / "kept.vtu" : file;
    if (std::string(writer) == "vtu") geo::write_vtu(target, small);
    const std::string target_before = read_text(target);
    const pid_t pid = fork();
    if (pid == 0) {
      std::signal(SIGXFSZ, SIG_IGN);
      const rlimit rl{limit, limit};
      setrlimit(RLIMIT_FSIZE, &rl);
      try {
        if (std::string(writer) == "vtu") {
          geo::write_vtu(target, large);
        } else {
          core::write_particle_file(
              target, large, core::ParticleFileOptions{0, core::particle_schema_version, {}});
        }
      } catch (const core::IoError& e) {
        const std::string what = e.what();
        _exit(what.find("File too large") != std::string::npos &&
                      what.find('\n') == std::string::npos
                  ? 0
                  : 3);
      } catch (...) {
        _exit(4);
      }
      _exit(5);  // no failure
    }
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    CHECK(read_text(target) == target_before);
    CHECK_FALSE(std::filesystem::exists(target.string() + ".tmp"));
  }
  check_equal(core::read_particle_file(file), small);
}
