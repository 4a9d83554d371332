#include "reports/gnuplot.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "studies/process.hpp"

namespace sphield::reports {

namespace fs = std::filesystem;

std::optional<fs::path> find_program(const std::string& name) {
  std::vector<fs::path> folders;
  if (const char* path = std::getenv("PATH"); path != nullptr) {
    std::istringstream in(path);
    std::string folder;
    while (std::getline(in, folder, ':')) {
      if (!folder.empty()) folders.emplace_back(folder);
    }
  }
  folders.emplace_back("/usr/bin");
  for (const auto& folder : folders) {
    const fs::path candidate = folder / name;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) {
      return fs::absolute(candidate, ec);
    }
  }
  return std::nullopt;
}

void run_gnuplot(const fs::path& folder, const std::string& stem, const std::string& script) {
  // Absolute: gnuplot runs in the folder, and its log is opened after the change of directory.
  const fs::path directory = fs::absolute(folder);
  const auto gnuplot = find_program("gnuplot");
  if (!gnuplot)
    throw std::runtime_error("gnuplot not found on PATH (Debian: apt-get install gnuplot-nox)");
  const fs::path script_file = directory / (stem + ".gp");
  {
    std::ofstream out(script_file);
    out << script;
    if (!out) throw std::runtime_error("cannot write " + script_file.string());
  }
  const fs::path log = directory / (stem + ".gnuplot.log");
  std::error_code ec;
  fs::remove(log, ec);
  studies::ProcessSpec spec;
  spec.executable = *gnuplot;
  spec.arguments = {script_file.filename().string()};
  spec.working_directory = directory;
  spec.log_file = log;
  const auto result = studies::run_process(spec);
  if (!result.ok()) {
    std::string first_lines;
    std::ifstream in(log);
    std::string line;
    for (int i = 0; i < 3 && std::getline(in, line); ++i) first_lines += (i ? " / " : "") + line;
    throw std::runtime_error(fmt::format("gnuplot {} on {} ({}): {}", result.describe(),
                                         script_file.string(), log.string(), first_lines));
  }
  if (fs::file_size(log, ec) == 0) fs::remove(log, ec);  // keep only logs that say something
}

void write_data_file(const fs::path& file, const std::vector<std::vector<double>>& rows) {
  std::ofstream out(file);
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i)
      out << (i ? " " : "") << fmt::format("{:.10g}", row[i]);
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::string gnuplot_string(const std::string& text, bool enhanced_markup) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (!enhanced_markup &&
               (c == '^' || c == '_' || c == '@' || c == '&' || c == '~' || c == '{' || c == '}')) {
      out += "\\\\";
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace sphield::reports
