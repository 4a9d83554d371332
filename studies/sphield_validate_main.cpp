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

}  // namespace

int main(int argc, char** argv) {
  st::MpiSession mpi(argc, argv);
  const bool coordinator = mpi.rank() == 0;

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
      "resumes with the same command."};
  std::string tests_csv, output_dir;
  std::optional<int> workers, threads_per_case, max_shots;
  std::vector<std::string> overrides, series;
  std::string min_velocity = "0 m/s", max_velocity, max_standoff, after_arrival = "10 us";
  std::optional<double> near_limit;
  st::ValidationSettings settings;
  bool oblique = false, dry_run = false, retry_failed = false;
  double progress_interval = 15;
  app.add_option("TESTS", tests_csv, "test database (CSV, header row + units row)")->required();
  app.add_option("-o,--output", output_dir,
                 "validation directory (created; resumed if it holds this validation)")
      ->required();
  app.add_option("--workers", workers, "local worker processes (default 1; under mpirun the ranks)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--threads-per-case", threads_per_case,
                 "solver threads per case (default max(1, cores / workers))")
      ->check(CLI::Range(1, 4096));
  app.add_option("--set", overrides,
                 "KEY=VALUE override of every shot's case (TOML path, e.g. "
                 "solver.artificial_stress=false); repeatable");
  app.add_option("--bumper-particles", settings.bumper_particles,
                 "resolution: particles through the bumper (spacing = min(bumper, rear wall, "
                 "projectile diameter) / N; "
                 "default 4)")
      ->check(CLI::Range(1, 200));
  app.add_option("--transit-factor", settings.transit_factor,
                 "end time = factor x (projectile to rear face of the rear wall) / (v cos angle) + "
                 "after-arrival "
                 "(default 1.3)")
      ->check(CLI::Range(0.5, 20.0));
  app.add_option("--after-arrival", after_arrival, "time added to the transit (default \"10 us\")");
  app.add_option("--min-velocity", min_velocity,
                 "keep shots at or above this speed (e.g. \"2.5 km/s\")");
  app.add_option("--max-velocity", max_velocity,
                 "keep shots at or below this speed (e.g. \"7.5 km/s\")");
  app.add_flag("--oblique", oblique,
               "also oblique shots, run in 3-D (expensive; default: normal incidence only)");
  app.add_option("--near-limit", near_limit, "keep shots with |d / d_c(BLE) - 1| < F")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--max-standoff", max_standoff,
                 "keep shots whose standoff is at most this (e.g. \"16 cm\")");
  app.add_option("--series", series, "keep this test series (the source column); repeatable");
  app.add_option("--max-shots", max_shots, "the first N shots that pass the filters (file order)")
      ->check(CLI::Range(1, 1000000));
  std::optional<double> max_particles;
  app.add_option("--max-particles", max_particles,
                 "skip shots whose layout would hold more particles (estimate)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--dry-run", dry_run, "print the planned shots and the skipped ones, run nothing");
  app.add_flag("--retry-failed", retry_failed, "rerun shots whose stored run gave no verdict");
  app.add_option("--progress-interval", progress_interval,
                 "seconds between progress lines (default 15)")
      ->check(CLI::PositiveNumber);
  app.set_version_flag(
      "--version", fmt::format("sphield-validate {} ({})", SPHIELD_VERSION, SPHIELD_GIT_REVISION));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return coordinator ? app.exit(e) : 0;
  } catch (const CLI::CallForVersion& e) {
    return coordinator ? app.exit(e) : 0;
  } catch (const CLI::ParseError& e) {
    if (coordinator)
      std::cerr << "error: " << sphield::core::one_line(e.what()) << " (see --help)\n";
    return 2;
  }

  st::ValidationFilters filters;
  std::vector<st::PlannedShot> plan;
  std::vector<st::SkippedShot> skipped;
  try {
    settings.after_arrival_s =
        quantity_option("--after-arrival", after_arrival, core::QuantityKind::time);
    if (settings.after_arrival_s < 0)
      throw core::InputError("option --after-arrival = '" + after_arrival + "': must be >= 0");
    settings.case_set = overrides;
    filters.min_velocity_m_s =
        quantity_option("--min-velocity", min_velocity, core::QuantityKind::velocity);
    if (!max_velocity.empty()) {
      filters.max_velocity_m_s =
          quantity_option("--max-velocity", max_velocity, core::QuantityKind::velocity);
    }
    if (!max_standoff.empty()) {
      filters.max_standoff_m =
          quantity_option("--max-standoff", max_standoff, core::QuantityKind::length);
    }
    filters.oblique = oblique;
    filters.near_limit = near_limit;
    filters.series = std::set<std::string>(series.begin(), series.end());
    if (max_shots) filters.max_shots = static_cast<std::size_t>(*max_shots);
    filters.max_particles = max_particles;
    const auto shots = st::read_whipple_shots(tests_csv, &skipped);
    plan = st::plan_validation(shots, filters, settings, &skipped);
  } catch (const core::InputError& e) {
    if (coordinator) std::cerr << "error: " << sphield::core::one_line(e.what()) << "\n";
    return 2;
  }
  if (dry_run) {
    if (coordinator) print_plan(plan, skipped);
    return 0;
  }

  const int n_workers = workers ? *workers : (mpi.distributed() ? mpi.size() : 1);
  st::RunnerConfig config;
  config.study_directory = fs::absolute(output_dir).lexically_normal();
  config.after_arrival_s = settings.after_arrival_s;
  config.threads = st::case_threads(threads_per_case, mpi, n_workers);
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
    options.tests_csv = fs::absolute(tests_csv).lexically_normal();
    options.retry_failed = retry_failed;
    options.log = &std::cerr;
    options.progress_interval_s = progress_interval;
    const st::ValidationOutcome o =
        st::run_validation(plan, skipped, settings, filters, *executor, options);
    const nlohmann::json j = st::validation_json(o, settings, filters, options.tests_csv);
    std::cerr << fmt::format(
        "validate: finished {} shots in {:.0f} s: simulation right on {}/{} ({:.0f} %, {} "
        "undecided), BLE on {}/{} "
        "({:.0f} %); {}\n",
        o.plan.size(), o.wall_seconds, j["simulation"]["right"].get<int>(),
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
