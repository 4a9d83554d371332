// sphield-soak: mutated case files through sphield-layout and sphield-solve, counting what a
// hostile user or a broken script would see (bench/README.md, "Soak").
//
// Each run takes a seed case, applies 1 to 4 random mutations (1 in 60 % of runs) to its text
// (values replaced by hostile ones, numbers scaled, units swapped, keys misspelt, lines deleted,
// duplicated or moved, tables renamed, layers added or removed, deep nesting, junk bytes,
// truncation), writes it and runs the binary in a child process with a time-out and a memory cap.
// The contract checked:
//   exit 0                      accepted (the mutation was harmless or in range)
//   exit 2 (bad input), 1 (I/O), 3 (a solve that went unstable)
//                               stderr holds exactly one line starting "error:" (solve's exit 3:
//                               one "sphield-solve: run unstable" line), besides "warning:" lines
// anything else is a defect: a signal, a time-out, another exit status, a multi-line or unmarked
// message, or running out of memory (the cap turns a runaway allocation into bad_alloc). Both
// binaries get --set case.max_particles=N (--max-particles, default 200000), so a legal but large
// case is refused at once rather than timing out; the cap itself is what is tested there. Every
// defect's case file, command and stderr are kept under OUT/defects/<run>/ to reproduce it.
// Runs are numbered and each one's random stream is seeded by (--seed, run number), so a run
// reproduces whatever --jobs is.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "soak_mutations.hpp"

namespace fs = std::filesystem;
namespace soak = sphield::soak;

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

using soak::Mutator;

// ---- running a child --------------------------------------------------------------------------

struct Outcome {
  int exit_code = -1;
  int signal = 0;
  bool timed_out = false;
  std::string stderr_text;
};

Outcome run_child(const std::vector<std::string>& argv, const fs::path& dir, double timeout_s,
                  std::size_t memory_limit_bytes) {
  Outcome o;
  const fs::path err = dir / "stderr.txt";
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    if (chdir(dir.c_str()) != 0) _exit(126);
    const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = open("/dev/null", O_RDWR);
    dup2(null, 0);
    dup2(null, 1);
    dup2(fd, 2);
    rlimit as{memory_limit_bytes, memory_limit_bytes};
    setrlimit(RLIMIT_AS, &as);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    setenv("OMP_NUM_THREADS", "1", 1);
    execv(args[0], args.data());
    _exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (t > timeout_s) {
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      o.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(t < 1 ? 2 : 20));
  }
  if (!o.timed_out) {
    if (WIFEXITED(status)) o.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
  }
  o.stderr_text = read_text(err);
  return o;
}

// The contract for one run; returns "" when it holds, else the defect's name.
std::string judge(const Outcome& o, bool solve) {
  if (o.timed_out) return "time-out";
  if (o.signal != 0) return fmt::format("signal {}", o.signal);
  if (o.exit_code == 0) return "";
  if (o.exit_code != 1 && o.exit_code != 2 && !(solve && o.exit_code == 3))
    return fmt::format("exit {}", o.exit_code);
  std::vector<std::string> message;
  for (const auto& l : split_lines(o.stderr_text))
    if (!l.empty() && l.rfind("warning:", 0) != 0) message.push_back(l);
  if (o.stderr_text.find("bad_alloc") != std::string::npos) return "out of memory";
  if (message.size() != 1) return fmt::format("{}-line message", message.size());
  const bool marked = message[0].rfind("error: ", 0) == 0 ||
                      (o.exit_code == 3 && message[0].find("run unstable") != std::string::npos);
  return marked ? "" : "unmarked message";
}

struct Tally {
  std::mutex m;
  std::map<std::string, long> by_outcome;  // "layout exit 2", "solve defect: signal 11", ...
  long defects = 0;
  long done = 0;
};

struct SoakOptions {
  std::string bin_dir, out_dir;
  std::vector<std::string> seed_files;
  long layout_runs = 10000, solve_runs = 2000;
  int jobs = 2;
  std::uint64_t seed = 1;
  double layout_timeout = 60, solve_timeout = 120;
  double memory_gib = 4;
  long long max_particles = 200000;
};

void add_options(CLI::App& app, SoakOptions& o) {
  app.add_option("--bin", o.bin_dir, "folder with sphield-layout and sphield-solve")->required();
  app.add_option("--seeds", o.seed_files, "seed case files (TOML) to mutate")->required();
  app.add_option("-o,--output", o.out_dir, "work folder (defects are kept under OUT/defects/)")
      ->required();
  app.add_option("--layout-runs", o.layout_runs,
                 "mutated cases through sphield-layout (default 10000)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--solve-runs", o.solve_runs,
                 "mutated cases through sphield-solve --max-steps 5 (default 2000)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--jobs", o.jobs, "parallel children, one thread each (default 2)")
      ->check(CLI::Range(1, 64));
  app.add_option("--seed", o.seed, "random seed (default 1)");
  app.add_option("--layout-timeout", o.layout_timeout, "seconds (default 60)")
      ->check(CLI::PositiveNumber);
  app.add_option("--solve-timeout", o.solve_timeout, "seconds (default 120)")
      ->check(CLI::PositiveNumber);
  app.add_option("--memory", o.memory_gib, "address-space cap per child, GiB (default 4)")
      ->check(CLI::PositiveNumber);
  app.add_option(
         "--max-particles", o.max_particles,
         "case.max_particles given to both binaries with --set (default 200000): a legal but large "
         "case is refused at once instead of running into the time-out; 0 keeps the case's own "
         "limit")
      ->check(CLI::NonNegativeNumber);
}

/// The soak's runs: run i mutates a seed case (seeded by the soak's seed and i) and feeds it to
/// sphield-layout (the first layout_runs) or to sphield-layout then sphield-solve.
class Soak {
 public:
  Soak(const SoakOptions& options, fs::path bin, fs::path out,
       std::vector<std::pair<fs::path, std::string>> seeds)
      : o_(options),
        bin_(std::move(bin)),
        out_(std::move(out)),
        seeds_(std::move(seeds)),
        memory_(static_cast<std::size_t>(options.memory_gib * (1ull << 30))),
        total_(options.layout_runs + options.solve_runs) {
    if (o_.max_particles > 0)
      limit_ = {"--set", fmt::format("case.max_particles={}", o_.max_particles)};
  }

  [[nodiscard]] long total() const { return total_; }
  [[nodiscard]] const Tally& tally() const { return tally_; }

  void run(long i) {
    Mutator m{std::mt19937_64(o_.seed * 1000003ull + static_cast<std::uint64_t>(i)), {}};
    const auto& [seed_path, seed_text] = seeds_[m.pick(seeds_.size())];
    auto lines = split_lines(seed_text);
    const std::size_t count = m.chance(0.6) ? 1 : m.chance(0.6) ? 2 : 3 + m.pick(2);
    for (std::size_t k = 0; k < count; ++k) m.mutate(lines);
    const fs::path dir = out_ / "work" / std::to_string(i);
    fs::create_directories(dir);
    // A case reads its materials from SPHIELD_MATERIALS and meshes relative to itself: the
    // mutated case sits in its own folder, the seed's name kept for the messages.
    write_text(dir / "case.toml", join_lines(lines));
    Verdict v = i >= o_.layout_runs ? layout_then_solve(dir, m, seed_text) : layout_only(dir);
    if (!v.defect.empty()) keep_defect(i, dir, seed_path, v, m.applied);
    std::error_code ec;
    fs::remove_all(dir, ec);
    count_outcome(v);
  }

 private:
  struct Verdict {
    std::string defect, step = "layout";
    Outcome outcome;
  };

  [[nodiscard]] std::vector<std::string> layout_command(const char* case_file) const {
    std::vector<std::string> cmd = {(bin_ / "sphield-layout").string(), case_file, "-o",
                                    "layout.h5", "--quiet"};
    cmd.insert(cmd.end(), limit_.begin(), limit_.end());
    return cmd;
  }

  Verdict layout_only(const fs::path& dir) const {
    Verdict v;
    v.outcome = run_child(layout_command("case.toml"), dir, o_.layout_timeout, memory_);
    v.defect = judge(v.outcome, false);
    return v;
  }

  // Half the solves run on the mutated case's own layout, half on the seed's layout (a case
  // that contradicts its layout must be refused, not run).
  Verdict layout_then_solve(const fs::path& dir, Mutator& m, const std::string& seed_text) const {
    const bool own_layout = m.chance(0.5);
    if (!own_layout) write_text(dir / "seed.toml", seed_text);
    Verdict v;
    v.outcome = run_child(layout_command(own_layout ? "case.toml" : "seed.toml"), dir,
                          o_.layout_timeout, memory_);
    v.defect = judge(v.outcome, false);
    if (!v.defect.empty() || v.outcome.exit_code != 0) return v;
    v.step = "solve";
    std::vector<std::string> solve_cmd = {(bin_ / "sphield-solve").string(),
                                          "case.toml",
                                          "--layout",
                                          "layout.h5",
                                          "-o",
                                          "run",
                                          "--max-steps",
                                          "5",
                                          "--threads",
                                          "1",
                                          "--quiet",
                                          "--no-vtk"};
    solve_cmd.insert(solve_cmd.end(), limit_.begin(), limit_.end());
    v.outcome = run_child(solve_cmd, dir, o_.solve_timeout, memory_);
    v.defect = judge(v.outcome, true);
    return v;
  }

  void keep_defect(long i, const fs::path& dir, const fs::path& seed_path, const Verdict& v,
                   const std::vector<std::string>& mutations) const {
    const fs::path keep = out_ / "defects" / std::to_string(i);
    fs::create_directories(keep);
    for (const char* f : {"case.toml", "seed.toml", "stderr.txt"})
      if (fs::exists(dir / f))
        fs::copy_file(dir / f, keep / f, fs::copy_options::overwrite_existing);
    std::string applied;
    for (const auto& a : mutations) applied += a + "\n";
    write_text(keep / "what.txt", fmt::format("seed {}\nstep {}\ndefect {}\nmutations:\n{}",
                                              seed_path.string(), v.step, v.defect, applied));
  }

  void count_outcome(const Verdict& v) {
    const std::string key = v.defect.empty()
                                ? fmt::format("{} exit {}", v.step, v.outcome.exit_code)
                                : fmt::format("{} DEFECT: {}", v.step, v.defect);
    std::lock_guard lock(tally_.m);
    ++tally_.by_outcome[key];
    if (!v.defect.empty()) ++tally_.defects;
    ++tally_.done;
    if (tally_.done % 100 == 0 || tally_.done == total_) {
      const double t =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      std::fprintf(
          stderr, "soak: %ld / %ld runs, %ld defects, %.0f s (ETA %.0f s)\n", tally_.done, total_,
          tally_.defects, t,
          t / static_cast<double>(tally_.done) * static_cast<double>(total_ - tally_.done));
    }
  }

  const SoakOptions& o_;
  fs::path bin_, out_;
  std::vector<std::pair<fs::path, std::string>> seeds_;
  std::size_t memory_;
  long total_;
  std::vector<std::string> limit_;
  Tally tally_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// OUT/soak.json: the run count, the defects and every outcome's count; the table on stdout.
void write_summary(const fs::path& out, long total, const Tally& tally, double wall) {
  std::string json = "{\n  \"runs\": " + std::to_string(total) +
                     ",\n  \"defects\": " + std::to_string(tally.defects) +
                     fmt::format(",\n  \"wall_seconds\": {:.1f},\n  \"outcomes\": {{", wall);
  bool first = true;
  for (const auto& [k, n] : tally.by_outcome) {
    std::printf("%8ld  %s\n", n, k.c_str());
    json += fmt::format("{}\n    \"{}\": {}", first ? "" : ",", k, n);
    first = false;
  }
  json += "\n  }\n}\n";
  write_text(out / "soak.json", json);
  std::printf("soak: %ld runs in %.0f s, %ld defects (kept in %s)\n", total, wall, tally.defects,
              (out / "defects").c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "sphield-soak: mutated case files through sphield-layout and sphield-solve; counts "
      "signals, time-outs and messages that break the one-line-error contract"};
  SoakOptions options;
  add_options(app, options);
  CLI11_PARSE(app, argc, argv);

  const fs::path bin = fs::absolute(options.bin_dir), out = fs::absolute(options.out_dir);
  for (const char* b : {"sphield-layout", "sphield-solve"}) {
    if (!fs::exists(bin / b)) {
      std::fprintf(stderr, "error: --bin %s: no %s there\n", bin.c_str(), b);
      return 2;
    }
  }
  std::vector<std::pair<fs::path, std::string>> seeds;
  for (const auto& f : options.seed_files) {
    if (!fs::is_regular_file(f)) {
      std::fprintf(stderr, "error: --seeds %s: not a file\n", f.c_str());
      return 2;
    }
    seeds.emplace_back(fs::absolute(f), read_text(f));
  }
  fs::create_directories(out / "work");
  fs::create_directories(out / "defects");
  const auto start = std::chrono::steady_clock::now();
  Soak soak(options, bin, out, std::move(seeds));
  std::atomic<long> next{0};
  std::vector<std::thread> workers;
  for (int w = 0; w < options.jobs; ++w)
    workers.emplace_back([&] {
      for (long i = next++; i < soak.total(); i = next++) soak.run(i);
    });
  for (auto& w : workers) w.join();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_summary(out, soak.total(), soak.tally(), wall);
  return soak.tally().defects == 0 ? 0 : 1;
}
