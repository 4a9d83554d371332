// sphield-report STUDY/ | RUN/ -o report.html [--materials DIR] [--panels N] [--max-run-figures N]
//               [--damage-threshold X] [--no-render] [-q]
//
// The design-review report of a ballistic-limit study or of one impact run: report.html (one
// self-contained file), report.md beside it and the figures in report_files/
// (reports/report_builder.hpp). Particle figures are rendered with VTK off-screen; without an X
// display the program restarts itself under xvfb-run (reports/display.hpp). Missing or
// unreadable inputs are said in the report and on stderr ("warning: ...", one line each, also
// with -q). Exit status: 0 done; 2 bad input (one line "error: ...", nothing written) or a report
// written without its headline (the run's verdict, the study's critical diameters) because the
// inputs lack it (the last line "error: ..." says why); 1 other failures.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "core/cli_main.hpp"
#include "core/input_error.hpp"
#include "reports/display.hpp"
#include "reports/report_builder.hpp"
#include "reports/run_inputs.hpp"
#include "reports/study_inputs.hpp"
#include "reports/validation_report.hpp"

namespace {

namespace fs = std::filesystem;
namespace rep = sphield::reports;

// The report's input folder (a case folder's run/ inside it), after the checks of the inputs and
// the output: bad input is an InputError.
fs::path checked_input(fs::path input, const fs::path& output, const rep::ReportOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(input, ec))
    throw sphield::core::InputError(input.string() + ": no such directory");
  // A case folder (sphield-run's RUN/, a study's cases/<id>/) reports the run inside it, run/.
  if (!rep::is_study_directory(input) && !rep::is_run_directory(input) &&
      rep::is_run_directory(input / "run")) {
    input /= "run";
  }
  if (!rep::is_study_directory(input) && !rep::is_run_directory(input) &&
      !rep::is_validation_directory(input)) {
    throw sphield::core::InputError(
        input.string() +
        ": neither a study directory (study.json, curve.csv, cases/), a run "
        "directory (summary.json, post.json, snapshots/) nor a validation directory "
        "(validation.json, shots/)");
  }
  if (output.extension() != ".html" && output.extension() != ".htm") {
    throw sphield::core::InputError("output '" + output.string() + "' must end in .html");
  }
  if (const auto parent = output.parent_path(); !parent.empty() && !fs::is_directory(parent, ec)) {
    throw sphield::core::InputError("output folder '" + parent.string() + "' does not exist");
  }
  if (!options.materials_dir.empty() && !fs::is_directory(options.materials_dir, ec)) {
    throw sphield::core::InputError("--materials '" + options.materials_dir.string() +
                                    "': no such directory");
  }

  return input;
}

// The notices of the report on stderr: problems with the inputs as warnings (also with -q).
void print_notices(const rep::ReportResult& result, bool quiet) {
  const auto one_line = [](std::string text) {
    std::replace(text.begin(), text.end(), '\n', ' ');
    return text;
  };
  for (const auto& n : result.notices) {
    const bool problem = std::find(result.input_problems.begin(), result.input_problems.end(), n) !=
                         result.input_problems.end();
    if (problem) {
      fmt::print(stderr, "warning: {}\n", one_line(n));
    } else if (!quiet) {
      fmt::print(stderr, "note: {}\n", one_line(n));
    }
  }
  if (!quiet) {
    fmt::print(stderr, "wrote {} and {} with {} figures in {}\n", result.html.string(),
               result.markdown.string(), result.figures.size(), result.figures_directory.string());
  }
}

int run(int argc, char** argv) {
  CLI::App app{
      "sphield-report: the design-review report of a ballistic-limit study (sphield-study's\n"
      "output folder) or of one impact run (sphield-solve's, with sphield-post's post.json):\n"
      "report.html (self-contained), report.md and the figures in <report>_files/.\n"
      "Figures: ballistic limit curve vs the BLE (gnuplot); impact sequence and damage\n"
      "states (VTK off-screen; restarts under xvfb-run when DISPLAY is unset);\n"
      "rear-wall damage map and history (gnuplot).\n"
      "Missing or unreadable inputs are said in the report and on stderr (warning: ...).\n"
      "Exit status: 0 done; 2 bad input (nothing written), or the report was written\n"
      "without its headline (the run's verdict, the study's critical diameters) because\n"
      "the inputs lack it; 1 other failures.",
      "sphield-report"};
  fs::path input;
  fs::path output = "report.html";
  rep::ReportOptions options;
  double threshold = -1;
  bool no_render = false;
  bool quiet = false;
  app.add_option("INPUT", input,
                 "Study directory (STUDY/) or run directory (RUN/, or a case folder holding run/)")
      ->required();
  app.add_option("-o,--output", output,
                 "The HTML report to write; report.md and the figures folder go beside it")
      ->capture_default_str();
  app.add_option(
      "--materials", options.materials_dir,
      "Material library folder (default: the case's, $SPHIELD_MATERIALS, or the installed one)");
  app.add_option("--panels", options.sequence_panels, "Snapshot times in the impact sequence")
      ->check(CLI::Range(4, 6))
      ->capture_default_str();
  app.add_option(
         "--max-run-figures", options.max_rendered_runs,
         "Study: the most runs that get particle figures (those bounding each bracket first)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--damage-threshold", threshold,
                 "Damage at which a particle counts as damaged in the figures (default: "
                 "post.json's, else 0.9)")
      ->check(CLI::Range(1e-6, 1.0));
  app.add_flag("--no-render", no_render, "Leave out the VTK particle figures (no X server needed)");
  app.add_flag("-q,--quiet", quiet, "Print only warnings and errors");
  sphield::core::add_version_flag(app);
  if (const auto status = sphield::core::parse_command_line(app, argc, argv)) return *status;

  // Bad input is reported before any X server is started.
  input = checked_input(input, output, options);

  options.render_particles = !no_render;
  if (options.render_particles && !rep::display_available()) {
    // Returns only when it could not restart under xvfb-run.
    options.no_render_reason = rep::reexec_under_xvfb(argc, argv);
    if (!quiet)
      fmt::print(stderr, "warning: {}; particle figures left out\n", options.no_render_reason);
  }
  options.input = input;
  options.output_html = output;
  if (threshold > 0) options.damage_threshold = threshold;
  for (int i = 0; i < argc; ++i) options.command_line += (i ? " " : "") + std::string(argv[i]);
  if (!quiet) options.progress = [](const std::string& line) { fmt::print(stderr, "{}\n", line); };

  const auto result = rep::build_report(options);
  print_notices(result, quiet);
  if (!result.missing_headline.empty()) {
    fmt::print(stderr, "error: {}: {}; {} was written with what could be read\n", input.string(),
               result.missing_headline, result.html.string());
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sphield::core::run_guarded([&] { return run(argc, argv); });
}
