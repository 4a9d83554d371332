// A real run of the toolchain (sphield-layout, sphield-solve, sphield-post) on a small
// axisymmetric Whipple shield (sphere_plate_wall.toml): the rear-wall verdict flips from "none"
// to failure as the projectile diameter grows. The diameters (0.4 mm and 1.2 mm) sit on either
// side of the flip (between 0.8 and 1.2 mm at the time of writing); the test fails if the
// post-processor (or the solver) stops telling a crater from a hole, or if a run goes unstable.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

fs::path bin_dir() {
  if (const char* dir = std::getenv("SPHIELD_BIN"); dir && *dir) return dir;
  return fs::path(SPHIELD_BINARY_DIR) / "bin";
}

int shell(const std::string& command) {
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Run {
  fs::path dir;
  nlohmann::json post;
};

// Runs the toolchain for one diameter.
Run run_diameter(const fs::path& root, const std::string& diameter,
                 const std::string& extra_set = "") {
  const fs::path case_file =
      fs::path(SPHIELD_SOURCE_DIR) / "tests" / "postproc" / "sphere_plate_wall.toml";
  const fs::path dir = root / diameter;
  fs::create_directories(dir);
  const std::string set =
      fmt::format("--set 'projectile.diameter=\"{} mm\"' {}", diameter, extra_set);
  const std::string log = (dir / "log.txt").string();
  int rc = shell(fmt::format("'{}' '{}' {} -o '{}' --quiet >> '{}' 2>&1",
                             (bin_dir() / "sphield-layout").string(), case_file.string(), set,
                             (dir / "layout.h5").string(), log));
  INFO(slurp(log));
  REQUIRE(rc == 0);
  rc = shell(fmt::format("'{}' '{}' {} --layout '{}' -o '{}' --no-vtk --quiet >> '{}' 2>&1",
                         (bin_dir() / "sphield-solve").string(), case_file.string(), set,
                         (dir / "layout.h5").string(), (dir / "run").string(), log));
  REQUIRE(rc == 0);
  rc = shell(fmt::format("'{}' '{}' -o '{}' --quiet >> '{}' 2>&1",
                         (bin_dir() / "sphield-post").string(), (dir / "run").string(),
                         (dir / "run" / "post.json").string(), log));
  REQUIRE(rc == 0);
  return {dir / "run", nlohmann::json::parse(slurp(dir / "run" / "post.json"))};
}

// sphield-post on every `step`-th snapshot of a run (and the last), hard-linked into a new run.
nlohmann::json subsampled(const fs::path& run, int step) {
  const fs::path sub = run.parent_path() / fmt::format("every{}", step);
  fs::create_directories(sub / "snapshots");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(run / "snapshots")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (k % static_cast<std::size_t>(step) == 0 || k + 1 == files.size()) {
      fs::create_hard_link(files[k], sub / "snapshots" / files[k].filename());
    }
  }
  const int rc =
      shell(fmt::format("'{}' '{}' -o '{}' --quiet", (bin_dir() / "sphield-post").string(),
                        sub.string(), (sub / "post.json").string()));
  REQUIRE(rc == 0);
  return nlohmann::json::parse(slurp(sub / "post.json"));
}

}  // namespace

TEST_CASE("a real run: the verdict flips from none to failure as the projectile grows",
          "[verification]") {
  const fs::path root = fs::temp_directory_path() / fmt::format("sphield-post-real-{}", getpid());
  fs::remove_all(root);
  const auto small_run = run_diameter(root, "0.4");
  const auto large_run = run_diameter(root, "1.2");
  const auto& small = small_run.post;
  const auto& large = large_run.post;
  INFO("0.4 mm: " << small.at("failure_mode") << ", 1.2 mm: " << large.at("failure_mode"));
  CHECK(small.at("failure_mode") == "none");
  CHECK(small.at("perforated") == false);
  CHECK(large.at("perforated") == true);
  CHECK(large.at("failure_mode") != "none");
  // Consistent metrics: the larger projectile fails more of the wall and opens a hole wider than
  // the spacing; both clouds move forward slower than the 5 km/s impact.
  CHECK(large.at("rear_wall").at("failed_fraction").get<double>() >
        small.at("rear_wall").at("failed_fraction").get<double>());
  if (large.at("failure_mode") == "perforation" &&
      large.at("rear_wall").at("through_path") == true) {
    CHECK(large.at("rear_wall").at("hole_diameter_m").get<double>() > 0.1e-3);
  }
  CHECK(small.at("rear_wall").at("hole_diameter_m").get<double>() == 0.0);
  for (const auto* j : {&small, &large}) {
    const auto& dc = j->at("debris_cloud");
    CHECK(dc.at("mass_kg").get<double>() > 0.0);
    CHECK(dc.at("leading_edge_velocity_m_s").get<double>() > 0.0);
    CHECK(dc.at("leading_edge_velocity_m_s").get<double>() < 5000.0);
    CHECK(dc.at("half_angle_deg").get<double>() > 0.0);
    CHECK(dc.at("half_angle_deg").get<double>() < 90.0);
    CHECK(j->at("warnings").empty());
  }
  // Cadence: every 2nd and every 4th snapshot (with the last) give the same verdict.
  for (const int step : {2, 4}) {
    INFO("every " << step << " snapshots");
    CHECK(subsampled(small_run.dir, step).at("failure_mode") == small.at("failure_mode"));
    CHECK(subsampled(large_run.dir, step).at("failure_mode") == large.at("failure_mode"));
  }
  std::error_code ec;
  fs::remove_all(root, ec);
}

TEST_CASE("a real 3-D quarter-model run of a shot that holds is not perforated", "[verification]") {
  // The 0.4 mm shot of the test above, in 3-D with two symmetry planes (coarser, 0.2 mm, so
  // that it takes seconds). A 3-D layer is a disk in a box-shaped occupancy grid; when the box's
  // corners counted as a through path every 3-D run stopped as perforated at its first check.
  const fs::path root = fs::temp_directory_path() / fmt::format("sphield-post-real3d-{}", getpid());
  fs::remove_all(root);
  const auto run = run_diameter(root, "0.4",
                                "--set 'case.dimension=\"3d\"' --set 'case.symmetry=\"quarter\"' "
                                "--set 'case.spacing=\"0.2 mm\"'");
  const auto& post = run.post;
  INFO("failure mode: " << post.at("failure_mode"));
  CHECK(post.at("dimension") == "3d");
  CHECK(post.at("perforated") == false);
  CHECK(post.at("failure_mode") == "none");
  CHECK(post.at("rear_wall").at("through_path") == false);
  CHECK(post.at("rear_wall").at("hole_diameter_m").get<double>() == 0.0);
  std::error_code ec;
  fs::remove_all(root, ec);
}
