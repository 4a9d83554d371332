#include "solver/run_output.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/input_error.hpp"
#include "core/layout_fingerprint.hpp"
#include "core/particle_file.hpp"
#include "geometry/vtu_writer.hpp"
#include "solver/simulation.hpp"

namespace sphield::solver {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

void write_json_atomic(const fs::path& file, const nlohmann::json& j) {
  core::write_file_atomically(file, j.dump(2) + "\n");
}

// ---- run directory ----------------------------------------------------------------------------

/// What sphield-solve and sphield-post write in a run directory (and their temporary files).
bool is_run_output(const fs::path& entry) {
  static const char* const names[] = {"summary.json",  "snapshots", "vtk", "particles.pvd",
                                      "checkpoint.h5", "post.json", "post"};
  const std::string name = entry.filename().string();
  for (const char* n : names) {
    if (name == n) return true;
  }
  return entry.extension() == ".tmp";
}

std::vector<fs::path> entries_of(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) out.push_back(e.path());
  if (ec)
    throw core::IoError(
        fmt::format("{}: cannot list the run directory: {}", dir.string(), ec.message()));
  std::sort(out.begin(), out.end());
  return out;
}

std::string some_names(const std::vector<fs::path>& entries) {
  std::string out;
  for (std::size_t k = 0; k < entries.size() && k < 4; ++k) {
    out += (k ? ", " : "") + entries[k].filename().string();
  }
  if (entries.size() > 4) out += fmt::format(" and {} more", entries.size() - 4);
  return out;
}

bool same_directory(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  const bool same =
      fs::equivalent(a.empty() ? fs::path(".") : a, b.empty() ? fs::path(".") : b, ec);
  return !ec && same;
}

/// Whether file lies in folder dir or below it.
bool inside(const fs::path& file, const fs::path& dir) {
  std::error_code ec;
  const fs::path f = fs::weakly_canonical(fs::absolute(file, ec), ec);
  const fs::path d = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  const auto [end, rest] = std::mismatch(d.begin(), d.end(), f.begin(), f.end());
  (void)rest;
  return end == d.end();
}

/// Makes dir ready for the run (see run_output.hpp). Returns true when a restart continues in
/// the checkpoint's own folder.
bool prepare_run_directory(const fs::path& dir, const RunOptions& opt) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw core::InputError(core::input_error_text("", 0, "-o", dir.string(), "is not a directory"));
  }
  const auto entries = entries_of(dir);
  const bool own_folder = opt.restart && same_directory(opt.restart->parent_path(), dir);
  if (!entries.empty() && !(own_folder && !opt.overwrite)) {
    if (!opt.overwrite) {
      throw core::InputError(fmt::format(
          "{}: the run directory is not empty (it holds {}); a run directory holds one run: pass "
          "--overwrite to replace it, --restart {} to continue its run, or choose another "
          "directory",
          dir.string(), some_names(entries), (dir / "checkpoint.h5").string()));
    }
    std::vector<fs::path> foreign;
    for (const auto& e : entries) {
      if (!is_run_output(e)) foreign.push_back(e);
    }
    if (!foreign.empty()) {
      throw core::InputError(fmt::format(
          "{}: --overwrite removes only what sphield-solve and sphield-post write, and this folder "
          "also holds {}; choose another directory",
          dir.string(), some_names(foreign)));
    }
    if (opt.restart && inside(*opt.restart, dir)) {
      throw core::InputError(
          fmt::format("{}: --overwrite would remove the run that --restart {} "
                      "continues; restart without --overwrite",
                      dir.string(), opt.restart->string()));
    }
    for (const auto& e : entries) {
      fs::remove_all(e, ec);
      if (ec)
        throw core::IoError(
            fmt::format("{}: cannot remove {}: {}", dir.string(), e.string(), ec.message()));
    }
  }
  fs::create_directories(dir, ec);
  if (ec)
    throw core::IoError(
        fmt::format("{}: cannot create the run directory: {}", dir.string(), ec.message()));
  return own_folder;
}

/// Removes RUN/snapshots/NNNNNN.h5 and RUN/vtk/NNNNNN.vtu from index `first` on: what a run
/// wrote after the checkpoint it is restarted from (they are written again).
void remove_snapshots_from(const fs::path& dir, long first) {
  for (const char* sub : {"snapshots", "vtk"}) {
    for (const auto& e : entries_of(dir / sub)) {
      const std::string stem = e.stem().string();
      if (stem.size() != 6 || stem.find_first_not_of("0123456789") != std::string::npos) continue;
      if (std::stol(stem) < first) continue;
      std::error_code ec;
      fs::remove(e, ec);
      if (ec)
        throw core::IoError(
            fmt::format("{}: cannot remove {}: {}", dir.string(), e.string(), ec.message()));
    }
  }
}

// ---- identities kept in run_info (doubles: 64-bit values as two exact 32-bit halves) ----------

void put_u64(std::map<std::string, double>& info, const std::string& key, std::uint64_t v) {
  info[key + "_hi"] = static_cast<double>(v >> 32);
  info[key + "_lo"] = static_cast<double>(v & 0xffffffffULL);
}

std::optional<std::uint64_t> get_u64(const std::map<std::string, double>& info,
                                     const std::string& key) {
  const auto hi = info.find(key + "_hi");
  const auto lo = info.find(key + "_lo");
  if (hi == info.end() || lo == info.end()) return std::nullopt;
  return (static_cast<std::uint64_t>(hi->second) << 32) | static_cast<std::uint64_t>(lo->second);
}

std::uint64_t hash_value(const std::string& hash) {
  return std::stoull(hash.substr(hash.find(':') + 1), nullptr, 16);
}

std::string hex(std::uint64_t v) { return fmt::format("{:016x}", v); }

std::uint64_t new_run_id() {
  std::random_device device;
  std::uint64_t id = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  id ^= static_cast<std::uint64_t>(Clock::now().time_since_epoch().count());
  return id;
}

/// A restart must run the case its checkpoint was made from (for the layout keys).
void check_checkpoint_matches_case(const core::Case& c, const Simulation& sim,
                                   const fs::path& checkpoint) {
  const auto stored = get_u64(sim.run_info, "layout_fingerprint");
  if (!stored || !get_u64(sim.run_info, "run_id")) {
    throw core::InputError(
        fmt::format("{}: the checkpoint carries no layout fingerprint (written by an "
                    "older sphield-solve); rerun the case from its layout",
                    checkpoint.string()));
  }
  const auto ours = core::layout_fingerprint(c);
  if (hash_value(ours.hash) == *stored) return;
  std::string keys;
  try {
    const auto run_case =
        core::read_case_text(sim.snapshot().case_toml, checkpoint, {}, c.materials_dir);
    for (const auto& d :
         core::fingerprint_differences(ours, core::layout_fingerprint(run_case), "checkpoint")) {
      keys += (keys.empty() ? "" : ", ") + d;
    }
  } catch (const std::exception&) {
    // the checkpoint's case text no longer reads: name the fingerprints only
  }
  if (keys.empty())
    keys = fmt::format("layout fingerprint {} (checkpoint: fnv1a64:{})", ours.hash, hex(*stored));
  throw core::InputError(
      fmt::format("{}: the case differs from the one checkpoint {} was run with: {}; "
                  "restart with the run's own case (only case.end_time, solver "
                  "and output settings may change)",
                  c.source.string(), checkpoint.string(), keys));
}

std::string human_time(double s) {
  if (s >= 1e-3) return fmt::format("{:.4g} ms", s * 1e3);
  if (s >= 1e-6) return fmt::format("{:.4g} us", s * 1e6);
  return fmt::format("{:.4g} ns", s * 1e9);
}

std::string human_wall(double s) {
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

}  // namespace

void check_layout_matches_case(const core::Case& c, const fs::path& layout_file,
                               const std::map<std::string, std::string>& layout_text) {
  const auto hash = layout_text.find("layout_fingerprint");
  if (hash == layout_text.end()) {
    throw core::InputError(
        fmt::format("{}: the layout carries no layout_fingerprint (made by an older "
                    "sphield-layout); remake it with sphield-layout {}",
                    layout_file.string(), c.source.string()));
  }
  const auto ours = core::layout_fingerprint(c);
  if (ours.hash == hash->second) return;
  const auto keys = layout_text.find("layout_keys");
  std::string differences;
  if (keys != layout_text.end()) {
    for (const auto& d : core::fingerprint_differences(
             ours, core::LayoutFingerprint::from_text(keys->second), "layout")) {
      differences += (differences.empty() ? "" : ", ") + d;
    }
  }
  if (differences.empty())
    differences = fmt::format("layout fingerprint {} (layout: {})", ours.hash, hash->second);
  throw core::InputError(
      fmt::format("{}: the case does not match layout {}: {}; remake the layout from "
                  "this case (same --set) or solve the case it was made from",
                  c.source.string(), layout_file.string(), differences));
}

namespace {

void check_run_options(const core::ParticleSet* layout, const RunOptions& opt) {
  if (opt.threads < 0 || opt.threads > max_threads) {
    throw core::InputError(core::input_error_text("", 0, "--threads", std::to_string(opt.threads),
                                                  fmt::format("must be in [1, {}]", max_threads)));
  }
  if (opt.max_steps && *opt.max_steps < 1) {
    throw core::InputError(core::input_error_text("", 0, "--max-steps", "0", "must be >= 1"));
  }
  if (!opt.restart && layout == nullptr)
    throw std::invalid_argument("run_case: no layout and no restart");
}

/// Snapshots fall at k * every; a restart must keep the interval (end_time may grow), and its
/// checkpoint must lie before the end time.
void check_restart_timing(const core::Case& c, const Simulation& sim, const fs::path& restart) {
  const double every = c.output.snapshot_every_s;
  const double end = c.end_time_s;
  const auto it = sim.run_info.find("snapshot_every_s");
  if (it != sim.run_info.end() && it->second != every) {
    throw core::InputError(
        fmt::format("{}: output.snapshot_every = {:g} s differs from the checkpoint's {:g} s; "
                    "restart with the same snapshot interval",
                    restart.string(), every, it->second));
  }
  const auto next = sim.run_info.find("next_snapshot");
  const double next_snapshot = next == sim.run_info.end() ? 0.0 : next->second;
  if (std::min(end, next_snapshot * every) < sim.time() - 1e-12 * every) {
    throw core::InputError(fmt::format(
        "{}: snapshot {} at output.snapshot_every = {:g} s lies before the checkpoint's "
        "t = {:g} s; restart with the run's own snapshot interval",
        restart.string(), next_snapshot, every, sim.time()));
  }
  if (sim.time() >= end) {
    throw core::InputError(
        fmt::format("{}: the checkpoint is at t = {:g} s, not before case.end_time = {:g} s; "
                    "raise case.end_time to continue the run",
                    restart.string(), sim.time(), end));
  }
}

/// A new run's bookkeeping, saved with its checkpoints: its id, the layout's fingerprint, the
/// initial energy and momentum (for the conservation figures) and the output counters.
void start_run_info(const core::Case& c, Simulation& sim) {
  put_u64(sim.run_info, "run_id", new_run_id());
  put_u64(sim.run_info, "layout_fingerprint", hash_value(core::layout_fingerprint(c).hash));
  const auto e0 = sim.energy();
  const Vec3 p0 = sim.momentum();
  sim.run_info["initial_energy_j"] = e0.total();
  sim.run_info["initial_momentum_x"] = p0(0);
  sim.run_info["initial_momentum_y"] = p0(1);
  sim.run_info["initial_momentum_z"] = p0(2);
  sim.run_info["next_snapshot"] = 0;
  sim.run_info["wall_seconds"] = 0;
}

/// One sphield-solve run into its directory: the time loop, the snapshots and checkpoints,
/// summary.json and the progress lines.
class RunWriter {
 public:
  RunWriter(const core::Case& c, const RunOptions& opt, Simulation& sim, int threads)
      : c_(c),
        opt_(opt),
        sim_(sim),
        dir_(opt.output_dir),
        threads_(threads),
        every_(c.output.snapshot_every_s),
        end_(c.end_time_s),
        tiny_(1e-12 * std::max(c.end_time_s, c.output.snapshot_every_s)),
        run_id_(hex(*get_u64(sim.run_info, "run_id"))),
        wall_before_(sim.run_info["wall_seconds"]),
        start_steps_(sim.steps()) {
    snapshot_options_.root_text["run_id"] = run_id_;
    sim_.run_info["snapshot_every_s"] = every_;
    for (double k = 0; k < sim_.run_info["next_snapshot"]; ++k)
      pvd_.emplace_back(snapshot_time(k),
                        fs::path("vtk") / fmt::format("{:06d}.vtu", static_cast<int>(k)));
    if (c.solver.stop_when_settled && opt.settle_judge) {
      monitor_.emplace(settle_rules(c), opt.settle_judge);
    } else if (c.solver.stop_when_settled) {
      std::fprintf(stderr,
                   "sphield-solve: warning: solver.stop_when_settled is set but this build has "
                   "no verdict monitor (built without the post-processor); the run goes on to "
                   "case.end_time\n");
    }
  }

  RunResult run() {
    if (!opt_.restart) write_outputs(true, false);
    auto last_progress = Clock::now();
    std::uint64_t local_steps = 0;
    std::optional<std::string> settled;
    while (sim_.time() < end_ - tiny_) {
      if (opt_.max_steps && local_steps >= *opt_.max_steps) break;
      const double next_out = snapshot_time(sim_.run_info["next_snapshot"]);
      sim_.step(next_out - sim_.time());
      ++local_steps;
      const bool snapshot_due = sim_.time() >= next_out - tiny_;
      // No check at the end time itself: the run ends there anyway ("end_time").
      const bool check_due =
          monitor_ && sim_.time() < end_ - tiny_ && monitor_->due(sim_.time(), sim_.run_info);
      if (local_steps % 5 == 0 || snapshot_due || check_due) {
        if (auto problem = sim_.health()) return stop_unstable(*problem);
      }
      if (snapshot_due || check_due) {
        settled = write_outputs(snapshot_due, check_due);
        if (settled) break;
      }
      if (!opt_.quiet &&
          std::chrono::duration<double>(Clock::now() - last_progress).count() > 2.0) {
        last_progress = Clock::now();
        print_progress();
      }
    }
    RunResult result;
    result.completed = settled || sim_.time() >= end_ - tiny_;
    result.status = result.completed ? "completed" : "stopped";
    result.stop_reason = settled ? *settled : result.completed ? "end_time" : "max_steps";
    result.steps = sim_.steps();
    result.simulated_time_s = sim_.time();
    result.wall_seconds = wall_now();
    // Stopped early (max_steps): the last snapshot's checkpoint is the restart point.
    write_summary(result.status, result.stop_reason);
    return result;
  }

 private:
  [[nodiscard]] double snapshot_time(double k) const { return std::min(end_, k * every_); }
  [[nodiscard]] double wall_now() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

  /// The run went unstable: summary.json says why, the last good snapshot and checkpoint stay.
  RunResult stop_unstable(const std::string& problem) {
    RunResult result;
    result.status = "failed: " + problem;
    result.steps = sim_.steps();
    result.simulated_time_s = sim_.time();
    result.stop_reason = "unstable";
    result.wall_seconds = wall_now();
    write_summary(result.status, result.stop_reason);
    std::fprintf(stderr,
                 "sphield-solve: run unstable: %s; last good snapshot and checkpoint kept in %s\n",
                 problem.c_str(), dir_.c_str());
    return result;
  }

  void print_progress() const {
    const double frac = sim_.time() / end_;
    const double elapsed = wall_now();
    const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0.0;
    std::fprintf(stderr, "step %llu  t = %s / %s  dt = %s  %.0f%%  ETA %s\n",
                 static_cast<unsigned long long>(sim_.steps()), human_time(sim_.time()).c_str(),
                 human_time(end_).c_str(), human_time(sim_.dt_next()).c_str(), 100 * frac,
                 human_wall(eta).c_str());
  }

  void write_summary(const std::string& status, const std::string& stop_reason) {
    const auto eb = sim_.energy();
    const Vec3 p = sim_.momentum();
    const double e0 = sim_.run_info["initial_energy_j"];
    const double wall = wall_now();
    const double steps_here = static_cast<double>(sim_.steps() - start_steps_);
    nlohmann::json j;
    j["particles"] = sim_.size();
    j["steps"] = sim_.steps();
    j["simulated_time_s"] = sim_.time();
    j["wall_seconds"] = wall_before_ + wall;
    j["threads"] = threads_;
    j["threads_at_end"] = sim_.team_size();
    j["thread_probes"] = sim_.thread_probes();
    j["thread_switches"] = sim_.thread_switches();
    j["particle_steps_per_second"] =
        wall > 0 ? steps_here * static_cast<double>(sim_.size()) / wall : 0.0;
    j["mean_neighbours"] = sim_.mean_neighbours();
    // solver.skip_resting_bodies: particle-steps of resting bodies, left out of the pair passes
    // (this invocation).
    j["resting_particle_steps"] = sim_.resting_particle_steps();
    j["dimension"] = core::to_string(c_.dimension);
    j["energy"] = {{"initial_j", e0},
                   {"final_j", eb.total()},
                   {"kinetic_j", eb.kinetic},
                   {"internal_j", eb.internal},
                   {"relative_error", e0 != 0 ? (eb.total() - e0) / std::abs(e0) : 0.0}};
    j["momentum"] = {{"initial_kg_m_s",
                      {sim_.run_info["initial_momentum_x"], sim_.run_info["initial_momentum_y"],
                       sim_.run_info["initial_momentum_z"]}},
                     {"final_kg_m_s", {p(0), p(1), p(2)}}};
    j["snapshots"] = static_cast<int>(sim_.run_info["next_snapshot"]);
    j["status"] = status;
    j["stop_reason"] = stop_reason;
    j["case"] = c_.name;
    j["run_id"] = run_id_;
    j["layout_fingerprint"] = "fnv1a64:" + hex(*get_u64(sim_.run_info, "layout_fingerprint"));
    j["sphield_version"] = core::sphield_version();
    j["git_revision"] = core::git_revision();
    write_json_atomic(dir_ / "summary.json", j);
  }

  /// At a snapshot time (snapshot_due) and at a verdict check (check_due): the snapshot, the
  /// check, and the checkpoint when one is due. A settled check makes this state the run's last
  /// snapshot (between two snapshot times if it falls there) and checkpoint, and is returned.
  std::optional<std::string> write_outputs(bool snapshot_due, bool check_due) {
    const auto snap = sim_.snapshot();
    if (snapshot_due) write_snapshot(snap);
    std::optional<std::string> settled;
    if (check_due) settled = check(snap);
    if (settled && !snapshot_due) write_snapshot(snap);
    if (!snapshot_due && !settled) return settled;
    // A checkpoint at the first and last snapshot and whenever output.checkpoint_every has
    // passed since the last one (0: at every snapshot).
    const double every_cp = c_.output.checkpoint_every_s;
    const auto last = sim_.run_info.find("last_checkpoint_s");
    const bool due = every_cp <= 0 || last == sim_.run_info.end() ||
                     sim_.time() >= last->second + every_cp * (1 - 1e-9) ||
                     sim_.time() >= end_ * (1 - 1e-12) || settled;
    if (due) {
      sim_.run_info["last_checkpoint_s"] = sim_.time();
      sim_.write_checkpoint(dir_ / "checkpoint.h5");
      sim_.request_resort();  // so that a restart from this checkpoint takes identical steps
    }
    return settled;
  }

  void write_snapshot(const core::ParticleSet& snap) {
    const int k = static_cast<int>(sim_.run_info["next_snapshot"]);
    core::write_particle_file(dir_ / "snapshots" / fmt::format("{:06d}.h5", k), snap,
                              snapshot_options_);
    if (opt_.write_vtk) {
      geometry::write_vtu(dir_ / "vtk" / fmt::format("{:06d}.vtu", k), snap);
      pvd_.emplace_back(sim_.time(), fs::path("vtk") / fmt::format("{:06d}.vtu", k));
      geometry::write_pvd(dir_ / "particles.pvd", pvd_);
    }
    sim_.run_info["next_snapshot"] = k + 1;
    sim_.run_info["wall_seconds"] = wall_before_ + wall_now();
  }

  /// One verdict check. A judge that fails (a state the post-processor refuses) turns the
  /// monitor off with a warning: the run then goes on to its end time.
  std::optional<std::string> check(const core::ParticleSet& snap) {
    try {
      auto settled = monitor_->check(snap, end_, sim_.run_info);
      if (!opt_.quiet) print_check(snap.time_s, settled);
      return settled;
    } catch (const std::exception& e) {
      std::fprintf(stderr,
                   "sphield-solve: warning: the verdict monitor cannot judge t = %s (%s); it is "
                   "off for the rest of the run, which goes on to case.end_time\n",
                   human_time(snap.time_s).c_str(), e.what());
      monitor_.reset();
      return std::nullopt;
    }
  }

  void print_check(double t, const std::optional<std::string>& settled) const {
    const SettleEvidence& e = monitor_->last();
    std::fprintf(stderr,
                 "check t = %s: rear wall %s, debris %s, dissipation %.6g J, intact %.6g kg, "
                 "loose %.3g m/s, incoming momentum %.3g of %.3g kg m/s%s%s\n",
                 human_time(t).c_str(), e.perforated ? "perforated" : "not perforated",
                 e.debris_at_rear_wall ? "at the rear wall" : "not at the rear wall",
                 e.rear_wall_dissipation_j, e.rear_wall_intact_mass_kg, e.loose_speed_m_s,
                 e.incoming_momentum_kg_m_s, e.arrived_momentum_kg_m_s, settled ? ": " : "",
                 settled ? settled->c_str() : "");
  }

  const core::Case& c_;
  const RunOptions& opt_;
  Simulation& sim_;
  fs::path dir_;
  int threads_;
  double every_, end_, tiny_;
  std::string run_id_;
  core::ParticleFileOptions snapshot_options_;
  std::vector<std::pair<double, fs::path>> pvd_;
  double wall_before_;
  std::uint64_t start_steps_;
  std::optional<VerdictMonitor> monitor_;
  Clock::time_point start_ = Clock::now();
};

}  // namespace

RunResult run_case(const core::Case& c, const core::ParticleSet* layout, const RunOptions& opt) {
  check_run_options(layout, opt);
  const fs::path dir = opt.output_dir;
  // Everything that reads input comes first: a refused run leaves the directory untouched.
  Simulation sim =
      opt.restart ? Simulation::from_checkpoint(c, *opt.restart) : Simulation(c, *layout);
  if (opt.restart) check_checkpoint_matches_case(c, sim, *opt.restart);
  const bool continues_in_place = prepare_run_directory(dir, opt);
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
  if (opt.adaptive_threads) sim.adapt_threads(threads);
  std::error_code dir_error;
  fs::create_directories(dir / "snapshots", dir_error);
  if (opt.write_vtk && !dir_error) fs::create_directories(dir / "vtk", dir_error);
  if (dir_error)
    throw core::IoError(
        fmt::format("{}: cannot create its folders: {}", dir.string(), dir_error.message()));
  if (opt.restart) {
    check_restart_timing(c, sim, *opt.restart);
  } else {
    start_run_info(c, sim);
  }
  if (continues_in_place) {
    // What the interrupted (or finished) run wrote after its checkpoint no longer holds: its
    // later snapshots and the summary of its end are written again.
    remove_snapshots_from(dir, static_cast<long>(sim.run_info["next_snapshot"]));
    std::error_code ec;
    fs::remove(dir / "summary.json", ec);
  }
  return RunWriter(c, opt, sim, threads).run();
}

}  // namespace sphield::solver
