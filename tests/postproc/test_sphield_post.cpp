// sphield-post on a run directory synthesised with core::write_particle_file: post.json's
// keys and values, the post/ files, and the command-line contract.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "core/case.hpp"
#include "core/particle_file.hpp"
#include "sequence.hpp"

using namespace sphield::postproc;
using namespace sphield::postproc::testing;
namespace fs = std::filesystem;

namespace {

// The case behind make_snapshot()'s geometry (s = 1 mm): bumper 2 mm, rear wall 4 mm at 12 mm,
// both 40 mm wide.
const char* case_text = R"(
[case]
name = "synthetic-post"
dimension = "axisymmetric"
spacing = "1 mm"
end_time = "12 us"

[projectile]
material = "Al2017-T4"
shape = "sphere"
diameter = "3 mm"
velocity = "4 km/s"
angle = "0 deg"
standoff = "1 mm"

[[layer]]
name = "bumper"
material = "Al6061-T6"
thickness = "2 mm"
width = "40 mm"

[[layer]]
name = "rear_wall"
material = "Al2219-T87"
thickness = "4 mm"
gap = "10 mm"
width = "40 mm"

[output]
snapshot_every = "1 us"
)";

fs::path binary() {
  if (const char* dir = std::getenv("SPHIELD_BIN"); dir && *dir)
    return fs::path(dir) / "sphield-post";
  return fs::path(SPHIELD_BINARY_DIR) / "bin" / "sphield-post";
}

struct Result {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result run(const std::string& args, const fs::path& scratch) {
  const fs::path out = scratch / "stdout.txt";
  const fs::path err = scratch / "stderr.txt";
  const std::string command =
      fmt::format("'{}' {} > '{}' 2> '{}'", binary().string(), args, out.string(), err.string());
  const int raw = std::system(command.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

fs::path make_run(const fs::path& root, const SequenceSpec& spec) {
  const fs::path run_dir = root / "run";
  fs::create_directories(run_dir / "snapshots");
  for (int k = 0; k < spec.snapshots; ++k) {
    auto p = make_snapshot(Dimension::axisymmetric, spec, k);
    p.case_toml = case_text;
    sphield::core::write_particle_file(run_dir / "snapshots" / fmt::format("{:06d}.h5", k), p);
  }
  std::ofstream(run_dir / "summary.json") << R"({"status": "completed"})";
  return run_dir;
}

struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / fmt::format("sphield-post-{}-{}", name, getpid())) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

}  // namespace

TEST_CASE("the synthetic case is a valid case with the snapshots' geometry", "[unit]") {
  const auto c = sphield::core::read_case_text(case_text, "synthetic.toml");
  REQUIRE(c.layers.size() == 2);
  CHECK(c.layers[1].front_m == Approx(12e-3).epsilon(1e-12));
  const auto frame = frame_from_case(c, make_snapshot(Dimension::axisymmetric, {}, 0));
  CHECK(frame.rear_wall().rear_m == Approx(16e-3).epsilon(1e-12));
  CHECK(frame.rear_wall().half_width_m == Approx(20e-3).epsilon(1e-12));
}

TEST_CASE("sphield-post on a synthesised run directory", "[unit]") {
  Scratch scratch("run");
  const fs::path run_dir = make_run(scratch.dir, SequenceSpec{});
  const auto r = run(
      fmt::format("'{}' -o '{}'", run_dir.string(), (run_dir / "post.json").string()), scratch.dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("perforation") != std::string::npos);  // the summary table

  const auto j = nlohmann::json::parse(slurp(run_dir / "post.json"));
  CHECK(j.at("perforated") == true);
  CHECK(j.at("failure_mode") == "perforation");
  const auto& rw = j.at("rear_wall");
  CHECK(rw.at("hole_diameter_m").get<double>() == Approx(8e-3).epsilon(1e-9));
  CHECK(rw.at("spall_mass_kg").get<double>() == 0.0);
  CHECK(rw.at("max_deflection_m").get<double>() == Approx(2e-3 * (1 - 20.25 / 225)).epsilon(1e-9));
  CHECK(rw.at("failed_fraction").get<double>() > 0.0);
  const auto& dc = j.at("debris_cloud");
  CHECK(dc.at("mass_kg").get<double>() > 0.0);
  CHECK(dc.at("fragments").get<int>() >= 1);
  CHECK(dc.at("leading_edge_velocity_m_s").get<double>() == 4000.0);
  CHECK(dc.at("radial_velocity_m_s").get<double>() == 400.0);
  CHECK(dc.at("half_angle_deg").get<double>() ==
        Approx(std::atan(0.1) * 180 / std::numbers::pi).epsilon(1e-12));
  CHECK(j.at("time_series").size() == 13);
  CHECK(j.at("snapshots") == 13);
  CHECK(j.at("warnings").empty());  // the frame came from the case text
  CHECK(j.at("solver_status") == "completed");
  // Provenance: this build's version and revision (was written empty before). The revision is
  // the one the binary reports (`sphield-post --version`: "sphield-post 0.1.0 (rev)"): a build
  // of some targets after a commit leaves this test binary with an older one.
  CHECK(j.at("sphield_version") == SPHIELD_VERSION);
  CHECK_FALSE(j.at("sphield_version").get<std::string>().empty());
  const auto version = run("--version", scratch.dir).out;
  const auto open = version.find('(');
  const auto close = version.find(')', open);
  REQUIRE(close != std::string::npos);
  CHECK(j.at("git_revision") == version.substr(open + 1, close - open - 1));
  CHECK_FALSE(j.at("git_revision").get<std::string>().empty());

  const std::string csv = slurp(run_dir / "post" / "fragments.csv");
  CHECK(csv.rfind("id,mass_kg,velocity_x_m_s,velocity_y_m_s,velocity_z_m_s,speed_m_s,size_m,body",
                  0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') >= 3);
  CHECK(fs::file_size(run_dir / "post" / "fragments.vtu") > 1000);
  const std::string map = slurp(run_dir / "post" / "rear_wall_damage.csv");
  CHECK(std::count(map.begin(), map.end(), '\n') == 21);  // header + 20 bins of 1 mm
}

TEST_CASE("sphield-post thresholds change the verdict as documented", "[unit]") {
  Scratch scratch("spall");
  SequenceSpec spec;
  spec.hole_from = -1;
  spec.spall_from = 4;
  const fs::path run_dir = make_run(scratch.dir, spec);
  auto r =
      run(fmt::format("'{}' -o '{}' --quiet", run_dir.string(), (run_dir / "post.json").string()),
          scratch.dir);
  REQUIRE(r.status == 0);
  CHECK(r.out.empty());
  auto j = nlohmann::json::parse(slurp(run_dir / "post.json"));
  CHECK(j.at("failure_mode") == "detached_spall");
  CHECK(j.at("perforated") == true);
  CHECK(j.at("rear_wall").at("spall_mass_kg").get<double>() > 0.0);
  // The spall flies at 300 m/s: a 400 m/s threshold does not count it.
  r = run(fmt::format("'{}' -o '{}' --quiet --velocity-threshold 400", run_dir.string(),
                      (run_dir / "post.json").string()),
          scratch.dir);
  REQUIRE(r.status == 0);
  j = nlohmann::json::parse(slurp(run_dir / "post.json"));
  CHECK(j.at("failure_mode") == "none");
  CHECK(j.at("perforated") == false);
  CHECK(j.at("thresholds").at("velocity_threshold_m_s").get<double>() == 400.0);
}

TEST_CASE("sphield-post's command-line contract", "[unit]") {
  Scratch scratch("cli");
  auto one_error_line = [](const Result& r) {
    return r.err.rfind("error: ", 0) == 0 && std::count(r.err.begin(), r.err.end(), '\n') == 1;
  };
  auto r = run("--help", scratch.dir);
  CHECK(r.status == 0);
  CHECK(r.out.find("--damage-threshold") != std::string::npos);
  r = run("--version", scratch.dir);
  CHECK(r.status == 0);
  CHECK(r.out.find("sphield-post") != std::string::npos);
  r = run(fmt::format("'{}' -o '{}'", (scratch.dir / "missing").string(),
                      (scratch.dir / "p.json").string()),
          scratch.dir);
  CHECK(r.status == 2);
  CHECK(one_error_line(r));
  fs::create_directories(scratch.dir / "empty");
  r = run(fmt::format("'{}' -o '{}'", (scratch.dir / "empty").string(),
                      (scratch.dir / "p.json").string()),
          scratch.dir);
  CHECK(r.status == 2);
  CHECK(one_error_line(r));
  CHECK(r.err.find("no snapshots") != std::string::npos);
  r = run(fmt::format("'{}' -o '{}' --link-factor 0", scratch.dir.string(),
                      (scratch.dir / "p.json").string()),
          scratch.dir);
  CHECK(r.status == 2);
  CHECK(one_error_line(r));
  r = run(fmt::format("'{}' -o '{}' --damage-threshold 1.5", scratch.dir.string(),
                      (scratch.dir / "p.json").string()),
          scratch.dir);
  CHECK(r.status == 2);
  r = run("", scratch.dir);
  CHECK(r.status == 2);
  CHECK(one_error_line(r));
  // A snapshot that is not HDF5.
  fs::create_directories(scratch.dir / "bad" / "snapshots");
  std::ofstream(scratch.dir / "bad" / "snapshots" / "000000.h5") << "not hdf5";
  r = run(fmt::format("'{}' -o '{}'", (scratch.dir / "bad").string(),
                      (scratch.dir / "p.json").string()),
          scratch.dir);
  CHECK(r.status == 2);
  CHECK(one_error_line(r));
}

TEST_CASE("sphield-post refuses non-finite state instead of reading it as undamaged", "[unit]") {
  // A NaN damage field used to give the verdict "none" without a word; the reader now names the
  // file, the dataset and the particle.
  Scratch scratch("nan");
  const fs::path run_dir = make_run(scratch.dir, SequenceSpec{});
  const fs::path last = run_dir / "snapshots" / "000012.h5";
  auto p = sphield::core::read_particle_file(last);
  for (auto& v : p.scalars.at("volume_damage")) v = std::nan("");
  sphield::core::write_particle_file(last, p);
  const auto r =
      run(fmt::format("'{}' -o '{}' --quiet", run_dir.string(), (run_dir / "post.json").string()),
          scratch.dir);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("000012.h5") &&
                        Catch::Contains("/particles/volume_damage[0]") &&
                        Catch::Contains("must be finite"));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(run_dir / "post.json"));

  p.scalars.at("volume_damage").assign(p.size(), 0.0);
  p.mass[3] = -1e-6;  // a negative mass (as from a damaged layout)
  sphield::core::write_particle_file(last, p);
  const auto m =
      run(fmt::format("'{}' -o '{}' --quiet", run_dir.string(), (run_dir / "post.json").string()),
          scratch.dir);
  CHECK(m.status == 2);
  CHECK_THAT(m.err, Catch::Contains("/particles/mass[3]") && Catch::Contains("> 0"));
}

TEST_CASE("sphield-post refuses a snapshot of another run in the run directory", "[unit]") {
  Scratch scratch("stale");
  const fs::path run_dir = make_run(scratch.dir, SequenceSpec{});
  // Tag the snapshots as one run's, as sphield-solve does, with summary.json naming it.
  sphield::core::ParticleFileOptions ours;
  ours.root_text["run_id"] = "00000000000000aa";
  for (int k = 0; k < 13; ++k) {
    const fs::path f = run_dir / "snapshots" / fmt::format("{:06d}.h5", k);
    sphield::core::write_particle_file(f, sphield::core::read_particle_file(f), ours);
  }
  std::ofstream(run_dir / "summary.json")
      << R"({"status": "completed", "run_id": "00000000000000aa", "snapshots": 13})";
  const std::string args =
      fmt::format("'{}' -o '{}' --quiet", run_dir.string(), (run_dir / "post.json").string());
  REQUIRE(run(args, scratch.dir).status == 0);

  SECTION("a later snapshot left by an earlier, longer run") {
    fs::copy_file(run_dir / "snapshots" / "000012.h5", run_dir / "snapshots" / "000013.h5");
    const auto r = run(args, scratch.dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("000013.h5") && Catch::Contains("earlier run"));
  }
  SECTION("a snapshot of another run under one of this run's names") {
    sphield::core::ParticleFileOptions theirs;
    theirs.root_text["run_id"] = "00000000000000bb";
    const fs::path f = run_dir / "snapshots" / "000000.h5";
    sphield::core::write_particle_file(f, sphield::core::read_particle_file(f), theirs);
    const auto r = run(args, scratch.dir);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("000000.h5") && Catch::Contains("00000000000000bb") &&
                          Catch::Contains("summary.json"));
  }
}

TEST_CASE("sphield-post -o may not be one of its inputs nor a folder", "[unit]") {
  Scratch scratch("inputs");
  const fs::path run_dir = make_run(scratch.dir, SequenceSpec{});
  const std::string summary = slurp(run_dir / "summary.json");
  const std::string snapshot = slurp(run_dir / "snapshots" / "000003.h5");
  for (const fs::path& out :
       {run_dir / "summary.json", run_dir / "snapshots" / "000003.h5", run_dir}) {
    INFO(out);
    const auto r =
        run(fmt::format("'{}' -o '{}' --quiet", run_dir.string(), out.string()), scratch.dir);
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_THAT(r.err, Catch::Contains("-o"));
  }
  CHECK(slurp(run_dir / "summary.json") == summary);
  CHECK(slurp(run_dir / "snapshots" / "000003.h5") == snapshot);
}
