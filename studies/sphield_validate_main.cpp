// sphield-validate TESTS.csv -o VAL/ [--workers N] [--set KEY=VALUE]... [filters]
// One case per test shot of a Whipple-shield test database, run through the study executor
// (local worker processes, or MPI ranks under mpirun), each simulated verdict set beside the
// test's and the Christiansen BLE's: VAL/validation.csv, VAL/validation.json (confusion
// matrices, share right by series and velocity regime). See studies/validation.hpp.
//
// Exit status: 0 every planned shot has a verdict; 1 some run gave no verdict ("undecided") or an
// I/O error; 2 bad input (options, the database, VAL/ holding another validation).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "core/cli_main.hpp"
#include "core/input_error.hpp"
#include "core/units.hpp"
#include "studies/case_runner.hpp"
#include "studies/executor.hpp"
#include "studies/mpi_executor.hpp"
#include "studies/process.hpp"
#include "studies/validation.hpp"

namespace st = sphield::studies;
namespace core = sphield::core;
namespace fs = std::filesystem;

namespace {

double quantity_option(const std::string& option, const std::string& text,
                       core::QuantityKind kind) {
  try {
    return core::parse_quantity(text, kind);
  } catch (const std::invalid_argument& e) {
    throw core::InputError(fmt::format("option {} = '{}': {}", option, text, e.what()));
  }
}

void print_plan(const std::vector<st::PlannedShot>& plan,
                const std::vector<st::SkippedShot>& skipped) {
  std::cout << "shot,series,velocity_m_s,angle_deg,diameter_m,test,d_over_dc_ble,spacing_m,end_"
               "time_s,particles,"
               "materials\n";
  for (const auto& p : plan) {
    std::cout << fmt::format("{},{},{},{},{:.6g},{},{:.3f},{:.4g},{:.4g},{:.3g},{} / {} / {}\n",
                             p.id, p.shot.series, p.shot.velocity_m_s,
                             p.shot.angle_rad * 180.0 / 3.141592653589793, p.shot.diameter_m,
                             p.shot.perforated ? "P" : "NP", p.shot.diameter_m / p.ble_diameter_m,
                             p.spacing_m, p.end_time_s, p.estimated_particles,
                             p.projectile_material, p.bumper_material, p.wall_material);
  }
  for (const auto& s : skipped)
    std::cout << fmt::format("skipped line {} {}: {}\n", s.line, s.id, s.reason);
  std::cout << fmt::format("{} shot(s) planned, {} skipped\n", plan.size(), skipped.size());
}

struct ValidateCommand {
  std::string tests_csv, output_dir;
  std::optional<int> workers, threads_per_case, max_shots;
  std::vector<std::string> overrides, series;
  std::string min_velocity = "0 m/s", max_velocity, max_standoff, after_arrival = "10 us";
  std::optional<double> near_limit, max_particles;
  st::ValidationSettings settings;
  bool oblique = false, dry_run = false, retry_failed = false;
  double progress_interval = 15;
};

// The validation's settings, filters and planned shots from the command line and the database.
struct Validation {
  st::ValidationSettings settings;
  st::ValidationFilters filters;
  std::vector<st::PlannedShot> plan;
  std::vector<st::SkippedShot> skipped;
};

Validation plan_shots(const ValidateCommand& o) {
  Validation v;
  v.settings = o.settings;
  v.settings.after_arrival_s =
      quantity_option("--after-arrival", o.after_arrival, core::QuantityKind::time);
  if (v.settings.after_arrival_s < 0)
    throw core::InputError("option --after-arrival = '" + o.after_arrival + "': must be >= 0");
  v.settings.case_set = o.overrides;
  v.filters.min_velocity_m_s =
      quantity_option("--min-velocity", o.min_velocity, core::QuantityKind::velocity);
  if (!o.max_velocity.empty()) {
    v.filters.max_velocity_m_s =
        quantity_option("--max-velocity", o.max_velocity, core::QuantityKind::velocity);
  }
  if (!o.max_standoff.empty()) {
    v.filters.max_standoff_m =
        quantity_option("--max-standoff", o.max_standoff, core::QuantityKind::length);
  }
  v.filters.oblique = o.oblique;
  v.filters.near_limit = o.near_limit;
  v.filters.series = std::set<std::string>(o.series.begin(), o.series.end());
  if (o.max_shots) v.filters.max_shots = static_cast<std::size_t>(*o.max_shots);
  v.filters.max_particles = o.max_particles;
  const auto shots = st::read_whipple_shots(o.tests_csv, &v.skipped);
  v.plan = st::plan_validation(shots, v.filters, v.settings, &v.skipped);
  return v;
}

// Runs the planned shots on local workers or MPI ranks. A failure here has cases running: they
// die with their worker threads (PR_SET_PDEATHSIG) when the process ends at once.
int execute(st::MpiSession& mpi, const ValidateCommand& o, const Validation& v,
            const st::RunnerConfig& config, int n_workers) {
  try {
    std::optional<st::LocalExecutor> local;
    std::optional<st::MpiExecutor> distributed;
    st::Executor* executor = nullptr;
    if (mpi.distributed()) {
      executor = &distributed.emplace(mpi, config);
    } else {
      executor = &local.emplace(n_workers, config);
    }
    st::ValidationRunOptions options;
    options.output_directory = config.study_directory;
    options.tests_csv = fs::absolute(o.tests_csv).lexically_normal();
    options.retry_failed = o.retry_failed;
    options.log = &std::cerr;
    options.progress_interval_s = o.progress_interval;
    const st::ValidationOutcome outcome =
        st::run_validation(v.plan, v.skipped, v.settings, v.filters, *executor, options);
    const nlohmann::json j = st::validation_json(outcome, v.settings, v.filters, options.tests_csv);
    std::cerr << fmt::format(
        "validate: finished {} shots in {:.0f} s: simulation right on {}/{} ({:.0f} %, {} "
        "undecided), BLE on {}/{} "
        "({:.0f} %); {}\n",
        outcome.plan.size(), outcome.wall_seconds, j["simulation"]["right"].get<int>(),
        j["simulation"]["shots"].get<int>(), 100 * j["simulation"]["share_right"].get<double>(),
        j["simulation"]["undecided"].get<int>(), j["ble"]["confusion"]["right"].get<int>(),
        j["ble"]["confusion"]["shots"].get<int>(),
        100 * j["ble"]["confusion"]["share_right"].get<double>(),
        (options.output_directory / "validation.json").string());
    return j["simulation"]["undecided"].get<int>() > 0 ? 1 : 0;
  } catch (const core::InputError& e) {
    std::cerr << "error: " << sphield::core::one_line(e.what()) << "\n";
    if (mpi.distributed()) mpi.abort(2);
    std::fflush(nullptr);
    std::_Exit(2);
  } catch (const std::exception& e) {
    std::cerr << "error: " << sphield::core::one_line(e.what()) << "\n";
    if (mpi.distributed()) mpi.abort(1);
    std::fflush(nullptr);
    std::_Exit(1);
  }
}

// What a validation command does after its command line is read.
int run(st::MpiSession& mpi, const ValidateCommand& o) {
  const bool coordinator = mpi.rank() == 0;
  const Validation v = plan_shots(o);  // an InputError: exit 2 on every rank
  if (o.dry_run) {
    if (coordinator) print_plan(v.plan, v.skipped);
    return 0;
  }

  const int n_workers = o.workers ? *o.workers : (mpi.distributed() ? mpi.size() : 1);
  st::RunnerConfig config;
  config.study_directory = fs::absolute(o.output_dir).lexically_normal();
  config.after_arrival_s = v.settings.after_arrival_s;
  config.threads = st::case_threads(o.threads_per_case, mpi, n_workers);
  try {
    config.toolchain = st::Toolchain::locate();
  } catch (const std::exception& e) {
    if (coordinator) std::cerr << "error: " << sphield::core::one_line(e.what()) << "\n";
    return 2;
  }
  if (mpi.distributed() && !coordinator) {
    st::run_mpi_worker(mpi, config);
    return 0;
  }
  return execute(mpi, o, v, config, n_workers);
}

}  // namespace

int main(int argc, char** argv) {
  st::MpiSession mpi(argc, argv);
  const core::MainSettings settings{.print = mpi.rank() == 0};
  CLI::App app{
      "sphield-validate: the simulation's verdicts against real test shots. One case per shot of a "
      "Whipple-shield test database (the pyBLOSSUM Whipple schema: source, shotID, proj_mat, "
      "proj_density, proj_diam, angle, velocity, bumper_mat, bumper_density, bumper_thick, "
      "standoff, "
      "wall_mat, wall_density, wall_yield, wall_thick, result), run as layout -> solve -> post on "
      "local "
      "worker processes or MPI ranks; writes VAL/validation.csv and VAL/validation.json (confusion "
      "matrices of the simulation and of the Christiansen BLE on the same shots). A killed "
      "validation "
      "resumes with the same command.",
      "sphield-validate"};
  ValidateCommand o;
  app.add_option("TESTS", o.tests_csv, "test database (CSV, header row + units row)")->required();
  app.add_option("-o,--output", o.output_dir,
                 "validation directory (created; resumed if it holds this validation)")
      ->required();
  app.add_option("--workers", o.workers,
                 "local worker processes (default 1; under mpirun the ranks)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--threads-per-case", o.threads_per_case,
                 "solver threads per case (default max(1, cores / workers))")
      ->check(CLI::Range(1, 4096));
  app.add_option("--set", o.overrides,
                 "KEY=VALUE override of every shot's case (TOML path, e.g. "
                 "solver.artificial_stress=false); repeatable");
  app.add_option("--bumper-particles", o.settings.bumper_particles,
                 "resolution: particles through the bumper (spacing = min(bumper, rear wall, "
                 "projectile diameter) / N; "
                 "default 4)")
      ->check(CLI::Range(1, 200));
  app.add_option("--transit-factor", o.settings.transit_factor,
                 "end time = factor x (projectile to rear face of the rear wall) / (v cos angle) + "
                 "after-arrival "
                 "(default 1.3)")
      ->check(CLI::Range(0.5, 20.0));
  app.add_option("--after-arrival", o.after_arrival,
                 "time added to the transit (default \"10 us\")");
  app.add_option("--min-velocity", o.min_velocity,
                 "keep shots at or above this speed (e.g. \"2.5 km/s\")");
  app.add_option("--max-velocity", o.max_velocity,
                 "keep shots at or below this speed (e.g. \"7.5 km/s\")");
  app.add_flag("--oblique", o.oblique,
               "also oblique shots, run in 3-D (expensive; default: normal incidence only)");
  app.add_option("--near-limit", o.near_limit, "keep shots with |d / d_c(BLE) - 1| < F")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--max-standoff", o.max_standoff,
                 "keep shots whose standoff is at most this (e.g. \"16 cm\")");
  app.add_option("--series", o.series, "keep this test series (the source column); repeatable");
  app.add_option("--max-shots", o.max_shots, "the first N shots that pass the filters (file order)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--max-particles", o.max_particles,
                 "skip shots whose layout would hold more particles (estimate)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--dry-run", o.dry_run, "print the planned shots and the skipped ones, run nothing");
  app.add_flag("--retry-failed", o.retry_failed, "rerun shots whose stored run gave no verdict");
  app.add_option("--progress-interval", o.progress_interval,
                 "seconds between progress lines (default 15)")
      ->check(CLI::PositiveNumber);
  core::add_version_flag(app);
  return core::run_main(
      app, argc, argv, [&] { return run(mpi, o); }, settings);
}
