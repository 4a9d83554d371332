#pragma once
// One run directory as the report reads it (the formats of docs/outputs.md):
//   RUN/summary.json               sphield-solve's summary (status, energy, wall time, ...)
//   RUN/post.json                  sphield-post's verdict and metrics
//   RUN/post/rear_wall_damage.csv  the rear wall's damage map at the last snapshot
//   RUN/snapshots/NNNNNN.h5        particle snapshots (core/particle_file.hpp)
// Everything is optional: what is missing or unreadable is recorded, one sentence each, so the
// report can say so instead of failing.
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/case.hpp"

namespace sphield::reports {

struct RunInputs {
  std::filesystem::path directory;
  std::optional<nlohmann::json> summary;
  std::optional<nlohmann::json> post;
  std::vector<std::filesystem::path> snapshots;  // by file name (time order)
  std::filesystem::path damage_map_csv;          // empty when absent
  std::vector<std::string> missing;              // what is missing or unreadable

  /// summary.json's status ("completed", "failed: ..."), "" when there is no summary.
  [[nodiscard]] std::string status() const;
  /// The solver reported a failure (status "failed: ...").
  [[nodiscard]] bool solver_failed() const;
};

/// Reads what exists of RUN. Throws core::InputError only when `directory` is not a folder.
[[nodiscard]] RunInputs load_run(const std::filesystem::path& directory);

/// Whether a folder looks like a run directory (summary.json, post.json or snapshots/).
[[nodiscard]] bool is_run_directory(const std::filesystem::path& directory);

/// A number inside a JSON object by key path ({"rear_wall", "hole_diameter_m"}); nothing when a
/// key is missing or the value is not a number.
[[nodiscard]] std::optional<double> json_number(const nlohmann::json& j,
                                                std::initializer_list<const char*> path);
[[nodiscard]] std::optional<std::string> json_string(const nlohmann::json& j,
                                                     std::initializer_list<const char*> path);
[[nodiscard]] std::optional<bool> json_bool(const nlohmann::json& j,
                                            std::initializer_list<const char*> path);

/// The case a run was made from: the resolved case text stored in a snapshot (case_toml), read
/// with core::read_case_text and the given materials folder.
struct RunCase {
  std::optional<core::Case> shield_case;
  std::string error;  // why there is none
};
[[nodiscard]] RunCase read_run_case(const std::string& case_toml,
                                    const std::filesystem::path& source,
                                    const std::filesystem::path& materials_dir);

/// One bin of post/rear_wall_damage.csv (postproc/damage_map.hpp).
struct DamageMapRow {
  double lateral_min_m = 0;
  double lateral_max_m = 0;
  double particles = 0;
  double mass_kg = 0;
  double failed_fraction = 0;
  double damaged_fraction = 0;
  double mean_damage = 0;
  double max_damage = 0;
};
/// Reads the damage-map CSV by column name. Throws core::InputError naming the file and line
/// for a missing column or an unreadable number.
[[nodiscard]] std::vector<DamageMapRow> read_damage_map_csv(const std::filesystem::path& file);

/// Splits one CSV line at commas (no quoting: the toolchain's CSVs hold numbers and names).
[[nodiscard]] std::vector<std::string> split_csv_line(const std::string& line);

}  // namespace sphield::reports
