#include "studies/study_driver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "studies/detail/driver_support.hpp"
#include "studies/overlay.hpp"
#include "studies/process.hpp"

namespace sphield::studies {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double rad_to_deg = 180.0 / std::numbers::pi;

std::string failure_mode_default(Verdict v) {
  return v == Verdict::perforated ? "perforation" : (v == Verdict::failed ? "" : "none");
}

/// One (velocity, angle): a ballistic-limit search, or the grid's fixed diameters.
class Point {
 public:
  Point(const StudyDefinition& study, double velocity_m_s, double angle_rad)
      : velocity_(velocity_m_s),
        angle_(angle_rad),
        ble_(study.ble_diameter(velocity_m_s, angle_rad)) {
    if (study.mode == StudyMode::grid) {
      grid_ = study.diameters_m;
    } else {
      search_.emplace(study.search, ble_);
    }
  }

  [[nodiscard]] std::vector<double> next_round() {
    if (search_) return search_->next_round();
    if (!grid_started_) {
      grid_started_ = true;
      grid_pending_ = grid_;
      return grid_pending_;
    }
    return grid_pending_;
  }

  void record(double d, Verdict v, const std::string& failure_mode) {
    if (search_) {
      search_->record(d, v, failure_mode);
      return;
    }
    const auto it = std::find(grid_pending_.begin(), grid_pending_.end(), d);
    if (it == grid_pending_.end()) throw std::logic_error("grid: diameter recorded twice");
    grid_pending_.erase(it);
    grid_runs_.push_back({d, v, failure_mode, 0});
  }

  [[nodiscard]] bool finished() const {
    return search_ ? search_->finished() : (grid_started_ && grid_pending_.empty());
  }
  [[nodiscard]] int remaining_estimate() const {
    if (search_) return search_->estimated_remaining_runs();
    return grid_started_ ? static_cast<int>(grid_pending_.size()) : static_cast<int>(grid_.size());
  }
  [[nodiscard]] double velocity() const { return velocity_; }
  [[nodiscard]] double angle() const { return angle_; }

  [[nodiscard]] PointOutcome outcome() const {
    PointOutcome o;
    o.velocity_m_s = velocity_;
    o.angle_rad = angle_;
    o.ble_diameter_m = ble_;
    const std::vector<SearchRun>& runs = search_ ? search_->runs() : grid_runs_;
    o.bracket = bracket_of(runs);
    o.inversions = inversions_of(runs);
    o.rounds = search_ ? search_->rounds() : (grid_started_ ? 1 : 0);
    o.status = search_ ? std::string(to_string(search_->status()))
                       : std::string(finished() ? "grid" : "running");
    o.run_ids = run_ids;
    return o;
  }

  std::vector<std::string> run_ids;

 private:
  double velocity_, angle_, ble_;
  std::optional<BallisticLimitSearch> search_;
  std::vector<double> grid_, grid_pending_;
  std::vector<SearchRun> grid_runs_;
  bool grid_started_ = false;
};

}  // namespace

std::vector<CaseSpec> first_round(const StudyDefinition& study) {
  std::vector<CaseSpec> specs;
  for (double v : study.velocities_m_s) {
    for (double a : study.angles_rad) {
      Point p(study, v, a);
      for (double d : p.next_round()) {
        specs.push_back({case_id(v, a, d), d, v, a, study.case_overrides_for(d, v, a), {}, 0});
      }
    }
  }
  return specs;
}

std::string curve_csv(const StudyOutcome& outcome) {
  std::string out =
      "velocity_m_s,angle_deg,critical_diameter_m,lower_m,upper_m,runs,ble_diameter_m\n";
  auto opt = [](const std::optional<double>& v) {
    return v ? fmt::format("{}", *v) : std::string();
  };
  for (const auto& p : outcome.points) {
    const std::optional<double> ble =
        std::isfinite(p.ble_diameter_m) ? std::optional(p.ble_diameter_m) : std::nullopt;
    out += fmt::format("{},{},{},{},{},{},{}\n", p.velocity_m_s, p.angle_rad * rad_to_deg,
                       opt(p.bracket.critical_diameter_m()), opt(p.bracket.lower_m),
                       opt(p.bracket.upper_m), p.run_ids.size(), opt(ble));
  }
  return out;
}

namespace {

/// study.json's ble.parameters: every input of the BLE as the starting bracket evaluated it,
/// {name: {value, unit, description}} (SI), the projectile density included.
nlohmann::json ble_parameters_json(const StudyDefinition& study) {
  nlohmann::json out = nlohmann::json::object();
  out["projectile_density"] = {{"value", study.projectile_density_kg_m3},
                               {"unit", "kg/m^3"},
                               {"description", "rho_p, projectile density"}};
  for (const BleParameter& p : ble_parameters(study.ble)) {
    out[p.name] = {{"value", p.value}, {"unit", p.unit}, {"description", p.description}};
  }
  return out;
}

/// study.json's ble.validity: the domain and regime boundaries of the BLE (ble.hpp), with the
/// boundaries in impact velocity at each of the study's angles.
nlohmann::json ble_validity_json(const StudyDefinition& study) {
  const BleValidity v = ble_validity(study.ble);
  nlohmann::json at_angles = nlohmann::json::array();
  for (double a : study.angles_rad) {
    const auto [ballistic, hyper] = regime_boundaries(study.ble, a);
    at_angles.push_back({{"angle_deg", a * rad_to_deg},
                         {"ballistic_max_m_s", ballistic},
                         {"hypervelocity_min_m_s", hyper}});
  }
  return {{"velocity_measure", v.velocity_measure},
          {"min_velocity_m_s", v.min_velocity_m_s},
          {"max_angle_deg", v.max_angle_deg},
          {"angle_cutoff_deg",
           v.angle_cutoff_deg ? nlohmann::json(*v.angle_cutoff_deg) : nlohmann::json()},
          {"ballistic_max_m_s", v.ballistic_max_m_s},
          {"hypervelocity_min_m_s", v.hypervelocity_min_m_s},
          {"boundaries", v.boundaries},
          {"limits", "V > min_velocity_m_s and |angle| < max_angle_deg, both exclusive"},
          {"at_angles", at_angles}};
}

}  // namespace

namespace {

nlohmann::json search_json(const SearchSettings& s) {
  return {{"relative_tolerance", s.relative_tolerance},
          {"lower_factor", s.lower_factor},
          {"upper_factor", s.upper_factor},
          {"widening_factor", s.widening_factor},
          {"max_runs", s.max_runs},
          {"diameters_per_round", s.diameters_per_round},
          {"min_diameter_m", s.min_diameter_m},
          {"max_diameter_m",
           std::isfinite(s.max_diameter_m) ? nlohmann::json(s.max_diameter_m) : nlohmann::json()},
          {"converged_when", "(upper - lower) <= relative_tolerance * sqrt(lower * upper)"}};
}

nlohmann::json ble_json(const StudyDefinition& study) {
  nlohmann::json j = {
      {"model", study.has_ble ? nlohmann::json(ble_name(study.ble)) : nlohmann::json()},
      {"source", study.has_ble ? nlohmann::json(ble_source(study.ble)) : nlohmann::json()},
      {"projectile_density_kg_m3", study.projectile_density_kg_m3},
      {"shield",
       {{"bumper_thickness_m", study.shield.bumper_thickness_m},
        {"bumper_density_kg_m3", study.shield.bumper_density_kg_m3},
        {"intermediate_areal_density_kg_m2", study.shield.intermediate_areal_density_kg_m2},
        {"standoff_m", study.shield.standoff_m},
        {"rear_wall_thickness_m", study.shield.rear_wall_thickness_m},
        {"rear_wall_density_kg_m3", study.shield.rear_wall_density_kg_m3},
        {"rear_wall_yield_pa", study.shield.rear_wall_yield_pa}}}};
  j["parameters"] = study.has_ble ? ble_parameters_json(study) : nlohmann::json();
  j["validity"] = study.has_ble ? ble_validity_json(study) : nlohmann::json();
  return j;
}

nlohmann::json point_json(const StudyDefinition& study, const PointOutcome& p) {
  nlohmann::json inv = nlohmann::json::array();
  for (const auto& i : p.inversions) {
    inv.push_back({{"perforated_diameter_m", i.perforated_diameter_m},
                   {"not_perforated_diameter_m", i.not_perforated_diameter_m}});
  }
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json();
  };
  return {{"velocity_m_s", p.velocity_m_s},
          {"angle_deg", p.angle_rad * rad_to_deg},
          {"ble_diameter_m", study.has_ble ? nlohmann::json(p.ble_diameter_m) : nlohmann::json()},
          {"ble_regime", study.has_ble ? nlohmann::json(std::string(to_string(
                                             regime(study.ble, p.velocity_m_s, p.angle_rad))))
                                       : nlohmann::json()},
          {"status", p.status},
          {"critical_diameter_m", opt(p.bracket.critical_diameter_m())},
          {"lower_m", opt(p.bracket.lower_m)},
          {"upper_m", opt(p.bracket.upper_m)},
          {"relative_width", opt(p.bracket.relative_width())},
          {"rounds", p.rounds},
          {"runs", p.run_ids.size()},
          {"non_monotonic", !p.inversions.empty()},
          {"inversions", inv},
          {"run_ids", p.run_ids}};
}

}  // namespace

nlohmann::json study_json(const StudyDefinition& study, const StudyOutcome& outcome,
                          const DriverOptions& options) {
  nlohmann::json j;
  j["name"] = study.name;
  j["sphield_version"] = core::sphield_version();
  j["git_revision"] = core::git_revision();
  j["study_file"] = study.source.string();
  j["case_file"] = study.case_file.string();
  j["mode"] = to_string(study.mode);
  j["velocities_m_s"] = study.velocities_m_s;
  std::vector<double> angles_deg;
  for (double a : study.angles_rad) angles_deg.push_back(a * rad_to_deg);
  j["angles_deg"] = angles_deg;
  j["resolution"] = {{"rule", to_string(study.resolution)},
                     {"particles_across_projectile", study.particles_across_projectile},
                     {"base_spacing_m", study.base_case.spacing_m}};
  j["case_set"] = study.case_overrides;
  j["executor"] = options.executor_description;
  if (study.mode == StudyMode::bisection) j["search"] = search_json(study.search);
  j["critical_diameter_rule"] =
      "geometric mid of the final bracket, sqrt(lower * upper); lower = largest diameter that held "
      "below "
      "upper = smallest diameter that perforated (failure = perforation or detached spall)";
  j["ble"] = ble_json(study);
  nlohmann::json points = nlohmann::json::array();
  bool any_inversion = false;
  for (const auto& p : outcome.points) {
    any_inversion = any_inversion || !p.inversions.empty();
    points.push_back(point_json(study, p));
  }
  j["points"] = points;
  j["non_monotonic"] = any_inversion;
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : outcome.runs) runs.push_back(to_json(r));
  j["runs"] = runs;
  j["totals"] = {{"runs", outcome.runs.size()},
                 {"kept_from_earlier", outcome.kept},
                 {"ran_now", outcome.ran},
                 {"failed", outcome.failed},
                 {"wall_seconds", outcome.wall_seconds}};
  if (study.overlay) {
    std::vector<CurvePoint> curve;
    for (const auto& p : outcome.points)
      curve.push_back({p.velocity_m_s, p.angle_rad, p.bracket.critical_diameter_m()});
    std::vector<SkippedShot> skipped;
    const std::vector<TestShot> shots = read_test_shots(study.overlay->csv, &skipped);
    j["overlay"] = overlay_json(study, shots, skipped, outcome.runs, curve);
  }
  return j;
}

namespace {

/// Claims OUT/ for this study: a resumed study must have the same case definition and sweep.
void prepare_study_directory(const fs::path& out, const StudyDefinition& study) {
  const fs::path definition_file = out / "case-definition.txt";
  const std::string definition = study.case_definition();
  if (fs::exists(definition_file)) {
    if (detail::read_text(definition_file) != definition) {
      throw core::InputError(core::input_error_text(
          definition_file.string(), 0, "", "",
          "this directory holds runs of another case definition (base case, case_set or resolution "
          "changed); use a new output directory"));
    }
  } else {
    write_file_atomically(definition_file, definition);
  }
  // Nor another study's velocities, angles or diameters: its curve would replace this one's.
  const fs::path sweep_file = out / "sweep-definition.txt";
  const std::string sweep = study.sweep_definition();
  if (fs::exists(sweep_file)) {
    if (const std::string recorded = detail::read_text(sweep_file); recorded != sweep) {
      auto one_line = [](std::string text) {
        while (!text.empty() && text.back() == '\n') text.pop_back();
        std::replace(text.begin(), text.end(), '\n', ';');
        return text;
      };
      throw core::InputError(core::input_error_text(
          sweep_file.string(), 0, "", "",
          "this directory holds another study's sweep (" + one_line(recorded) + ", now " +
              one_line(sweep) + "); its curve would be replaced: use a new output directory"));
    }
  } else {
    write_file_atomically(sweep_file, sweep);
  }
  write_file_atomically(out / "study.toml", study.resolved_toml);
}

/// One study's points, the cases in flight, and the outputs rewritten as results arrive.
class StudyRun {
 public:
  StudyRun(const StudyDefinition& study, Executor& executor, const DriverOptions& options)
      : study_(study), executor_(executor), options_(options), out_(options.output_directory) {
    for (double v : study.velocities_m_s) {
      for (double a : study.angles_rad) points_.emplace_back(study, v, a);
    }
  }

  StudyOutcome run() {
    log_start();
    for (std::size_t i = 0; i < points_.size(); ++i) advance(i);
    write_outputs();
    progress();
    auto last_progress = Clock::now();
    while (!pending_.empty()) {
      const std::vector<CaseResult> results = executor_.collect(std::chrono::milliseconds(500));
      for (const CaseResult& r : results) take_result(r);
      if (!results.empty()) write_outputs();
      const auto now = Clock::now();
      if (!results.empty() || std::chrono::duration<double>(now - last_progress).count() >=
                                  options_.progress_interval_s) {
        progress();
        last_progress = now;
      }
    }
    write_outputs();
    log_end();
    return outcome_;
  }

 private:
  struct Pending {
    std::size_t point;
    double diameter;
  };

  void accept(std::size_t pi, double d, const CaseResult& r) {
    points_[pi].record(d, r.verdict,
                       r.failure_mode.empty() ? failure_mode_default(r.verdict) : r.failure_mode);
    outcome_.runs.push_back(r);
    if (r.verdict == Verdict::failed) ++outcome_.failed;
  }

  // Submits the point's next round; rounds whose cases are all finished already are taken
  // from their result.json files at once.
  void advance(std::size_t pi) {
    Point& p = points_[pi];
    while (true) {
      const std::vector<double> round = p.next_round();  // the open round, or a new one
      if (round.empty()) return;                         // the point is finished
      bool submitted = false;
      for (double d : round) {
        const std::string id = case_id(p.velocity(), p.angle(), d);
        if (pending_.contains(id)) {
          submitted = true;
          continue;
        }
        if (std::find(p.run_ids.begin(), p.run_ids.end(), id) == p.run_ids.end())
          p.run_ids.push_back(id);
        std::optional<CaseResult> stored = load_result(out_, id);
        if (stored && !(options_.retry_failed && stored->verdict == Verdict::failed)) {
          ++outcome_.kept;
          accept(pi, d, *stored);
          continue;
        }
        pending_[id] = {pi, d};
        executor_.submit({id,
                          d,
                          p.velocity(),
                          p.angle(),
                          study_.case_overrides_for(d, p.velocity(), p.angle()),
                          {},
                          0});
        submitted = true;
      }
      if (submitted) return;
    }
  }

  void take_result(const CaseResult& r) {
    const auto it = pending_.find(r.id);
    if (it == pending_.end())
      throw std::logic_error("study: result for a case that was not submitted: " + r.id);
    const Pending pd = it->second;
    pending_.erase(it);
    store_result(out_, r);
    ++outcome_.ran;
    ++session_cases_;
    session_case_seconds_ += r.wall_seconds;
    if (options_.log != nullptr) {
      *options_.log << fmt::format(
          "  {} {}{}{} ({:.1f} s{})\n", r.id, to_string(r.verdict),
          r.failure_mode.empty() || r.verdict == Verdict::failed ? "" : " / " + r.failure_mode,
          r.message.empty() ? "" : ": " + r.message, r.wall_seconds,
          r.attempts > 1 ? fmt::format(", attempt {}", r.attempts) : "");
    }
    accept(pd.point, pd.diameter, r);
    advance(pd.point);
  }

  void write_outputs() {
    outcome_.points.clear();
    for (const auto& p : points_) outcome_.points.push_back(p.outcome());
    outcome_.wall_seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    write_file_atomically(out_ / "curve.csv", curve_csv(outcome_));
    write_file_atomically(out_ / "study.json",
                          study_json(study_, outcome_, options_).dump(2) + "\n");
  }

  void log_start() const {
    if (options_.log == nullptr) return;
    *options_.log << fmt::format(
        "study {}: {} point(s) ({} velocities x {} angles), mode {}, {}, {} diameter(s) per round, "
        "output {}\n",
        study_.name, points_.size(), study_.velocities_m_s.size(), study_.angles_rad.size(),
        to_string(study_.mode), executor_.describe(), study_.search.diameters_per_round,
        out_.string());
  }

  void progress() const {
    if (options_.log == nullptr) return;
    int remaining = 0;
    for (const auto& p : points_) remaining += p.remaining_estimate();
    remaining = std::max(remaining, executor_.running() + executor_.queued());
    const double mean = session_cases_ > 0 ? session_case_seconds_ / session_cases_ : NAN;
    const double eta = mean * remaining / std::max(1, executor_.slots());
    const auto finished =
        std::count_if(points_.begin(), points_.end(), [](const Point& p) { return p.finished(); });
    *options_.log << fmt::format(
                         "study {}: {} done ({} kept, {} failed), {} running, {} queued; points "
                         "{}/{} finished; ETA ~{}\n",
                         study_.name, outcome_.runs.size(), outcome_.kept, outcome_.failed,
                         executor_.running(), executor_.queued(), finished, points_.size(),
                         pending_.empty() ? std::string("0s") : detail::duration_text(eta))
                  << std::flush;
  }

  void log_end() const {
    if (options_.log == nullptr) return;
    *options_.log << fmt::format(
        "study {}: finished, {} runs ({} kept, {} run now, {} failed) in {}; curve in {}\n",
        study_.name, outcome_.runs.size(), outcome_.kept, outcome_.ran, outcome_.failed,
        detail::duration_text(outcome_.wall_seconds), (out_ / "curve.csv").string());
  }

  const StudyDefinition& study_;
  Executor& executor_;
  const DriverOptions& options_;
  fs::path out_;
  Clock::time_point start_ = Clock::now();
  std::vector<Point> points_;
  StudyOutcome outcome_;
  std::map<std::string, Pending> pending_;
  double session_case_seconds_ = 0;
  int session_cases_ = 0;
};

}  // namespace

StudyOutcome run_study(const StudyDefinition& study, Executor& executor,
                       const DriverOptions& options) {
  const fs::path out = options.output_directory;
  fs::create_directories(out / "cases");
  const detail::DirectoryLock lock(out, "sphield-study");
  prepare_study_directory(out, study);
  return StudyRun(study, executor, options).run();
}

}  // namespace sphield::studies
