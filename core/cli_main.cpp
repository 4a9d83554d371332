// The shared main() frame of the binaries (see cli_main.hpp).
#include "core/cli_main.hpp"

#include <fmt/format.h>

#include <csignal>
#include <cstdio>
#include <exception>

#include "core/build_info.hpp"
#include "core/input_error.hpp"

namespace sphield::core {

void add_version_flag(CLI::App& app) {
  app.set_version_flag(
      "--version", fmt::format("{} {} ({})", app.get_name(), sphield_version(), git_revision()));
}

void print_error(const std::string& what) {
  fmt::print(stderr, "error: {}\n", one_line(what));
  std::fflush(stderr);
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv,
                                      const MainSettings& settings) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return settings.print ? app.exit(e) : exit_success;
  } catch (const CLI::CallForAllHelp& e) {
    return settings.print ? app.exit(e) : exit_success;
  } catch (const CLI::CallForVersion& e) {
    return settings.print ? app.exit(e) : exit_success;
  } catch (const CLI::ParseError& e) {
    if (settings.print) print_error(fmt::format("{} (see {} --help)", e.what(), app.get_name()));
    return exit_bad_input;
  }
  return std::nullopt;
}

int run_guarded(const std::function<int()>& body, const MainSettings& settings) {
  if (settings.ignore_file_size_signal) std::signal(SIGXFSZ, SIG_IGN);
  try {
    return body();
  } catch (const InputError& e) {
    if (settings.print) print_error(e.what());
    return exit_bad_input;
  } catch (const std::exception& e) {
    if (settings.print) print_error(e.what());
    return exit_failure;
  }
}

int run_main(CLI::App& app, int argc, char** argv, const std::function<int()>& body,
             const MainSettings& settings) {
  if (settings.ignore_file_size_signal) std::signal(SIGXFSZ, SIG_IGN);
  if (const std::optional<int> status = parse_command_line(app, argc, argv, settings)) {
    return *status;
  }
  return run_guarded(body, settings);
}

}  // namespace sphield::core
