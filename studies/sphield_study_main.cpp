// sphield-study STUDY.toml -o STUDY/ [--workers N] [--set KEY=VALUE]... [--dry-run]
// Ballistic limit curves by sweep and bisection over many layout -> solve -> post runs, on
// local worker processes or, under mpirun, on MPI ranks. See studies/study_driver.hpp.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/cli_main.hpp"
#include "core/input_error.hpp"
#include "studies/case_runner.hpp"
#include "studies/executor.hpp"
#include "studies/mpi_executor.hpp"
#include "studies/process.hpp"
#include "studies/study_driver.hpp"
#include "studies/study_file.hpp"

namespace st = sphield::studies;
namespace fs = std::filesystem;

namespace {

constexpr double rad_to_deg = 180.0 / std::numbers::pi;

void print_plan(const st::StudyDefinition& study, const st::RunnerConfig& config, int workers,
                bool toolchain_found, const std::string& toolchain_error) {
  std::cout << fmt::format("study {} ({}), base case {}\n", study.name, st::to_string(study.mode),
                           study.case_file.string());
  if (study.has_ble) {
    std::cout << fmt::format("BLE {}: {}\n", st::ble_name(study.ble), st::ble_source(study.ble));
  } else {
    std::cout << "no BLE (grid study without [study.ble])\n";
  }
  std::cout << fmt::format(
      "{} worker(s), {} thread(s) per case, {} diameter(s) per round, resolution {}\n", workers,
      config.threads, study.search.diameters_per_round, st::to_string(study.resolution));
  std::cout << "velocity_m_s,angle_deg,ble_diameter_m\n";
  for (double v : study.velocities_m_s) {
    for (double a : study.angles_rad) {
      const double d = study.ble_diameter(v, a);
      std::cout << fmt::format("{},{},{}\n", v, a * rad_to_deg,
                               study.has_ble ? fmt::format("{}", d) : std::string());
    }
  }
  if (!toolchain_found) std::cout << "toolchain: " << toolchain_error << "\n";
  std::cout << "first round:\n";
  for (const auto& spec : st::first_round(study)) {
    const st::CaseCommands c = st::case_commands(spec, config);
    std::cout << fmt::format("  cases/{}/\n    {}\n    {}\n    {}\n", spec.id,
                             st::command_line(config.toolchain.layout, c.layout),
                             st::command_line(config.toolchain.solve, c.solve),
                             st::command_line(config.toolchain.post, c.post));
  }
}

struct StudyCommand {
  std::string study_file;
  std::string output_dir;
  std::optional<int> workers;
  std::optional<int> threads_per_case;
  std::vector<std::string> overrides;
  bool dry_run = false;
  bool retry_failed = false;
  double progress_interval = 15;
};

// Runs the study on local workers or MPI ranks. A failure here has cases running: they die with
// their worker threads (PR_SET_PDEATHSIG) when the process ends at once.
int execute(st::MpiSession& mpi, const StudyCommand& o, const st::StudyDefinition& study,
            const st::RunnerConfig& config, int n_workers) {
  try {
    st::DriverOptions options;
    options.output_directory = config.study_directory;
    options.retry_failed = o.retry_failed;
    options.log = &std::cerr;
    options.progress_interval_s = o.progress_interval;
    std::optional<st::LocalExecutor> local;
    std::optional<st::MpiExecutor> distributed;
    st::Executor* executor = nullptr;
    if (mpi.distributed()) {
      executor = &distributed.emplace(mpi, config);
    } else {
      executor = &local.emplace(n_workers, config);
    }
    options.executor_description = executor->describe();
    const st::StudyOutcome outcome = st::run_study(study, *executor, options);
    return outcome.failed > 0 ? 1 : 0;
  } catch (const sphield::core::InputError& e) {
    std::cerr << "error: " << sphield::core::one_line(e.what()) << "\n";
    if (mpi.distributed()) mpi.abort(2);
    std::fflush(nullptr);
    std::_Exit(2);  // running cases die with their worker threads (PR_SET_PDEATHSIG)
  } catch (const std::exception& e) {
    std::cerr << "error: " << sphield::core::one_line(e.what()) << "\n";
    if (mpi.distributed()) mpi.abort(1);
    std::fflush(nullptr);
    std::_Exit(1);
  }
}

// What a study command does after its command line is read.
int run(st::MpiSession& mpi, const StudyCommand& o) {
  const bool coordinator = mpi.rank() == 0;
  // Every rank reads the same file and fails the same way (an InputError: exit 2 on each).
  st::StudyDefinition study = st::read_study(o.study_file, o.overrides);
  const int n_workers = o.workers       ? *o.workers
                        : study.workers ? *study.workers
                                        : (mpi.distributed() ? mpi.size() : 1);
  if (!study.diameters_per_round_given) study.search.diameters_per_round = n_workers;

  st::RunnerConfig config;
  config.study_directory = fs::absolute(o.output_dir).lexically_normal();
  config.case_file = study.case_file;
  if (study.base_case.layers.size() >= 2)
    config.rear_wall_front_m = study.base_case.layers.back().front_m;
  config.after_arrival_s = study.timing == st::TimingRule::transit
                               ? study.after_arrival_s
                               : 0.2 * study.base_case.end_time_s;
  config.threads = st::case_threads(o.threads_per_case, mpi, n_workers);
  std::string toolchain_error;
  bool toolchain_found = true;
  try {
    config.toolchain = st::Toolchain::locate();
  } catch (const std::exception& e) {
    toolchain_found = false;
    toolchain_error = e.what();
    config.toolchain = {"sphield-layout", "sphield-solve", "sphield-post"};  // names for --dry-run
  }
  if (o.dry_run) {
    if (coordinator)
      print_plan(study, config, mpi.distributed() ? mpi.size() : n_workers, toolchain_found,
                 toolchain_error);
    return 0;
  }
  if (!toolchain_found) {
    if (coordinator) std::cerr << "error: " << toolchain_error << "\n";
    return 2;
  }

  if (mpi.distributed() && !coordinator) {
    st::run_mpi_worker(mpi, config);
    return 0;
  }
  return execute(mpi, o, study, config, n_workers);
}

}  // namespace

int main(int argc, char** argv) {
  st::MpiSession mpi(argc, argv);
  const sphield::core::MainSettings settings{.print = mpi.rank() == 0};
  CLI::App app{
      "sphield-study: ballistic limit curves by sweep and bisection over sphield-layout -> "
      "sphield-solve -> sphield-post runs, on local worker processes or MPI ranks (mpirun). "
      "A killed study resumes with the same command.",
      "sphield-study"};
  StudyCommand o;
  app.add_option("STUDY", o.study_file, "study file (TOML)")->required();
  app.add_option("-o,--output", o.output_dir,
                 "study directory (created; resumed if it holds this study)")
      ->required();
  app.add_option("--workers", o.workers,
                 "local worker processes, and diameters per bisection round unless the "
                 "study sets study.bisection.diameters_per_round (default: study.workers, "
                 "else 1; under mpirun the number of ranks)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--threads-per-case", o.threads_per_case,
                 "solver threads per case (default max(1, cores / workers))")
      ->check(CLI::Range(1, 4096));
  app.add_option("--set", o.overrides,
                 "KEY=VALUE override of the study file (TOML path, e.g. "
                 "study.bisection.relative_tolerance=0.02); repeatable");
  app.add_flag("--dry-run", o.dry_run,
               "print the plan and the first round's commands, run nothing");
  app.add_flag("--retry-failed", o.retry_failed, "rerun cases whose stored verdict is 'failed'");
  app.add_option("--progress-interval", o.progress_interval,
                 "seconds between progress lines (default 15)")
      ->check(CLI::PositiveNumber);
  sphield::core::add_version_flag(app);
  return sphield::core::run_main(
      app, argc, argv, [&] { return run(mpi, o); }, settings);
}
