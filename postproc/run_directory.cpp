// Reading a run directory, analysing its snapshots, writing post.json and post/.
#include "postproc/run_directory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/atomic_file.hpp"
#include "core/case.hpp"
#include "core/input_error.hpp"
#include "core/particle_file.hpp"
#include "geometry/vtu_writer.hpp"
#include "postproc/damage_map.hpp"

namespace sphield::postproc {

namespace fs = std::filesystem;

std::vector<fs::path> list_snapshots(const fs::path& run_dir) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) {
    throw core::InputError(fmt::format("{}: not a run directory", run_dir.string()));
  }
  const fs::path dir = run_dir / "snapshots";
  std::vector<fs::path> files;
  if (fs::is_directory(dir, ec)) {
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.is_regular_file(ec) && entry.path().extension() == ".h5")
        files.push_back(entry.path());
    }
  }
  if (files.empty()) {
    throw core::InputError(
        fmt::format("{}: no snapshots (expected {}/NNNNNN.h5)", run_dir.string(), dir.string()));
  }
  std::sort(files.begin(), files.end());
  return files;
}

ShieldFrame frame_for_run(const ParticleSet& first, const fs::path& source,
                          std::vector<std::string>& warnings) {
  if (!first.case_toml.empty()) {
    try {
      const auto c = core::read_case_text(first.case_toml, source.string() + ":case_toml");
      return frame_from_case(c, first, &warnings);
    } catch (const std::exception& e) {
      warnings.push_back(
          fmt::format("case text unreadable ({}); layers taken from the particles", e.what()));
    }
  } else {
    warnings.push_back("snapshot carries no case text; layers taken from the particles");
  }
  return frame_from_particles(first);
}

namespace {

/// What summary.json says about the run that wrote the directory.
struct SummaryInfo {
  std::string status;                     // "" without summary.json
  std::string run_id;                     // "" when absent (older sphield-solve)
  std::optional<std::int64_t> snapshots;  // snapshots the run wrote (0 .. snapshots-1)
};

SummaryInfo read_summary(const fs::path& run_dir) {
  SummaryInfo info;
  std::ifstream in(run_dir / "summary.json");
  if (!in) return info;
  try {
    const auto j = nlohmann::json::parse(in);
    if (j.contains("status") && j["status"].is_string())
      info.status = j["status"].get<std::string>();
    if (j.contains("run_id") && j["run_id"].is_string())
      info.run_id = j["run_id"].get<std::string>();
    if (j.contains("snapshots") && j["snapshots"].is_number_integer()) {
      info.snapshots = j["snapshots"].get<std::int64_t>();
    }
  } catch (const std::exception&) {
    info.status = "summary.json unreadable";
  }
  return info;
}

/// The index NNNNNN of RUN/snapshots/NNNNNN.h5 (nothing for other names).
std::optional<std::int64_t> snapshot_index(const fs::path& file) {
  const std::string stem = file.stem().string();
  if (stem.empty() || stem.size() > 12 ||
      stem.find_first_not_of("0123456789") != std::string::npos) {
    return std::nullopt;
  }
  return std::stoll(stem);
}

/// Every snapshot must come from the run that summary.json names (or, without one, from the
/// run of the first snapshot): a leftover of an earlier run in the same folder would otherwise
/// change the verdict silently.
void check_snapshot_belongs(const fs::path& file, const std::map<std::string, std::string>& text,
                            const SummaryInfo& summary, std::optional<std::string>& expected) {
  const auto it = text.find("run_id");
  const std::string id = it == text.end() ? std::string() : it->second;
  if (summary.snapshots) {
    const auto index = snapshot_index(file);
    if (index && *index >= *summary.snapshots) {
      throw core::InputError(fmt::format(
          "{}: summary.json counts {} snapshot(s) of run {}, so this one is left from an earlier "
          "run "
          "in the same folder; rerun with sphield-solve --overwrite or remove it",
          file.string(), *summary.snapshots, summary.run_id.empty() ? "?" : summary.run_id));
    }
  }
  if (!expected) {
    expected = summary.run_id.empty() ? id : summary.run_id;
  }
  if (id != *expected) {
    throw core::InputError(
        fmt::format("{}: the snapshot belongs to run {}, not to run {} named by {}: a stale "
                    "snapshot of another "
                    "run; rerun with sphield-solve --overwrite or remove it",
                    file.string(), id.empty() ? "(none recorded)" : id,
                    expected->empty() ? "(none recorded)" : *expected,
                    summary.run_id.empty() ? "the first snapshot" : "summary.json"));
  }
}

}  // namespace

RunAnalysis analyse_run(
    const fs::path& run_dir, const PostOptions& options,
    const std::function<void(std::size_t, std::size_t, const SnapshotAnalysis&)>& progress) {
  check_options(options);
  const auto files = list_snapshots(run_dir);
  RunAnalysis run;
  const SummaryInfo summary = read_summary(run_dir);
  std::optional<std::string> run_id;
  run.info.solver_status = summary.status;
  if (!run.info.solver_status.empty() && run.info.solver_status != "completed") {
    run.info.warnings.push_back("solver status: " + run.info.solver_status);
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    std::map<std::string, std::string> text;
    ParticleSet ps = core::read_particle_file(files[k], &text);
    check_snapshot_belongs(files[k], text, summary, run_id);
    if (k == 0) run.frame = frame_for_run(ps, files[k], run.info.warnings);
    if (ps.dimension != run.frame.dimension) {
      throw core::InputError(fmt::format("{}: dimension {} differs from the first snapshot's",
                                         files[k].string(), core::to_string(ps.dimension)));
    }
    const bool last = k + 1 == files.size();
    SnapshotAnalysis a =
        analyse_snapshot(ps, run.frame, options, last ? &run.last_detail : nullptr);
    a.source = files[k].filename().string();
    if (!run.snapshots.empty() && a.time_s < run.snapshots.back().time_s) {
      throw core::InputError(fmt::format("{}: time {} s is before the previous snapshot's",
                                         files[k].string(), a.time_s));
    }
    run.snapshots.push_back(std::move(a));
    if (last) run.last = std::move(ps);
    if (progress) progress(k + 1, files.size(), run.snapshots.back());
  }
  run.verdict = combine_snapshots(run.snapshots, run.frame);
  return run;
}

void write_text_file(const fs::path& file, const std::string& text) {
  core::write_file_atomically(file, text);
}

std::vector<fs::path> write_post_outputs(const RunAnalysis& run, const PostOptions& options,
                                         const fs::path& json_file) {
  std::vector<fs::path> written;
  fs::path parent = json_file.parent_path();
  if (parent.empty()) parent = ".";
  const fs::path post_dir = parent / "post";
  std::error_code ec;
  fs::create_directories(post_dir, ec);
  if (ec)
    throw std::runtime_error(fmt::format("cannot create {}: {}", post_dir.string(), ec.message()));

  const auto json = post_json(run.verdict, run.snapshots, run.frame, options, run.info);
  write_text_file(json_file, json.dump(2) + "\n");
  written.push_back(json_file);

  const auto& d = run.last_detail;
  ParticleSet view = run.last;
  const std::size_t n = view.size();
  auto as_double = [](const std::vector<char>& mask, std::size_t size) {
    std::vector<double> v(size, 0.0);
    for (std::size_t i = 0; i < std::min(size, mask.size()); ++i) v[i] = mask[i] ? 1.0 : 0.0;
    return v;
  };
  std::vector<double> id(n), fragment_mass(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = static_cast<std::size_t>(d.fragments.fragment_of[i]);
    id[i] = static_cast<double>(f);
    fragment_mass[i] = d.fragments.fragments[f].mass_kg;
  }
  view.scalars["fragment_id"] = std::move(id);
  view.scalars["fragment_mass_kg"] = std::move(fragment_mass);
  view.scalars["broken"] = as_double(d.broken, n);
  view.scalars["debris"] = as_double(d.debris, n);
  view.scalars["rear_wall_intact"] = as_double(d.rear_wall_intact, n);
  view.scalars["rear_wall_spall"] = as_double(d.rear_wall_spall, n);
  const fs::path vtu = post_dir / "fragments.vtu";
  geometry::write_vtu(vtu, view);
  written.push_back(vtu);

  const fs::path csv = post_dir / "fragments.csv";
  write_text_file(csv, fragments_csv(d.fragments, run.last.body_names, run.last.mass, d.debris));
  written.push_back(csv);

  const fs::path map = post_dir / "rear_wall_damage.csv";
  write_text_file(map, damage_map_csv(damage_map(run.last, run.frame, run.frame.rear_wall_index(),
                                                 options.damage_threshold)));
  written.push_back(map);
  return written;
}

}  // namespace sphield::postproc
