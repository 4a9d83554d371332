#pragma once
// Running gnuplot: the script and its data are files in the figures folder, gnuplot is started
// from an argument vector (studies::run_process: fork + execve, never a shell) in that folder,
// and its messages go to <stem>.gnuplot.log beside the script (removed when empty). The script
// and data files stay, so a plot can be redrawn or restyled by hand.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sphield::reports {

/// The first executable `name` on $PATH (then /usr/bin), or nothing.
[[nodiscard]] std::optional<std::filesystem::path> find_program(const std::string& name);

/// Writes `script` to directory/<stem>.gp and runs gnuplot on it in `directory`. Throws
/// std::runtime_error naming gnuplot's log when gnuplot is missing or fails.
void run_gnuplot(const std::filesystem::path& directory, const std::string& stem,
                 const std::string& script);

/// A data file for gnuplot: one row per entry, columns separated by spaces, numbers in full
/// precision. Rows are vectors of equal length.
void write_data_file(const std::filesystem::path& file,
                     const std::vector<std::vector<double>>& rows);

/// A string as a gnuplot string literal (double quotes, with \ and " escaped). Enhanced-text
/// markup characters (^ _ @ & ~ { }) are escaped too unless `enhanced_markup` is true.
[[nodiscard]] std::string gnuplot_string(const std::string& text, bool enhanced_markup = false);

}  // namespace sphield::reports
