// The toolchain's run files under failure (sphield-layout, sphield-solve, sphield-post as
// processes, on the small Whipple case sphere_plate_wall.toml at 0.2 mm: 126 particles, about a
// second per run): a run directory holds one run; a case must match its layout and its
// checkpoint; bad thread and step counts are refused; a SIGKILLed run resumes bit for bit; a
// write failure (file-size limit, and a full tmpfs where this machine lets the test mount one)
// is one line and exit status 1, keeps the last checkpoint and leaves no temporary file.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/particle_file.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

fs::path bin(const char* name) {
  if (const char* dir = std::getenv("SPHIELD_BIN"); dir && *dir) return fs::path(dir) / name;
  return fs::path(SPHIELD_BINARY_DIR) / "bin" / name;
}

const fs::path case_file =
    fs::path(SPHIELD_SOURCE_DIR) / "tests" / "postproc" / "sphere_plate_wall.toml";

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Result {
  int status = -1;     // exit status, -1 when killed by a signal
  int signal = 0;      // the signal, if any
  std::string output;  // stdout and stderr
  [[nodiscard]] bool one_error_line() const {
    return output.rfind("error: ", 0) == 0 && output.find('\n') == output.size() - 1;
  }
};

/// Starts a program (argument vector, no shell) with its output in log; file_limit > 0 sets
/// RLIMIT_FSIZE in the child (SIGXFSZ left at its default: the binaries must ignore it).
pid_t spawn(const std::vector<std::string>& args, const fs::path& log, rlim_t file_limit = 0) {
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
    if (file_limit > 0) {
      const rlimit limit{file_limit, file_limit};
      setrlimit(RLIMIT_FSIZE, &limit);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

Result wait_for(pid_t pid, const fs::path& log) {
  Result r;
  int status = 0;
  if (pid > 0 && waitpid(pid, &status, 0) == pid) {
    if (WIFEXITED(status)) r.status = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  }
  r.output = slurp(log);
  return r;
}

Result run(const std::vector<std::string>& args, const fs::path& log, rlim_t file_limit = 0) {
  return wait_for(spawn(args, log, file_limit), log);
}

struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / fmt::format("sphield-integrity-{}-{}", name, getpid())) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  [[nodiscard]] fs::path operator/(const std::string& name) const { return dir / name; }
};

/// The case overrides of these tests: coarse, short, frequent snapshots.
std::vector<std::string> sets(const std::string& end_us, const std::string& every_us = "0.1") {
  return {"--set", "case.spacing=\"0.2 mm\"",
          "--set", "case.end_time=\"" + end_us + " us\"",
          "--set", "output.snapshot_every=\"" + every_us + " us\""};
}

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// sphield-layout of the case into file (the overrides that matter for the layout).
void make_layout(const fs::path& file, const fs::path& log,
                 const std::vector<std::string>& extra = {}) {
  const auto r = run(concat({bin("sphield-layout").string(), case_file.string(), "-o",
                             file.string(), "-q", "--set", "case.spacing=\"0.2 mm\""},
                            extra),
                     log);
  INFO(r.output);
  REQUIRE(r.status == 0);
}

std::vector<std::string> solve(const fs::path& layout, const fs::path& dir,
                               const std::vector<std::string>& s) {
  return concat({bin("sphield-solve").string(), case_file.string(), "--layout", layout.string(),
                 "-o", dir.string(), "--quiet", "--no-vtk"},
                s);
}

std::vector<std::string> restart(const fs::path& dir, const std::vector<std::string>& s) {
  return concat({bin("sphield-solve").string(), case_file.string(), "--restart",
                 (dir / "checkpoint.h5").string(), "-o", dir.string(), "--quiet", "--no-vtk"},
                s);
}

std::vector<fs::path> temporaries(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    if (e.path().extension() == ".tmp") out.push_back(e.path());
  }
  return out;
}

nlohmann::json summary(const fs::path& dir) {
  return nlohmann::json::parse(slurp(dir / "summary.json"));
}

void check_same_particles(const fs::path& a, const fs::path& b) {
  const auto p = sphield::core::read_particle_file(a);
  const auto q = sphield::core::read_particle_file(b);
  CHECK(p.time_s == q.time_s);
  REQUIRE(p.size() == q.size());
  CHECK(p.position == q.position);  // bit for bit
  CHECK(p.velocity == q.velocity);
  CHECK(p.density == q.density);
  CHECK(p.pressure == q.pressure);
  CHECK(p.smoothing_length == q.smoothing_length);
  CHECK(p.scalars == q.scalars);
  CHECK(p.tensors == q.tensors);
}

}  // namespace

TEST_CASE(
    "sphield-solve and sphield-layout refuse bad counts, a layout of another case, outputs "
    "that are inputs",
    "[unit][integrity]") {
  Scratch s("refuse");
  const fs::path layout = s / "layout.h5";
  make_layout(layout, s / "log.txt");
  const fs::path dir = s / "run";

  SECTION("thread and step counts out of range") {
    for (const char* threads : {"100000", "0", "-1"}) {
      const auto r =
          run(concat(solve(layout, dir, sets("0.2")), {"--threads", threads}), s / "log.txt");
      INFO(r.output);
      CHECK(r.status == 2);
      CHECK(r.one_error_line());
      CHECK_THAT(r.output, Contains("--threads") && Contains(threads));
    }
    for (const char* steps : {"0", "-1"}) {
      const auto r =
          run(concat(solve(layout, dir, sets("0.2")), {"--max-steps", steps}), s / "log.txt");
      INFO(r.output);
      CHECK(r.status == 2);
      CHECK(r.one_error_line());
      CHECK_THAT(r.output, Contains("--max-steps"));
    }
    CHECK_FALSE(fs::exists(dir));
  }
  SECTION("a case that differs from the layout's in velocity and a gap") {
    const auto r =
        run(concat(solve(layout, dir, sets("0.2")),
                   {"--set", "projectile.velocity=\"1 km/s\"", "--set", "layer.2.gap=\"2 mm\""}),
            s / "log.txt");
    INFO(r.output);
    CHECK(r.status == 2);
    CHECK(r.one_error_line());
    CHECK_THAT(r.output, Contains("projectile.velocity = 1000 m/s (layout: 5000 m/s)") &&
                             Contains("layer[2].gap = 0.002 m (layout: 0.003 m)") &&
                             Contains(case_file.string()) && Contains("layout.h5"));
    CHECK_FALSE(fs::exists(dir));
  }
  SECTION("a layout without a fingerprint (an older sphield-layout's)") {
    const fs::path old = s / "old.h5";
    sphield::core::write_particle_file(old, sphield::core::read_particle_file(layout));
    const auto r = run(solve(old, dir, sets("0.2")), s / "log.txt");
    CHECK(r.status == 2);
    CHECK(r.one_error_line());
    CHECK_THAT(r.output, Contains("old.h5") && Contains("remake"));
  }
  SECTION("sphield-layout -o naming the case file or a folder") {
    const fs::path copy = s / "case.toml";
    fs::copy_file(case_file, copy);
    const std::string before = slurp(copy);
    auto r =
        run({bin("sphield-layout").string(), copy.string(), "-o", copy.string()}, s / "log.txt");
    CHECK(r.status == 2);
    CHECK(r.one_error_line());
    CHECK_THAT(r.output, Contains("is the input CASE"));
    CHECK(slurp(copy) == before);
    fs::create_hard_link(copy, s / "link.toml");  // same inode, other name
    r = run({bin("sphield-layout").string(), copy.string(), "-o", (s / "link.toml").string()},
            s / "log.txt");
    CHECK(r.status == 2);
    CHECK(slurp(copy) == before);
    r = run({bin("sphield-layout").string(), copy.string(), "-o", s.dir.string()}, s / "log.txt");
    CHECK(r.status == 2);
    CHECK(r.one_error_line());
    CHECK_THAT(r.output, Contains("is a directory"));
  }
}

TEST_CASE(
    "a run directory holds one run: refused when not empty, --overwrite clears it, post "
    "refuses stale snapshots, a restart must keep the case",
    "[verification][integrity]") {
  Scratch s("one-run");
  const fs::path layout = s / "layout.h5";
  make_layout(layout, s / "log.txt");
  const fs::path dir = s / "run";
  auto r = run(solve(layout, dir, sets("0.4")), s / "log.txt");  // snapshots 0..4
  INFO(r.output);
  REQUIRE(r.status == 0);
  const std::string first_summary = slurp(dir / "summary.json");
  REQUIRE(fs::exists(dir / "snapshots" / "000004.h5"));

  // A second, shorter run into the same folder: refused, nothing touched.
  r = run(solve(layout, dir, sets("0.2")), s / "log.txt");
  CHECK(r.status == 2);
  CHECK(r.one_error_line());
  CHECK_THAT(r.output, Contains("not empty") && Contains("--overwrite") && Contains("--restart"));
  CHECK(slurp(dir / "summary.json") == first_summary);

  // A restart with another projectile: refused, naming the key.
  r = run(concat(restart(dir, sets("0.6")), {"--set", "projectile.diameter=\"1 mm\""}),
          s / "log.txt");
  CHECK(r.status == 2);
  CHECK(r.one_error_line());
  CHECK_THAT(r.output, Contains("projectile.diameter = 0.001 m (checkpoint: 0.0008 m)"));

  // --overwrite: the earlier run's later snapshots are gone, post reads this run only.
  const fs::path earlier = s / "earlier-000004.h5";
  fs::copy_file(dir / "snapshots" / "000004.h5", earlier);
  r = run(concat(solve(layout, dir, sets("0.2")), {"--overwrite"}), s / "log.txt");
  REQUIRE(r.status == 0);
  CHECK_FALSE(fs::exists(dir / "snapshots" / "000003.h5"));
  CHECK(summary(dir).at("snapshots") == 3);
  const std::vector<std::string> post = {bin("sphield-post").string(), dir.string(), "-o",
                                         (dir / "post.json").string(), "--quiet"};
  r = run(post, s / "log.txt");
  INFO(r.output);
  CHECK(r.status == 0);

  // The earlier run's t = 0.4 us snapshot put back by hand: post refuses it.
  fs::copy_file(earlier, dir / "snapshots" / "000004.h5");
  r = run(post, s / "log.txt");
  CHECK(r.status == 2);
  CHECK(r.one_error_line());
  CHECK_THAT(r.output, Contains("000004.h5") && Contains("earlier run"));
  fs::remove(dir / "snapshots" / "000004.h5");

  // --overwrite removes only what the toolchain writes.
  std::ofstream(dir / "notes.txt") << "mine\n";
  r = run(concat(solve(layout, dir, sets("0.2")), {"--overwrite"}), s / "log.txt");
  CHECK(r.status == 2);
  CHECK_THAT(r.output, Contains("notes.txt"));
  CHECK(fs::exists(dir / "snapshots" / "000002.h5"));
}

TEST_CASE(
    "a run killed with SIGKILL resumes with --restart to the uninterrupted run's final "
    "snapshot, bit for bit",
    "[verification][integrity]") {
  Scratch s("sigkill");
  const fs::path layout = s / "layout.h5";
  make_layout(layout, s / "log.txt");
  const auto case_sets = sets("0.6");  // snapshots 0..6, a checkpoint with each

  const fs::path whole = s / "whole";
  auto r = run(solve(layout, whole, case_sets), s / "whole.log");
  INFO(r.output);
  REQUIRE(r.status == 0);

  const fs::path killed = s / "killed";
  const pid_t pid = spawn(solve(layout, killed, case_sets), s / "killed.log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(killed / "snapshots" / "000002.h5") &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  r = wait_for(pid, s / "killed.log");
  REQUIRE(r.signal == SIGKILL);  // killed mid-run, not finished
  REQUIRE(fs::exists(killed / "checkpoint.h5"));
  CHECK_FALSE(fs::exists(killed / "summary.json"));

  r = run(restart(killed, case_sets), s / "restart.log");
  INFO(r.output);
  REQUIRE(r.status == 0);
  check_same_particles(whole / "snapshots" / "000006.h5", killed / "snapshots" / "000006.h5");
  CHECK(summary(killed).at("steps") == summary(whole).at("steps"));
  CHECK(temporaries(killed).empty());
  r = run({bin("sphield-post").string(), killed.string(), "-o", (killed / "post.json").string(),
           "--quiet"},
          s / "post.log");
  INFO(r.output);
  CHECK(r.status == 0);  // every snapshot, before and after the kill, is of one run
}

TEST_CASE(
    "a write failure is one line and exit status 1, keeps the last checkpoint and leaves no "
    "temporary file",
    "[verification][integrity]") {
  Scratch s("disk-full");
  const fs::path layout = s / "layout.h5";
  make_layout(layout, s / "log.txt");

  SECTION("a file-size limit (EFBIG): deterministic, on every machine") {
    // sphield-layout: the layout does not fit.
    auto r = run({bin("sphield-layout").string(), case_file.string(), "-o", (s / "big.h5").string(),
                  "-q", "--set", "case.spacing=\"0.2 mm\""},
                 s / "log.txt", 4096);
    INFO(r.output);
    CHECK(r.signal == 0);
    CHECK(r.status == 1);
    CHECK(r.one_error_line());
    CHECK_THAT(r.output, Contains("big.h5") && Contains("File too large"));
    CHECK_FALSE(fs::exists(s / "big.h5"));

    // sphield-solve: a run to 0.3 us, continued to 0.6 us under a limit between the size of a
    // snapshot and that of the checkpoint, so that the next checkpoint cannot be written.
    const fs::path dir = s / "run";
    r = run(solve(layout, dir, sets("0.3")), s / "log.txt");
    REQUIRE(r.status == 0);
    const auto snapshot_bytes = fs::file_size(dir / "snapshots" / "000003.h5");
    const auto checkpoint_bytes = fs::file_size(dir / "checkpoint.h5");
    REQUIRE(snapshot_bytes < checkpoint_bytes);
    const std::string checkpoint = slurp(dir / "checkpoint.h5");
    r = run(restart(dir, sets("0.6")), s / "log.txt", (snapshot_bytes + checkpoint_bytes) / 2);
    INFO(r.output);
    CHECK(r.signal == 0);
    CHECK(r.status == 1);
    CHECK(r.one_error_line());
    CHECK_THAT(r.output,
               Contains("checkpoint.h5") && Contains("File too large") && Contains("kept"));
    CHECK(slurp(dir / "checkpoint.h5") == checkpoint);  // the last good checkpoint, untouched
    CHECK(temporaries(dir).empty());
    // ... and the run continues from it once there is room.
    r = run(restart(dir, sets("0.6")), s / "log.txt");
    CHECK(r.status == 0);
    CHECK(summary(dir).at("snapshots") == 7);
  }

  SECTION("a full file system (tmpfs of 512 KiB, where the test may mount one)") {
    const fs::path mnt = s / "tmpfs";
    fs::create_directories(mnt);
    if (geteuid() != 0 || mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=512k") != 0) {
      WARN(
          "cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN); the file-size-limit section "
          "covers write failures");
      return;
    }
    struct Unmount {
      fs::path at;
      ~Unmount() { umount2(at.c_str(), MNT_DETACH); }
    } unmount{mnt};
    const fs::path dir = mnt / "run";
    // 21 snapshots of ~46 kB and a ~62 kB checkpoint: the disk fills part-way.
    auto r = run(solve(layout, dir, sets("1.0", "0.05")), s / "log.txt");
    INFO(r.output);
    CHECK(r.signal == 0);
    CHECK(r.status == 1);
    CHECK(r.one_error_line());
    CHECK_THAT(r.output, Contains("No space left on device"));
    CHECK(temporaries(dir).empty());
    // The checkpoint left behind is whole: a restart from it (into a folder with room) runs.
    const fs::path elsewhere = s / "continued";
    r = run({bin("sphield-solve").string(), case_file.string(), "--restart",
             (dir / "checkpoint.h5").string(), "-o", elsewhere.string(), "--quiet", "--no-vtk",
             "--max-steps", "2", "--set", "case.spacing=\"0.2 mm\"", "--set",
             "case.end_time=\"1 us\"", "--set", "output.snapshot_every=\"0.05 us\""},
            s / "log.txt");
    INFO(r.output);
    CHECK(r.status == 0);
  }
}
