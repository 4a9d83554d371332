// sphield-run CASE.toml -o RUN/ [--set KEY=VALUE]... [--threads N] [--no-report]
// One impact end to end: sphield-layout -> sphield-solve -> sphield-post (the study driver's case
// runner, studies/case_runner.hpp) and then sphield-report, each a child process. RUN/ has the
// layout of a study's cases/<id>/ (command.txt, layout.log, solve.log, post.log, layout.h5,
// run/, attempts, result.json) plus report.html, report.md, report_files/ and report.log, so
// `sphield-report RUN/` reports it again.
//
// Exit status: 0 a verdict and its report; 2 bad input (the case, the options, RUN/ not a
// folder this program may clear, a missing binary); 1 I/O (RUN/ or result.json cannot be
// written); 3 the run decided nothing (a binary failed, the debris had not reached the rear
// wall) or the report failed.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/case.hpp"
#include "core/cli_main.hpp"
#include "core/input_error.hpp"
#include "studies/ballistic_search.hpp"
#include "studies/case_runner.hpp"
#include "studies/executor.hpp"
#include "studies/process.hpp"

namespace st = sphield::studies;
namespace fs = std::filesystem;

namespace {

constexpr int exit_io = sphield::core::exit_failure;
constexpr int exit_input = sphield::core::exit_bad_input;
constexpr int exit_run_failed = 3;

// The last non-empty line of a log file ("" if none), for the progress relay.
std::string last_line(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff tail = std::min<std::streamoff>(size, 4096);
  in.seekg(size - tail);
  std::string text(static_cast<std::size_t>(tail), '\0');
  in.read(text.data(), tail);
  std::replace(text.begin(), text.end(), '\r', '\n');
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const auto start = text.find_last_of('\n');
  return start == std::string::npos ? text : text.substr(start + 1);
}

// Prints "  <stage>: <last log line>" every interval while a stage runs, when the line changed:
// sphield-solve's own progress lines, relayed from solve.log.
class ProgressRelay {
 public:
  ProgressRelay(double interval_s, bool enabled) : interval_(interval_s), enabled_(enabled) {
    if (enabled_) thread_ = std::thread([this] { loop(); });
  }
  ~ProgressRelay() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  ProgressRelay(const ProgressRelay&) = delete;
  ProgressRelay& operator=(const ProgressRelay&) = delete;

  void follow(const std::string& stage, const fs::path& log) {
    const std::lock_guard lock(mutex_);
    stage_ = stage;
    log_ = log;
    shown_.clear();
  }

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      wake_.wait_for(lock, std::chrono::duration<double>(interval_), [this] { return stop_; });
      if (stop_ || log_.empty()) continue;
      const std::string line = last_line(log_);
      if (!line.empty() && line != shown_) {
        fmt::print(stderr, "sphield-run:   {}: {}\n", stage_, line);
        shown_ = line;
      }
    }
  }

  double interval_;
  bool enabled_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::string stage_;
  fs::path log_;
  std::string shown_;
  std::thread thread_;
};

// RUN/ may be new, empty, or an earlier sphield-run's (it holds attempts): the case runner clears
// it. Anything else is refused rather than emptied.
void check_run_directory(const fs::path& run) {
  std::error_code ec;
  if (!fs::exists(run, ec)) return;
  if (!fs::is_directory(run, ec)) {
    throw sphield::core::InputError(
        fmt::format("-o '{}': exists and is not a folder", run.string()));
  }
  if (fs::is_empty(run, ec) || fs::is_regular_file(run / "attempts", ec)) return;
  throw sphield::core::InputError(
      fmt::format("-o '{}': a folder that is neither empty nor an earlier sphield-run's (it has no "
                  "'attempts' file); sphield-run clears its RUN/ folder, so give a new one",
                  run.string()));
}

struct RunCommand {
  std::string case_file;
  std::string output_dir;
  std::vector<std::string> overrides;
  std::optional<int> threads;
  bool no_report = false;
  bool no_render = false;
  bool dry_run = false;
  bool quiet = false;
  double progress_interval = 15;
};

void add_options(CLI::App& app, RunCommand& o) {
  app.add_option("CASE", o.case_file, "case file (TOML)")->required();
  app.add_option("-o,--output", o.output_dir,
                 "run folder (created; an earlier sphield-run's is cleared and run again)")
      ->required();
  app.add_option("--set", o.overrides,
                 "KEY=VALUE override of the case file (TOML path, e.g. case.spacing=\"0.5 mm\"); "
                 "repeatable");
  app.add_option("--threads", o.threads, "solver threads (default: all usable cores)")
      ->check(CLI::Range(1, 4096));
  app.add_flag("--no-report", o.no_report, "stop after sphield-post (no sphield-report)");
  app.add_flag("--no-render", o.no_render,
               "report without the VTK particle figures (no X server needed)");
  app.add_flag("--dry-run", o.dry_run, "print the commands, run nothing");
  app.add_option("--progress-interval", o.progress_interval,
                 "seconds between relayed progress lines of a running stage (default 15)")
      ->check(CLI::PositiveNumber);
  app.add_flag("-q,--quiet", o.quiet, "print only the verdict and errors");
}

// The one case of a run, as a study's case runner sees it.
struct RunPlan {
  sphield::core::Case the_case;
  fs::path run_dir;
  st::RunnerConfig config;
  st::CaseSpec spec;
  fs::path report_exe;
  std::vector<std::string> report_args;
};

// Reads the case and checks RUN/: bad input stops here, before anything is written.
RunPlan plan_run(const RunCommand& o) {
  RunPlan r;
  const fs::path case_path = fs::absolute(o.case_file).lexically_normal();
  r.the_case = sphield::core::read_case(case_path, o.overrides);
  r.run_dir = fs::absolute(o.output_dir).lexically_normal();
  check_run_directory(r.run_dir);

  st::RunnerConfig& config = r.config;
  config.case_file = case_path;
  config.case_directory = r.run_dir;
  config.study_directory = r.run_dir.parent_path();
  config.threads = o.threads ? *o.threads : st::usable_cores();
  // As a study with the case's timing: a "not perforated" run whose debris had not reached the
  // rear wall is continued (twice at most) to the debris' arrival plus 20 % of the end time.
  if (r.the_case.layers.size() >= 2) config.rear_wall_front_m = r.the_case.layers.back().front_m;
  config.after_arrival_s = 0.2 * r.the_case.end_time_s;

  r.spec.diameter_m = r.the_case.projectile.diameter_m;
  r.spec.velocity_m_s = r.the_case.projectile.velocity_m_s;
  r.spec.angle_rad = r.the_case.projectile.angle_rad;
  r.spec.id = st::case_id(r.spec.velocity_m_s, r.spec.angle_rad, r.spec.diameter_m);
  r.spec.overrides = o.overrides;
  r.report_args = {r.run_dir.string(), "-o", (r.run_dir / "report.html").string()};
  if (o.no_render) r.report_args.push_back("--no-render");
  return r;
}

void print_commands(const RunCommand& o, const RunPlan& r) {
  const st::CaseCommands c = st::case_commands(r.spec, r.config);
  std::cout << fmt::format("in {}/\n{}\n{}\n{}\n", r.run_dir.string(),
                           st::command_line(r.config.toolchain.layout, c.layout),
                           st::command_line(r.config.toolchain.solve, c.solve),
                           st::command_line(r.config.toolchain.post, c.post));
  if (!o.no_report) std::cout << st::command_line(r.report_exe, r.report_args) << "\n";
}

// sphield-report on RUN/; false when it failed (said on stderr).
bool report(const RunPlan& r) {
  r.config.on_stage("report", r.run_dir / "report.log");
  st::ProcessSpec p;
  p.executable = r.report_exe;
  p.arguments = r.report_args;
  p.working_directory = r.run_dir;
  p.log_file = r.run_dir / "report.log";
  const st::ProcessResult pr = st::run_process(p);
  if (pr.ok()) return true;
  std::cerr << fmt::format("error: sphield-report: {} (see {})\n", pr.describe(),
                           (r.run_dir / "report.log").string());
  return false;
}

// layout -> solve -> post (the case runner), result.json, then the report.
int execute(const RunCommand& o, RunPlan& r) {
  try {
    fs::create_directories(r.run_dir);
  } catch (const std::exception& e) {
    std::cerr << "error: cannot create " << r.run_dir.string() << ": "
              << sphield::core::one_line(e.what()) << "\n";
    return exit_io;
  }
  if (!o.quiet) {
    fmt::print(stderr, "sphield-run: {} ({}), {} thread(s), in {}\n", r.the_case.name, r.spec.id,
               r.config.threads, r.run_dir.string());
  }
  ProgressRelay relay(o.progress_interval, !o.quiet);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  r.config.on_stage = [&](const std::string& stage, const fs::path& log) {
    if (!o.quiet) {
      fmt::print(stderr, "sphield-run: [{:.0f} s] {} (log {})\n", elapsed(), stage, log.string());
    }
    relay.follow(stage, log);
  };

  const st::CaseResult result = st::run_case(r.spec, r.config);
  const fs::path result_file = r.run_dir / "result.json";
  try {
    st::write_file_atomically(result_file, st::to_json(result).dump(2) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "error: cannot write " << result_file.string() << ": "
              << sphield::core::one_line(e.what()) << "\n";
    return exit_io;
  }
  int status = 0;
  if (result.verdict == st::Verdict::failed) {
    std::cerr << "error: " << result.message << "\n";
    status = exit_run_failed;
  }
  // The report, also of a run that decided nothing (it says what is missing), when the solver
  // wrote something to report.
  std::error_code ec;
  const bool reportable = fs::is_regular_file(r.run_dir / "run" / "summary.json", ec);
  if (!o.no_report && reportable && !report(r)) status = exit_run_failed;
  relay.follow("", {});

  std::string verdict = std::string(st::to_string(result.verdict));
  if (result.verdict != st::Verdict::failed && !result.failure_mode.empty()) {
    verdict += " (" + result.failure_mode + ")";
  }
  std::cout << fmt::format("{}: {}, {:.0f} s{}\n", result_file.string(), verdict, elapsed(),
                           status == 0 && !o.no_report
                               ? "; report " + (r.run_dir / "report.html").string()
                               : std::string());
  return status;
}

int run(const RunCommand& o) {
  RunPlan r = plan_run(o);
  try {
    r.config.toolchain = st::Toolchain::locate();
    if (!o.no_report) r.report_exe = st::find_toolchain_binary("sphield-report");
  } catch (const std::exception& e) {
    std::cerr << "error: " << sphield::core::one_line(e.what()) << "\n";
    return exit_input;
  }
  if (o.dry_run) {
    print_commands(o, r);
    return 0;
  }
  return execute(o, r);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "sphield-run: one impact end to end: sphield-layout -> sphield-solve -> "
      "sphield-post -> sphield-report, in RUN/ laid out like a study's case "
      "(RUN/result.json holds the verdict, RUN/report.html the report)",
      "sphield-run"};
  sphield::core::add_version_flag(app);
  RunCommand o;
  add_options(app, o);
  return sphield::core::run_main(app, argc, argv, [&] { return run(o); });
}
