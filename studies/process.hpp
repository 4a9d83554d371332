#pragma once
// Running the toolchain's binaries: one child process from an argument vector (fork + execve,
// never a shell), in a working directory, with stdout and stderr appended to a log file.
//
// Linux: the child asks for SIGKILL when the thread that started it dies
// (prctl(PR_SET_PDEATHSIG)), so a study killed with SIGKILL leaves no orphan solver writing
// into a case directory that the resumed study is about to rerun. The thread that calls
// run_process() must therefore live until the child has exited (run_process() blocks).
//
// The child's environment is the parent's with variables added or replaced, minus the MPI
// launcher's variables (OMPI_*, PMIX_*, PMI_*): a sphield-solve started by an MPI rank must not
// believe it is part of the study's MPI job.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace sphield::studies {

struct ProcessSpec {
  std::filesystem::path executable;                              // absolute, or relative to the cwd
  std::vector<std::string> arguments;                            // argv[1...]
  std::filesystem::path working_directory;                       // empty: the parent's
  std::filesystem::path log_file;                                // empty: inherit stdout/stderr
  std::vector<std::pair<std::string, std::string>> environment;  // set in the child
};

struct ProcessResult {
  int exit_code = -1;    // exit status, -1 if killed by a signal or not started
  int signal = 0;        // terminating signal, 0 if it exited
  bool started = false;  // false: fork or exec failed (then exit_code is 127 and error says why)
  double wall_seconds = 0;
  std::string error;
  [[nodiscard]] bool ok() const { return started && signal == 0 && exit_code == 0; }
  /// "exit status 3", "killed by signal 9", "could not start: ..."
  [[nodiscard]] std::string describe() const;
};

/// Starts the process and waits for it.
[[nodiscard]] ProcessResult run_process(const ProcessSpec& spec);

/// The command as one line, each argument quoted where needed, for logs and command.txt
/// (display only: nothing ever runs it through a shell).
[[nodiscard]] std::string command_line(const std::filesystem::path& executable,
                                       const std::vector<std::string>& arguments);

/// Writes text to file atomically: file.tmp, fsync, rename over file.
void write_file_atomically(const std::filesystem::path& file, const std::string& text);

/// Directory of the running executable (/proc/self/exe), empty if unknown.
[[nodiscard]] std::filesystem::path executable_directory();

}  // namespace sphield::studies
