#include "reports/run_inputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <sstream>

#include "core/input_error.hpp"

namespace sphield::reports {

namespace fs = std::filesystem;

namespace {

std::optional<nlohmann::json> read_json(const fs::path& file, const std::string& what,
                                        std::vector<std::string>& missing) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    missing.push_back(fmt::format("{} is missing ({}).", file.filename().string(), what));
    return std::nullopt;
  }
  std::ifstream in(file);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    missing.push_back(fmt::format("{} is unreadable: {}", file.string(), e.what()));
    return std::nullopt;
  }
}

const nlohmann::json* find_path(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* node = &j;
  for (const char* key : path) {
    if (!node->is_object()) return nullptr;
    const auto it = node->find(key);
    if (it == node->end()) return nullptr;
    node = &*it;
  }
  return node;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::string RunInputs::status() const {
  if (!summary) return "";
  return json_string(*summary, {"status"}).value_or("");
}

bool RunInputs::solver_failed() const { return status().starts_with("failed"); }

bool is_run_directory(const fs::path& directory) {
  std::error_code ec;
  return fs::is_regular_file(directory / "summary.json", ec) ||
         fs::is_regular_file(directory / "post.json", ec) ||
         fs::is_directory(directory / "snapshots", ec);
}

RunInputs load_run(const fs::path& directory) {
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) {
    throw core::InputError(
        fmt::format("{}: not a run directory (no such folder)", directory.string()));
  }
  RunInputs run;
  run.directory = directory;
  run.summary = read_json(directory / "summary.json",
                          "sphield-solve has not finished or did not run", run.missing);
  run.post =
      read_json(directory / "post.json", "sphield-post has not been run on this run", run.missing);
  const fs::path snapshots = directory / "snapshots";
  if (fs::is_directory(snapshots, ec)) {
    for (const auto& entry : fs::directory_iterator(snapshots, ec)) {
      if (entry.is_regular_file() && entry.path().extension() == ".h5")
        run.snapshots.push_back(entry.path());
    }
    std::sort(run.snapshots.begin(), run.snapshots.end());
  }
  if (run.snapshots.empty()) run.missing.push_back("no particle snapshots (snapshots/*.h5).");
  const fs::path csv = directory / "post" / "rear_wall_damage.csv";
  if (fs::is_regular_file(csv, ec)) {
    run.damage_map_csv = csv;
  } else if (run.post) {
    run.missing.push_back("post/rear_wall_damage.csv is missing.");
  }
  if (run.solver_failed()) run.missing.push_back("the solver reported: " + run.status());
  return run;
}

std::optional<double> json_number(const nlohmann::json& j,
                                  std::initializer_list<const char*> path) {
  const nlohmann::json* node = find_path(j, path);
  if (node == nullptr || !node->is_number()) return std::nullopt;
  return node->get<double>();
}

std::optional<std::string> json_string(const nlohmann::json& j,
                                       std::initializer_list<const char*> path) {
  const nlohmann::json* node = find_path(j, path);
  if (node == nullptr || !node->is_string()) return std::nullopt;
  return node->get<std::string>();
}

std::optional<bool> json_bool(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* node = find_path(j, path);
  if (node == nullptr || !node->is_boolean()) return std::nullopt;
  return node->get<bool>();
}

RunCase read_run_case(const std::string& case_toml, const fs::path& source,
                      const fs::path& materials_dir) {
  RunCase out;
  if (case_toml.empty()) {
    out.error = source.string() + " holds no case text (case_toml)";
    return out;
  }
  try {
    out.shield_case = core::read_case_text(case_toml, source, {}, materials_dir);
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::vector<DamageMapRow> read_damage_map_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw core::InputError(file.string() + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw core::InputError(file.string() + ": empty file");
  const auto header = split_csv_line(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  const char* names[] = {"lateral_min_m",   "lateral_max_m",    "particles",   "mass_kg",
                         "failed_fraction", "damaged_fraction", "mean_damage", "max_damage"};
  for (const char* n : names) {
    if (column.count(n) == 0)
      throw core::InputError(fmt::format("{}:1: no column '{}'", file.string(), n));
  }
  std::vector<DamageMapRow> rows;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty()) continue;
    const auto fields = split_csv_line(line);
    double v[8];
    for (int k = 0; k < 8; ++k) {
      const std::size_t c = column[names[k]];
      if (c >= fields.size())
        throw core::InputError(fmt::format("{}:{}: too few fields", file.string(), number));
      const std::string& text = fields[c];
      const auto result = std::from_chars(text.data(), text.data() + text.size(), v[k]);
      if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
        throw core::InputError(fmt::format("{}:{}: column '{}' = '{}': not a number", file.string(),
                                           number, names[k], text));
      }
    }
    rows.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
  }
  return rows;
}

}  // namespace sphield::reports
