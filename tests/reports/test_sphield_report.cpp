// sphield-report end to end on synthetic runs and studies: every figure exists, is a PNG of the
// size it was drawn at and is not blank; the HTML is self-contained and names every run; a failed
// or unfinished study is reported, not refused; bad input is one line and exit status 2.
// The binary renders with VTK, which needs an X server: without DISPLAY the tests start it under
// /usr/bin/xvfb-run (the binary would otherwise restart itself under it).
#include <unistd.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "reports/plots.hpp"
#include "reports/png_info.hpp"
#include "reports/report_builder.hpp"
#include "studies/ble.hpp"
#include "studies/process.hpp"
#include "synthetic_inputs.hpp"

namespace fs = std::filesystem;
using namespace sphield::reports;
using namespace sphield::reports::testing;

namespace {

const fs::path report_binary = fs::path(SPHIELD_BINARY_DIR) / "bin" / "sphield-report";
const fs::path materials = fs::path(SPHIELD_SOURCE_DIR) / "materials";

fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("sphield-report-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Removes a test's folder unless SPHIELD_REPORT_TEST_KEEP is set (to look at the figures).
void clean_up(const fs::path& dir) {
  const char* keep = std::getenv("SPHIELD_REPORT_TEST_KEEP");
  if (keep != nullptr && *keep != '\0') {
    WARN("kept " << dir.string());
    return;
  }
  fs::remove_all(dir);
}

struct Outcome {
  int exit_code = -1;
  std::string log;
};

/// Runs sphield-report with the arguments; under xvfb-run when there is no display and
/// `with_x` is set. stdout and stderr go to a log file.
Outcome run_report(const std::vector<std::string>& args, const fs::path& log, bool with_x = true,
                   const fs::path& working_directory = {}) {
  sphield::studies::ProcessSpec spec;
  spec.working_directory = working_directory;
  const char* display = std::getenv("DISPLAY");
  if (with_x && (display == nullptr || *display == '\0')) {
    spec.executable = "/usr/bin/xvfb-run";
    spec.arguments = {"-a", "-s", "-screen 0 2560x1600x24", report_binary.string()};
  } else {
    spec.executable = report_binary;
  }
  spec.arguments.insert(spec.arguments.end(), args.begin(), args.end());
  spec.log_file = log;
  const auto result = sphield::studies::run_process(spec);
  return {result.started && result.signal == 0 ? result.exit_code : -1, read_text(log)};
}

struct PixelStats {
  double variance = 0;       // over every channel of every pixel
  std::size_t coloured = 0;  // pixels whose channels differ by more than 60 of 255 (not grey)
  int width = 0, height = 0;
};

PixelStats pixel_stats(const fs::path& png) {
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(png.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3] = {0, 0, 0};
  image->GetDimensions(dims);
  PixelStats s;
  s.width = dims[0];
  s.height = dims[1];
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  if (scalars == nullptr) return s;
  const int channels = std::min(scalars->GetNumberOfComponents(), 3);
  double sum = 0, sum2 = 0, n = 0;
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i) {
    double lo = 255, hi = 0;
    for (int c = 0; c < channels; ++c) {
      const double v = scalars->GetComponent(i, c);
      sum += v;
      sum2 += v * v;
      n += 1;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi - lo > 60) ++s.coloured;
  }
  if (n > 0) s.variance = sum2 / n - (sum / n) * (sum / n);
  return s;
}

/// The figure is there, a PNG of the given size, and not blank; particle figures (coloured
/// particles) hold at least min_coloured non-grey pixels.
void check_figure(const fs::path& png, int width, int height, std::size_t min_coloured = 50) {
  INFO(png.string());
  REQUIRE(fs::is_regular_file(png));
  const auto size = png_size(png);
  REQUIRE(size);
  CHECK(size->width == width);
  CHECK(size->height == height);
  const auto stats = pixel_stats(png);
  CHECK(stats.width == width);
  CHECK(stats.height == height);
  CHECK(stats.variance > 0);
  CHECK(stats.coloured >= min_coloured);
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

/// No figure or style is fetched from outside the file.
void check_self_contained(const std::string& html) {
  CHECK(html.find("<img src=\"data:image/png;base64,") != std::string::npos);
  CHECK(count_of(html, "<img src=\"") == count_of(html, "<img src=\"data:image/png;base64,"));
  CHECK(html.find("<link") == std::string::npos);
  CHECK(html.find("<script") == std::string::npos);
  CHECK(html.find("_files/") == std::string::npos);
}

/// A study over the synthetic Whipple shield: 3 km/s bracketed by two runs with snapshots,
/// 5 km/s bracketed by two runs without run folders, 7 km/s with a failed run and an
/// unfinished case.
struct SyntheticStudy {
  fs::path dir;
  std::vector<std::string> ids;
};

SyntheticStudy write_study(const fs::path& root, bool complete) {
  SyntheticStudy out;
  out.dir = root / "study";
  const SyntheticCase c = whipple_case();
  write_text(root / "case.toml", c.toml());
  write_text(out.dir / "study.toml",
             "[study]\nname = \"synthetic\"\ncase = \"../case.toml\"\nmode = \"bisection\"\n"
             "velocities = [\"3 km/s\", \"5 km/s\", \"7 km/s\"]\n[study.ble]\nmodel = \"whipple\"\n"
             "rear_wall_yield = \"57 ksi\"\n");
  const sphield::studies::WhippleShield shield{1.5e-3, 2703, 30e-3, 2e-3,
                                               57 * sphield::studies::pa_per_ksi};
  const double rho_p = 2796;
  auto ble = [&](double v) {
    return sphield::studies::whipple_critical_diameter(shield, rho_p, v, 0.0);
  };
  struct R {
    std::string id;
    double d, v;
    std::string verdict, mode;
    bool folder;
    std::string fidelity = "fine";
  };
  const std::vector<R> runs = {
      {"v3000_a0_d2mm", 2e-3, 3000, "not_perforated", "none", true},
      {"v3000_a0_d2.5mm", 2.5e-3, 3000, "perforated", "perforation", true},
      {"v5000_a0_d3mm", 3e-3, 5000, "not_perforated", "none", false},
      {"v5000_a0_d3.5mm", 3.5e-3, 5000, "perforated", "detached_spall", false},
      {"v7000_a0_d4mm", 4e-3, 7000, "failed", "", true},
      // A coarse-level run of the multi-fidelity search: not one of the curve's verdicts.
      {"v3000_a0_d1.8mm_h0.4mm", 1.8e-3, 3000, "perforated", "perforation", false, "coarse"}};
  nlohmann::json run_list = nlohmann::json::array();
  for (const auto& r : runs) {
    run_list.push_back(
        {{"id", r.id},
         {"diameter_m", r.d},
         {"velocity_m_s", r.v},
         {"angle_deg", 0.0},
         {"verdict", r.verdict},
         {"perforated", r.verdict == "perforated"},
         {"failure_mode", r.mode},
         {"message", r.verdict == "failed" ? "sphield-solve: exit status 1, see solve.log" : ""},
         {"wall_seconds", 30.0},
         {"directory", "cases/" + r.id},
         {"fidelity", r.fidelity}});
    out.ids.push_back(r.id);
    if (!r.folder) continue;
    SyntheticCase rc = c;
    rc.diameter_m = r.d;
    rc.velocity_m_s = r.v;
    if (r.verdict == "failed") {
      write_synthetic_run(out.dir / "cases" / r.id / "run", rc, false, false,
                          "failed: time step below min_dt_s at t = 2 us");
    } else {
      write_synthetic_run(out.dir / "cases" / r.id / "run", rc, r.verdict == "perforated");
    }
  }
  // A case the coordinator has started but not finished.
  fs::create_directories(out.dir / "cases" / "v7000_a0_d2.8mm" / "run");
  write_text(out.dir / "cases" / "v7000_a0_d2.8mm" / "attempts", "1\n");
  out.ids.push_back("v7000_a0_d2.8mm");

  nlohmann::json study = {
      {"name", "synthetic"},
      {"study_file", (root / "study.toml").string()},
      {"case_file", (root / "case.toml").string()},
      {"mode", "bisection"},
      {"case_set", nlohmann::json::array()},
      {"executor", "local workers: 2"},
      {"sphield_version", "0.1.0"},
      {"git_revision", "cccc333"},
      {"search", {{"relative_tolerance", 0.05}, {"max_runs", 30}}},
      {"ble",
       {{"model", "whipple"},
        {"source", "Christiansen 1993"},
        {"projectile_density_kg_m3", rho_p},
        {"shield",
         {{"bumper_thickness_m", shield.bumper_thickness_m},
          {"bumper_density_kg_m3", shield.bumper_density_kg_m3},
          {"intermediate_areal_density_kg_m2", 0.0},
          {"standoff_m", shield.standoff_m},
          {"rear_wall_thickness_m", shield.rear_wall_thickness_m},
          {"rear_wall_density_kg_m3", 2851.0},
          {"rear_wall_yield_pa", shield.rear_wall_yield_pa}}}}},
      {"points", nlohmann::json::array({{{"velocity_m_s", 3000.0},
                                         {"angle_deg", 0.0},
                                         {"status", "converged"},
                                         {"critical_diameter_m", std::sqrt(2e-3 * 2.5e-3)},
                                         {"lower_m", 2e-3},
                                         {"upper_m", 2.5e-3},
                                         {"runs", 2},
                                         {"ble_diameter_m", ble(3000)}},
                                        {{"velocity_m_s", 5000.0},
                                         {"angle_deg", 0.0},
                                         {"status", "converged"},
                                         {"critical_diameter_m", std::sqrt(3e-3 * 3.5e-3)},
                                         {"lower_m", 3e-3},
                                         {"upper_m", 3.5e-3},
                                         {"runs", 2},
                                         {"ble_diameter_m", ble(5000)}},
                                        {{"velocity_m_s", 7000.0},
                                         {"angle_deg", 0.0},
                                         {"status", "failed_run"},
                                         {"critical_diameter_m", nullptr},
                                         {"lower_m", nullptr},
                                         {"upper_m", nullptr},
                                         {"runs", 1},
                                         {"ble_diameter_m", ble(7000)}}})},
      {"runs", run_list},
      {"totals", {{"runs", runs.size()}, {"failed", 1}, {"wall_seconds", 150.0}}},
      {"overlay",
       {{"compared", 2},
        {"agreeing", 1},
        {"shots", nlohmann::json::array({{{"shot_id", "HITF-1"},
                                          {"source", "test database"},
                                          {"diameter_m", 2.6e-3},
                                          {"velocity_m_s", 3100.0},
                                          {"angle_deg", 0.0},
                                          {"test_perforated", true},
                                          {"same_projectile_density", true},
                                          {"simulated", {{"perforated", true}}},
                                          {"agrees", true}},
                                         {{"shot_id", "HITF-2"},
                                          {"source", "test database"},
                                          {"diameter_m", 3.2e-3},
                                          {"velocity_m_s", 4900.0},
                                          {"angle_deg", 0.0},
                                          {"test_perforated", true},
                                          {"same_projectile_density", true},
                                          {"simulated", {{"perforated", false}}},
                                          {"agrees", false}}})}}}};
  write_text(out.dir / "study.json", study.dump(2));
  if (complete) {
    write_text(
        out.dir / "curve.csv",
        fmt::format(
            "velocity_m_s,angle_deg,critical_diameter_m,lower_m,upper_m,runs,ble_diameter_m\n"
            "3000,0,{},0.002,0.0025,2,{}\n5000,0,{},0.003,0.0035,2,{}\n7000,0,,,,1,{}\n",
            std::sqrt(2e-3 * 2.5e-3), ble(3000), std::sqrt(3e-3 * 3.5e-3), ble(5000), ble(7000)));
  }
  return out;
}

}  // namespace

TEST_CASE("sphield-report: --help, --version and bad input", "[unit]") {
  const fs::path dir = temp_dir("cli");
  auto help = run_report({"--help"}, dir / "help.log", false);
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.log, Catch::Contains("STUDY") && Catch::Contains("--output"));
  auto version = run_report({"--version"}, dir / "version.log", false);
  CHECK(version.exit_code == 0);
  CHECK_THAT(version.log, Catch::StartsWith(std::string("sphield-report ") + SPHIELD_VERSION));

  auto one_error_line = [](const Outcome& o) {
    CHECK(o.exit_code == 2);
    CHECK_THAT(o.log, Catch::StartsWith("error: "));
    CHECK(count_of(o.log, "\n") == 1);
  };
  one_error_line(run_report({(dir / "nowhere").string(), "-o", (dir / "r.html").string()},
                            dir / "a.log", false));
  fs::create_directories(dir / "empty");
  one_error_line(run_report({(dir / "empty").string(), "-o", (dir / "r.html").string()},
                            dir / "b.log", false));
  write_text(dir / "run" / "summary.json", "{}");
  one_error_line(
      run_report({(dir / "run").string(), "-o", (dir / "r.pdf").string()}, dir / "c.log", false));
  one_error_line(run_report({(dir / "run").string(), "-o", (dir / "no" / "r.html").string()},
                            dir / "d.log", false));
  one_error_line(run_report({(dir / "run").string(), "--panels", "9"}, dir / "e.log", false));
  clean_up(dir);
}

TEST_CASE("sphield-report of a single composite-shield run: every figure, self-contained HTML",
          "[verification]") {
  const fs::path dir = temp_dir("run");
  const SyntheticCase c = composite_case();
  const fs::path run = dir / "seed-run";
  write_synthetic_run(run, c, true);
  const fs::path html = dir / "out" / "report.html";
  fs::create_directories(html.parent_path());
  const auto o = run_report({run.string(), "-o", html.string(), "--materials", materials.string()},
                            dir / "report.log");
  INFO(o.log);
  REQUIRE(o.exit_code == 0);
  const fs::path figures = dir / "out" / "report_files";
  check_figure(figures / "sequence.png", sequence_width, sequence_height, 2000);
  check_figure(figures / "damage.png", damage_width, damage_height, 2000);
  check_figure(figures / "composite_damage.png", composite_width, composite_height, 2000);
  check_figure(figures / "rear_wall_damage_map.png", damage_map_size.width, damage_map_size.height);
  check_figure(figures / "rear_wall_history.png", history_size.width, history_size.height);
  CHECK(fs::is_regular_file(figures / "rear_wall_damage_map.svg"));
  CHECK(fs::is_regular_file(figures / "rear_wall_history.svg"));

  const std::string text = read_text(html);
  check_self_contained(text);
  CHECK_THAT(text, Catch::Contains("seed-run") && Catch::Contains("synthetic-al-cfrp-al"));
  CHECK_THAT(text, Catch::Contains("the rear wall FAILED (failure mode: perforation)"));
  CHECK(count_of(text, "<svg role=\"img\"") == 2);
  CHECK(count_of(text, "<figure") == 5);
  CHECK_THAT(text, Catch::Contains("CFRP-AS4-3501-6") && Catch::Contains("Ryan et al. 2007"));
  // The revision the binary reports ("sphield-report 0.1.0 (rev)"): a build of some targets
  // after a commit leaves this test binary with an older one than sphield-report.
  std::string version;
  if (FILE* pipe = popen((report_binary.string() + " --version").c_str(), "r")) {
    char buffer[256];
    while (fgets(buffer, sizeof buffer, pipe) != nullptr) version += buffer;
    pclose(pipe);
  }
  const auto open = version.find('(');
  const auto close = version.find(')', open);
  REQUIRE(close != std::string::npos);
  CHECK_THAT(text, Catch::Contains("(git " + version.substr(open + 1, close - open - 1) + ")"));
  // Provenance of the inputs: summary.json's and post.json's sphield_version and git_revision.
  CHECK_THAT(text, Catch::Contains("sphield-solve 0.1.0 (git aaaa111)"));
  CHECK_THAT(text, Catch::Contains("sphield-post 0.1.0 (git bbbb222)"));
  const std::string md = read_text(dir / "out" / "report.md");
  CHECK_THAT(md, Catch::Contains("sphield-solve 0.1.0 (git aaaa111)") &&
                     Catch::Contains("sphield-post 0.1.0 (git bbbb222)"));
  for (const char* f :
       {"sequence", "damage", "composite_damage", "rear_wall_damage_map", "rear_wall_history"}) {
    CHECK_THAT(md, Catch::Contains(std::string("](report_files/") + f + ".png)"));
  }
  clean_up(dir);
}

TEST_CASE("sphield-report of a study: the curve, the runs' figures, every run named",
          "[verification]") {
  const fs::path root = temp_dir("study");
  const auto study = write_study(root, true);
  // Relative paths, from the study's parent folder.
  const fs::path html = root / "report.html";
  const auto o = run_report({"study", "-o", "report.html", "--materials", materials.string()},
                            root / "report.log", true, root);
  INFO(o.log);
  REQUIRE(o.exit_code == 0);
  const fs::path figures = root / "report_files";
  check_figure(figures / "ballistic_limit.png", ballistic_limit_size.width,
               ballistic_limit_size.height);
  CHECK(fs::is_regular_file(figures / "ballistic_limit.svg"));
  // The BLE drawn densely from the equation (its data file), not only at the three points.
  CHECK(count_of(read_text(figures / "ballistic_limit_ble_0.dat"), "\n") == 400);
  // Four runs with a verdict, the failed one apart (the unfinished case has no diameter yet),
  // and the coarse-level run left out, as the caption says.
  CHECK(count_of(read_text(figures / "ballistic_limit_runs_perforated.dat"), "\n") == 2);
  CHECK(count_of(read_text(figures / "ballistic_limit_runs_held.dat"), "\n") == 2);
  CHECK(read_text(figures / "ballistic_limit_runs_failed.dat") == "7 4\n");
  // The runs bounding the 3 km/s bracket have snapshots: their figures are drawn.
  for (const char* id : {"v3000_a0_d2_5mm_", "v3000_a0_d2mm_"}) {
    check_figure(figures / (std::string(id) + "sequence.png"), sequence_width, sequence_height,
                 2000);
    check_figure(figures / (std::string(id) + "damage.png"), damage_width, damage_height, 2000);
    check_figure(figures / (std::string(id) + "rear_wall_damage_map.png"), damage_map_size.width,
                 damage_map_size.height);
    check_figure(figures / (std::string(id) + "rear_wall_history.png"), history_size.width,
                 history_size.height);
  }
  const std::string text = read_text(html);
  check_self_contained(text);
  for (const auto& id : study.ids) CHECK_THAT(text, Catch::Contains(id));
  CHECK_THAT(text, Catch::Contains("1 run(s) failed"));
  CHECK_THAT(text, Catch::Contains("The coarse-level runs (study.search.multi_fidelity) are left"));
  CHECK_THAT(text, Catch::Contains("1 case(s) are unfinished"));
  CHECK_THAT(text, Catch::Contains("failed: time step below min_dt_s"));
  CHECK_THAT(text, Catch::Contains("HITF-2"));
  CHECK_THAT(text, Catch::Contains("matches the study&#39;s BLE diameter at all 3 points"));
  CHECK_THAT(
      text, Catch::Contains("local workers: 2") && Catch::Contains((root / "study.toml").string()));
  // Provenance: study.json's, the runs' summary.json's and post.json's builds.
  CHECK_THAT(text, Catch::Contains("sphield-study 0.1.0 (git cccc333)"));
  CHECK_THAT(text, Catch::Contains("sphield-solve 0.1.0 (git aaaa111)"));
  CHECK_THAT(text, Catch::Contains("sphield-post 0.1.0 (git bbbb222)"));
  CHECK(read_text(root / "report.md").find("](report_files/ballistic_limit.png)") !=
        std::string::npos);
  clean_up(root);
}

TEST_CASE("sphield-report of an unfinished study says what is missing", "[verification]") {
  const fs::path root = temp_dir("unfinished");
  const auto study = write_study(root, false);
  // No run has a post.json yet.
  for (const auto& id : study.ids) fs::remove(study.dir / "cases" / id / "run" / "post.json");
  const fs::path html = root / "partial.html";
  const auto o = run_report(
      {study.dir.string(), "-o", html.string(), "--materials", materials.string(), "--no-render"},
      root / "report.log");
  INFO(o.log);
  REQUIRE(o.exit_code == 0);
  const std::string text = read_text(html);
  CHECK_THAT(text, Catch::Contains("curve.csv is missing"));
  CHECK_THAT(text, Catch::Contains("the curve is taken from study.json"));
  CHECK_THAT(text, Catch::Contains("no post.json"));
  CHECK_THAT(text, Catch::Contains("Particle figures (impact sequence, damage) are left out"));
  for (const auto& id : study.ids) CHECK_THAT(text, Catch::Contains(id));
  check_figure(root / "partial_files" / "ballistic_limit.png", ballistic_limit_size.width,
               ballistic_limit_size.height);
  CHECK_FALSE(fs::exists(root / "partial_files" / "v3000_a0_d2mm_sequence.png"));
  CHECK(fs::is_regular_file(root / "partial.md"));

  // A study folder with nothing but an empty cases/ folder still gives a report.
  fs::create_directories(root / "bare" / "cases");
  // It has no headline (no critical diameter): written, and said with exit status 2.
  const auto bare =
      run_report({(root / "bare").string(), "-o", (root / "bare.html").string(), "--no-render"},
                 root / "bare.log", false);
  INFO(bare.log);
  REQUIRE(bare.exit_code == 2);
  CHECK_THAT(bare.log, Catch::Contains("warning: Missing: study.json is missing") &&
                           Catch::Contains("error: " + (root / "bare").string() +
                                           ": the study has no curve yet"));
  const std::string bare_text = read_text(root / "bare.html");
  CHECK_THAT(bare_text, Catch::Contains("study.json is missing") &&
                            Catch::Contains("the study has no runs yet"));
  clean_up(root);
}

TEST_CASE("sphield-report: unreadable inputs are said on stderr; no headline exits 2", "[unit]") {
  const fs::path dir = temp_dir("headline");
  const auto c = whipple_case();
  write_synthetic_run(dir / "run", c, true, /*with_post=*/false);
  auto report = [&](const std::string& name, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{
        (dir / "run").string(), "-o",          (dir / (name + ".html")).string(),
        "--no-render",          "--materials", materials.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_report(args, dir / (name + ".log"), false);
  };
  // No post.json: no verdict. Before, the note was only in the report and the exit status 0.
  const auto missing = report("missing", {"-q"});
  INFO(missing.log);
  CHECK(missing.exit_code == 2);
  CHECK(fs::is_regular_file(dir / "missing.html"));
  CHECK_THAT(missing.log, Catch::Contains("warning: No verdict: post.json is missing"));
  CHECK_THAT(
      missing.log,
      Catch::EndsWith("the run has no verdict: post.json is missing or unreadable; " +
                      (dir / "missing.html").string() + " was written with what could be read\n"));
  // An unreadable post.json: the same, its reason on stderr on one line.
  write_text(dir / "run" / "post.json", "{\"perforated\": tru");
  const auto corrupt = report("corrupt");
  INFO(corrupt.log);
  CHECK(corrupt.exit_code == 2);
  CHECK_THAT(corrupt.log,
             Catch::Contains("warning: Missing: ") && Catch::Contains("post.json is unreadable"));
  // An unreadable snapshot beside a good post.json: said, and the verdict stands (exit 0).
  write_text(dir / "run" / "post.json", synthetic_post(c, true).dump(2));
  write_text(dir / "run" / "snapshots" / "000000.h5", "not HDF5");
  const auto snapshot = report("snapshot");
  INFO(snapshot.log);
  CHECK(snapshot.exit_code == 0);
  CHECK_THAT(snapshot.log, Catch::Contains("warning: ") && Catch::Contains("unreadable"));
  clean_up(dir);
}
