// sphield-validate's run: the shots through the study driver's executor, resumable
// (studies/validation.hpp).
#include "studies/validation.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <map>
#include <ostream>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "studies/detail/driver_support.hpp"
#include "studies/process.hpp"

namespace sphield::studies {
namespace fs = std::filesystem;
using core::InputError;
using Clock = std::chrono::steady_clock;

namespace {

/// Claims VAL/ for this validation: the definition must be the one VAL/ was started with, and
/// each shot's case file unchanged; then writes the missing case files.
void prepare_output_directory(const fs::path& out, const std::vector<PlannedShot>& plan,
                              const ValidationSettings& settings) {
  const fs::path definition_file = out / "validation-definition.txt";
  const std::string definition = validation_definition(settings);
  if (fs::exists(definition_file)) {
    if (detail::read_text(definition_file) != definition) {
      throw InputError(core::input_error_text(definition_file.string(), 0, "", "",
                                              "this directory holds a validation with other "
                                              "settings (bumper particles, timing or --set); "
                                              "use a new output directory"));
    }
  } else {
    core::write_file_atomically(definition_file, definition);
  }
  for (const PlannedShot& p : plan) {
    const fs::path file = out / "shots" / (p.id + ".toml");
    if (fs::exists(file) && detail::read_text(file) != p.case_toml) {
      throw InputError(
          core::input_error_text(file.string(), 0, "", "",
                                 "this shot's case differs from the one this directory was run "
                                 "with (another test database "
                                 "row under the same id?); use a new output directory"));
    }
  }
  for (const PlannedShot& p : plan) {
    const fs::path file = out / "shots" / (p.id + ".toml");
    if (!fs::exists(file)) core::write_file_atomically(file, p.case_toml);
  }
}

/// Takes each shot's stored result, or submits it to the executor; returns the submitted
/// shots by id (their index in the plan).
std::map<std::string, std::size_t> submit_shots(ValidationOutcome& o, const fs::path& out,
                                                const ValidationSettings& settings,
                                                Executor& executor, bool retry_failed) {
  std::map<std::string, std::size_t> pending;
  for (std::size_t i = 0; i < o.plan.size(); ++i) {
    const PlannedShot& p = o.plan[i];
    std::optional<CaseResult> stored = load_result(out, p.id);
    if (stored && !(retry_failed && stored->verdict == Verdict::failed)) {
      o.results[i] = std::move(stored);
      ++o.kept;
      continue;
    }
    CaseSpec spec;
    spec.id = p.id;
    spec.diameter_m = p.shot.diameter_m;
    spec.velocity_m_s = p.shot.velocity_m_s;
    spec.angle_rad = p.shot.angle_rad;
    spec.overrides = settings.case_set;
    spec.case_file = fs::absolute(out / "shots" / (p.id + ".toml"));
    spec.rear_wall_front_m = p.rear_wall_front_m;
    pending[p.id] = i;
    executor.submit(spec);
  }
  return pending;
}

/// The progress line: shots done, running and queued, right so far, and the time still to go.
void log_progress(std::ostream& log, const ValidationOutcome& o, std::size_t pending,
                  const Executor& executor, double case_seconds) {
  const int done = static_cast<int>(o.plan.size() - pending);
  int right = 0, decided = 0;
  for (std::size_t i = 0; i < o.plan.size(); ++i) {
    if (!o.results[i]) continue;
    const std::string v = simulated_verdict(*o.results[i]);
    if (v != "undecided") ++decided;
    if (v == verdict_word(o.plan[i].shot.perforated)) ++right;
  }
  const double mean = o.ran > 0 ? case_seconds / o.ran : NAN;
  const double eta = mean * static_cast<double>(pending) / std::max(1, executor.slots());
  log << fmt::format(
             "validate: {}/{} shots done ({} kept), {} running, {} queued; right so far {}/{} "
             "({} decided); ETA ~{}\n",
             done, o.plan.size(), o.kept, executor.running(), executor.queued(), right, done,
             decided, pending == 0 ? std::string("0s") : detail::duration_text(eta))
      << std::flush;
}

}  // namespace

ValidationOutcome run_validation(std::vector<PlannedShot> plan, std::vector<SkippedShot> skipped,
                                 const ValidationSettings& settings,
                                 const ValidationFilters& filters, Executor& executor,
                                 const ValidationRunOptions& options) {
  const auto start = Clock::now();
  const fs::path out = options.output_directory;
  fs::create_directories(out / "cases");
  fs::create_directories(out / "shots");
  const detail::DirectoryLock lock(out, "sphield-validate");
  prepare_output_directory(out, plan, settings);

  ValidationOutcome o;
  o.plan = std::move(plan);
  o.skipped = std::move(skipped);
  o.results.resize(o.plan.size());
  std::map<std::string, std::size_t> pending =
      submit_shots(o, out, settings, executor, options.retry_failed);
  auto write_outputs = [&] {
    o.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    core::write_file_atomically(out / "validation.csv", validation_csv(o));
    core::write_file_atomically(
        out / "validation.json",
        validation_json(o, settings, filters, options.tests_csv).dump(2) + "\n");
  };
  double case_seconds = 0;
  auto progress = [&] {
    if (options.log != nullptr)
      log_progress(*options.log, o, pending.size(), executor, case_seconds);
  };
  if (options.log != nullptr) {
    *options.log << fmt::format("validate: {} shot(s) planned, {} skipped, {}, output {}\n",
                                o.plan.size(), o.skipped.size(), executor.describe(), out.string());
  }
  write_outputs();
  progress();
  auto last_progress = Clock::now();
  while (!pending.empty()) {
    const std::vector<CaseResult> results = executor.collect(std::chrono::milliseconds(500));
    for (const CaseResult& r : results) {
      const auto it = pending.find(r.id);
      if (it == pending.end())
        throw std::logic_error("validate: result for a shot that was not submitted: " + r.id);
      const std::size_t i = it->second;
      pending.erase(it);
      store_result(out, r);
      o.results[i] = r;
      ++o.ran;
      case_seconds += r.wall_seconds;
      if (options.log != nullptr) {
        *options.log << fmt::format("  {} test {}, simulated {}{} ({:.1f} s)\n", r.id,
                                    verdict_word(o.plan[i].shot.perforated), simulated_verdict(r),
                                    r.message.empty() ? "" : ": " + r.message, r.wall_seconds);
      }
    }
    if (!results.empty()) write_outputs();
    const auto now = Clock::now();
    if (!results.empty() ||
        std::chrono::duration<double>(now - last_progress).count() >= options.progress_interval_s) {
      progress();
      last_progress = now;
    }
  }
  write_outputs();
  return o;
}

}  // namespace sphield::studies
