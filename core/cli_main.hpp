#pragma once
// The frame every binary's main() shares: the command-line parse (CLI11) and the error contract
// of docs/architecture.md. --help and --version print and exit 0; a command-line error is one
// line "error: WHAT (see PROGRAM --help)" and exit 2; an InputError (bad input: a file, a key, a
// value) escaping the program's body is one line "error: WHAT" and exit 2; any other exception
// (I/O: a full disk, an unreadable file) one line "error: WHAT" and exit 1. Every message passes
// through one_line(), so a quoted value cannot break the one-line rule.
//
//   int main(int argc, char** argv) {
//     CLI::App app{"sphield-post: ...", "sphield-post"};
//     sphield::core::add_version_flag(app);
//     std::filesystem::path run_dir;
//     app.add_option("RUN", run_dir, "...")->required();
//     return sphield::core::run_main(app, argc, argv, [&] { return post(run_dir); });
//   }
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

namespace sphield::core {

inline constexpr int exit_success = 0;
inline constexpr int exit_failure = 1;    // I/O and other failures
inline constexpr int exit_bad_input = 2;  // the command line or an input file

struct MainSettings {
  /// Whether the errors are printed: false on the MPI ranks other than the coordinator, which
  /// read the same files and fail the same way.
  bool print = true;
  /// Ignore SIGXFSZ: a file-size limit (ulimit -f) then makes a write fail with EFBIG, reported
  /// as one line and exit 1, instead of killing the process with a signal.
  bool ignore_file_size_signal = false;
};

/// Adds --version, printing "PROGRAM VERSION (GIT REVISION)"; PROGRAM is app's name.
void add_version_flag(CLI::App& app);

/// Prints "error: WHAT" on stderr, WHAT made one line.
void print_error(const std::string& what);

/// Parses argv into app. nullopt: the program goes on; otherwise its exit status: 0 after
/// --help or --version (printed), 2 after a command-line error (printed as one line).
[[nodiscard]] std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv,
                                                    const MainSettings& settings = {});

/// Runs body with the error contract above (no command-line parse).
[[nodiscard]] int run_guarded(const std::function<int()>& body, const MainSettings& settings = {});

/// main() of a binary: parse_command_line(), then run_guarded(body).
[[nodiscard]] int run_main(CLI::App& app, int argc, char** argv, const std::function<int()>& body,
                           const MainSettings& settings = {});

}  // namespace sphield::core
