// sphield-post RUN/ -o RUN/post.json [--damage-threshold X] [--link-factor F]
//              [--velocity-threshold V] [--quiet]
//
// Reads every snapshot of a run (RUN/snapshots/*.h5), finds fragments, measures the debris
// cloud and decides the rear-wall verdict (postproc/run_analysis.hpp); writes post.json and
// post/ (fragments.vtu, fragments.csv, rear_wall_damage.csv) beside it (run_directory.hpp) and
// prints a summary table on stdout. Progress and warnings go to stderr. Refuses snapshots that
// are not finite or not of the run summary.json names (stale files of an earlier run). Exit
// status: 0 done, 2 bad input (one line "error: ..."), 1 other failures (disk full).
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "core/cli_main.hpp"
#include "core/input_error.hpp"
#include "postproc/post_options.hpp"
#include "postproc/run_directory.hpp"

namespace {

namespace post = sphield::postproc;

int run(int argc, char** argv) {
  CLI::App app{
      "sphield-post: fragments, debris cloud and the rear-wall verdict (perforation or\n"
      "detached spall, the ballistic-limit criterion) from a run's snapshots.",
      "sphield-post"};
  std::filesystem::path run_dir;
  std::filesystem::path output;
  post::PostOptions options;
  bool quiet = false;
  app.add_option("RUN", run_dir, "Run directory written by sphield-solve (RUN/snapshots/*.h5)")
      ->required();
  app.add_option("-o,--output", output, "post.json to write; post/ is written beside it")
      ->required();
  app.add_option("--damage-threshold", options.damage_threshold,
                 "Damage at which a particle counts as broken, in (0, 1]")
      ->capture_default_str();
  app.add_option("--link-factor", options.link_factor,
                 "Particles link when closer than F (h_i + h_j) / 2, F > 0")
      ->capture_default_str();
  app.add_option("--velocity-threshold", options.velocity_threshold_m_s,
                 "Axial speed (m/s) above which a detached rear-wall fragment counts as spall")
      ->capture_default_str();
  app.add_flag("-q,--quiet", quiet, "No summary table, only warnings and errors");
  sphield::core::add_version_flag(app);
  if (const auto status = sphield::core::parse_command_line(app, argc, argv)) return *status;

  auto log = spdlog::stderr_color_mt("sphield-post");
  log->set_pattern("[%H:%M:%S] %v");
  log->set_level(quiet ? spdlog::level::warn : spdlog::level::info);

  post::check_options(options);
  {
    const auto parent = output.parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      throw sphield::core::InputError("output folder '" + parent.string() + "' does not exist");
    }
    if (std::filesystem::is_directory(output, ec) || output.filename().empty()) {
      throw sphield::core::InputError(sphield::core::input_error_text(
          "", 0, "-o", output.string(), "is a directory; name the post.json file to write"));
    }
    // The output may not be one of the inputs (a snapshot or summary.json, by inode).
    std::vector<std::filesystem::path> inputs = {run_dir / "summary.json"};
    for (const auto& e : std::filesystem::directory_iterator(run_dir / "snapshots", ec))
      inputs.push_back(e.path());
    for (const auto& in : inputs) {
      if (std::filesystem::equivalent(output, in, ec)) {
        throw sphield::core::InputError(sphield::core::input_error_text(
            "", 0, "-o", output.string(),
            "is the input " + in.string() + "; choose another output file"));
      }
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const auto analysis = post::analyse_run(
      run_dir, options, [&](std::size_t k, std::size_t n, const post::SnapshotAnalysis& a) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double eta = elapsed / static_cast<double>(k) * static_cast<double>(n - k);
        log->info(
            "snapshot {}/{} {} t = {:.4g} us: rear wall {}, debris {:.4g} g, {} fragments "
            "(ETA {:.1f} s)",
            k, n, a.source, a.time_s * 1e6, post::to_string(a.rear_wall().mode),
            a.debris.mass_kg * 1e3, a.fragments, eta);
      });
  for (const auto& w : analysis.info.warnings) log->warn("{}", w);
  const auto written = post::write_post_outputs(analysis, options, output);
  if (!quiet) {
    fmt::print("{}", post::summary_table(analysis.verdict, analysis.snapshots, analysis.frame));
  }
  for (const auto& f : written) log->info("wrote {}", f.string());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sphield::core::run_guarded([&] { return run(argc, argv); },
                                    {.ignore_file_size_signal = true});
}
