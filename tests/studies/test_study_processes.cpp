// sphield-study as a process, with the mock toolchain (tests/studies/mock_toolchain.cpp) in
// place of sphield-layout/-solve/-post: kill -9 mid-run and resume, mpirun against local
// workers, and the command-line contract (--version, --help, bad input, --dry-run).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "study_fixture.hpp"

extern char** environ;

namespace fs = std::filesystem;
using sphield::studies::testing::mock_study_toml;
using sphield::studies::testing::read_file;
using sphield::studies::testing::StudyFixture;

namespace {

const fs::path bin_dir = fs::path(SPHIELD_BINARY_DIR) / "bin";
const fs::path study_exe = bin_dir / "sphield-study";
const fs::path mock_exe = bin_dir / "sphield-mock-toolchain";

/// Starts argv with stdout and stderr to log; returns the pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  REQUIRE(rc == 0);
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Runs to the end; returns the exit status, output in *output.
int run(const std::vector<std::string>& args, const fs::path& log, std::string* output = nullptr) {
  const int code = wait_for(spawn(args, log));
  if (output != nullptr) *output = read_file(log);
  return code;
}

std::set<std::string> finished_cases(const fs::path& out) {
  std::set<std::string> ids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "cases", ec)) {
    if (fs::exists(e.path() / "result.json")) ids.insert(e.path().filename().string());
  }
  return ids;
}

/// Case directories started but not finished.
std::set<std::string> unfinished_cases(const fs::path& out) {
  std::set<std::string> ids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "cases", ec)) {
    if (fs::exists(e.path() / "attempts") && !fs::exists(e.path() / "result.json"))
      ids.insert(e.path().filename().string());
  }
  return ids;
}

/// Completed post stages per case id, from the mock's log.
std::map<std::string, int> mock_runs(const fs::path& log) {
  std::map<std::string, int> n;
  std::istringstream in(read_file(log));
  std::string id, stage, pid;
  while (in >> id >> stage >> pid) ++n[id];
  return n;
}

struct MockEnvironment {
  explicit MockEnvironment(const StudyFixture& fx) {
    setenv("SPHIELD_BIN", fx.mock_bin(mock_exe).c_str(), 1);
    setenv("SPHIELD_MOCK_SLEEP_MS", "40", 1);
  }
  ~MockEnvironment() {
    unsetenv("SPHIELD_BIN");
    unsetenv("SPHIELD_MOCK_LOG");
    unsetenv("SPHIELD_MOCK_SLEEP_MS");
  }
  MockEnvironment(const MockEnvironment&) = delete;
  MockEnvironment& operator=(const MockEnvironment&) = delete;
};

}  // namespace

TEST_CASE("a study killed with SIGKILL resumes: finished cases kept, none run twice, same curve",
          "[verification][processes]") {
  REQUIRE(fs::exists(study_exe));
  REQUIRE(fs::exists(mock_exe));
  StudyFixture fx;
  MockEnvironment env(fx);
  const fs::path study = fx.write_study("s.toml", mock_study_toml("workers = 2\n"));

  // The uninterrupted reference.
  setenv("SPHIELD_MOCK_LOG", (fx.root() / "reference.log").c_str(), 1);
  const fs::path reference = fx.root() / "reference";
  REQUIRE(run({study_exe, study, "-o", reference}, fx.root() / "reference.out") == 0);
  const std::string curve = read_file(reference / "curve.csv");
  const auto reference_json = nlohmann::json::parse(read_file(reference / "study.json"));
  const std::size_t total = reference_json["runs"].size();
  REQUIRE(total >= 12);
  for (const auto& [id, n] : mock_runs(fx.root() / "reference.log")) CHECK(n == 1);

  // Start it again in another directory and kill it mid-run.
  setenv("SPHIELD_MOCK_LOG", (fx.root() / "mock.log").c_str(), 1);
  const fs::path out = fx.root() / "out";
  const pid_t pid = spawn({study_exe, study, "-o", out}, fx.root() / "first.out");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (finished_cases(out).size() < 4 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  CHECK(wait_for(pid) == 128 + SIGKILL);
  // The kill must not leave solver processes behind: give orphans time to finish a stage.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::set<std::string> finished = finished_cases(out);
  const std::set<std::string> interrupted = unfinished_cases(out);
  REQUIRE(finished.size() >= 4);
  REQUIRE(finished.size() < total);  // it was killed before the end
  CHECK((!fs::exists(out / "curve.csv") || read_file(out / "curve.csv") != curve));
  CHECK(interrupted.size() >= 1);  // two workers were busy when it died
  for (const auto& id : interrupted) {
    INFO(id);
    CHECK(!fs::exists(out / "cases" / id / "run" / "post.json"));  // no orphan finished it
  }
  const auto before = mock_runs(fx.root() / "mock.log");

  // Resume with the same command.
  std::string log;
  REQUIRE(run({study_exe, study, "-o", out}, fx.root() / "second.out", &log) == 0);
  CHECK(read_file(out / "curve.csv") == curve);
  const auto after = mock_runs(fx.root() / "mock.log");
  const auto j = nlohmann::json::parse(read_file(out / "study.json"));
  REQUIRE(j["runs"].size() == total);
  CHECK(j["totals"]["kept_from_earlier"] == finished.size());
  CHECK(j["totals"]["ran_now"] == total - finished.size());
  for (const auto& r : j["runs"]) {
    const std::string id = r["id"];
    INFO(id);
    const int runs_before = before.contains(id) ? before.at(id) : 0;
    const int runs_after = after.contains(id) ? after.at(id) : 0;
    if (finished.contains(id)) {
      CHECK(runs_before == 1);
      CHECK(runs_after == 1);  // not run again
      CHECK(r["attempts"] == 1);
    } else {
      CHECK(runs_after - runs_before == 1);  // run exactly once by the resumed study
      CHECK(r["attempts"] == (interrupted.contains(id) ? 2 : 1));
    }
  }
}

TEST_CASE("mpirun -n 2 gives the same curve as two local workers",
          "[verification][processes][mpi]") {
  const std::string mpiexec = SPHIELD_MPIEXEC;
  REQUIRE(!mpiexec.empty());
  REQUIRE(fs::exists(study_exe));
  StudyFixture fx;
  MockEnvironment env(fx);
  const fs::path study = fx.write_study("s.toml", mock_study_toml("workers = 2\n"));
  const fs::path local = fx.root() / "local";
  REQUIRE(run({study_exe, study, "-o", local}, fx.root() / "local.out") == 0);

  const fs::path distributed = fx.root() / "mpi";
  std::string log;
  const int code = run({mpiexec, "-n", "2", "--oversubscribe", "--allow-run-as-root", study_exe,
                        study, "-o", distributed},
                       fx.root() / "mpi.out", &log);
  INFO(log);
  REQUIRE(code == 0);
  CHECK(read_file(distributed / "curve.csv") == read_file(local / "curve.csv"));
  const auto j = nlohmann::json::parse(read_file(distributed / "study.json"));
  CHECK(j["executor"].get<std::string>().find("2 MPI ranks") != std::string::npos);
  std::set<std::string> hosts;
  for (const auto& r : j["runs"])
    hosts.insert(r["host"].get<std::string>().substr(r["host"].get<std::string>().rfind(' ') + 1));
  CHECK(hosts == std::set<std::string>{"0", "1"});  // both ranks ran cases
}

TEST_CASE("sphield-study command line: --version, --help, bad input, --dry-run",
          "[verification][processes]") {
  REQUIRE(fs::exists(study_exe));
  StudyFixture fx;
  MockEnvironment env(fx);
  std::string out;
  CHECK(run({study_exe, "--version"}, fx.root() / "v.out", &out) == 0);
  CHECK(out.find("sphield-study ") == 0);
  CHECK(run({study_exe, "--help"}, fx.root() / "h.out", &out) == 0);
  CHECK(out.find("--workers") != std::string::npos);
  CHECK(run({study_exe}, fx.root() / "n.out", &out) == 2);

  std::string text = mock_study_toml();
  text.replace(text.find("rule = \"fixed\""), 14, "rule = \"fixed\"\nspacing = \"1 mm\"");
  const fs::path bad = fx.write_study("bad.toml", text);
  CHECK(run({study_exe, bad, "-o", fx.root() / "bad"}, fx.root() / "b.out", &out) == 2);
  CHECK(out.find("error: " + bad.string() + ":") == 0);
  CHECK(out.find("study.resolution.spacing") != std::string::npos);
  CHECK(std::count(out.begin(), out.end(), '\n') == 1);
  CHECK(!fs::exists(fx.root() / "bad"));

  const fs::path good = fx.write_study("good.toml", mock_study_toml("workers = 2\n"));
  CHECK(run({study_exe, good, "-o", fx.root() / "dry", "--dry-run", "--set",
             "study.bisection.relative_tolerance=0.1"},
            fx.root() / "d.out", &out) == 0);
  CHECK(out.find("v3000_a0_d") != std::string::npos);
  CHECK(out.find("--threads") != std::string::npos);
  CHECK(!fs::exists(fx.root() / "dry"));
}

TEST_CASE("a run whose debris had not reached the rear wall is continued from its checkpoint",
          "[verification][processes]") {
  StudyFixture fx;
  MockEnvironment env(fx);
  setenv("SPHIELD_MOCK_SLOW_DEBRIS", "1", 1);
  const auto study = fx.write_study("study.toml", mock_study_toml("workers = 2\n"));
  const auto out = fx.root() / "out";
  std::string output;
  const int code =
      run({study_exe, study.string(), "-o", out.string()}, fx.root() / "study.log", &output);
  unsetenv("SPHIELD_MOCK_SLOW_DEBRIS");
  INFO(output);
  REQUIRE(code == 0);
  const auto j = nlohmann::json::parse(read_file(out / "study.json"));
  int held = 0;
  for (const auto& r : j.at("runs")) {
    INFO(r.at("id").get<std::string>());
    CHECK(r.at("verdict") != "failed");  // none left inconclusive
    if (r.at("verdict") == "not_perforated") {
      ++held;
      CHECK(r.at("end_time_extensions") == 1);
      const auto commands = read_file(out / r.at("directory").get<std::string>() / "command.txt");
      CHECK(commands.find("--restart run/checkpoint.h5") != std::string::npos);
      CHECK(commands.find("case.end_time=") != std::string::npos);
    } else {
      CHECK(r.at("end_time_extensions") == 0);
    }
  }
  CHECK(held > 0);
  // The curve is the mock threshold's, as without the slow debris.
  for (const auto& p : j.at("points")) CHECK(p.at("status") == "converged");
}
