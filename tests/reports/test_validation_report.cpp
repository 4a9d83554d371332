// The report of a validation directory (reports/validation_report.hpp): a VAL/ made by the real
// validation driver (studies/validation.hpp) with an in-process stand-in for the runs, reported
// by build_report: headline, confusion matrices, groups, the figure, every shot; an unreadable
// validation.json is an input problem without a headline, not a crash.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "reports/png_info.hpp"
#include "reports/report_builder.hpp"
#include "reports/validation_report.hpp"
#include "studies/executor.hpp"
#include "studies/validation.hpp"

namespace fs = std::filesystem;
namespace st = sphield::studies;
using namespace sphield::reports;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("sphield-valreport-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Three shots on the Christiansen 1993 fig. 2 shield: held at 0.76 d_c, perforated at 1.33 d_c
// (3 km/s), held at 6.5 km/s.
fs::path make_validation(const fs::path& dir) {
  const fs::path csv = dir / "tests.csv";
  std::ofstream(csv)
      << "source,shotID,proj_mat,proj_density,proj_diam,angle,velocity,bumper_mat,bumper_density,"
         "bumper_thick,"
         "standoff,wall_mat,wall_density,wall_yield,wall_thick,result\n"
         "-,-,-,g/cm3,cm,deg,km/s,-,g/cm3,cm,cm,-,g/cm3,ksi,cm,-\n"
         "SeriesA,1,AA2017-T4,2.8,0.20,0,3.0,AA6061-T6,2.713,0.127,10.2,AA2219-T87,2.84,57,0.32,"
         "NP\n"
         "SeriesA,2,AA2017-T4,2.8,0.35,0,3.0,AA6061-T6,2.713,0.127,10.2,AA2219-T87,2.84,57,0.32,P\n"
         "SeriesB,1,AA2017-T4,2.8,0.50,0,6.5,AA6061-T6,2.713,0.127,10.2,AA5154-O,2.84,57,0.32,NP\n"
         "SeriesB,2,AA2017-T4,2.8,0.50,0,6.5,AA6061-T6,2.713,0.127,10.2,AA2219-T87,2.84,57,0.32,"
         "NP\n";
  std::vector<st::SkippedShot> skipped;
  const auto plan = st::plan_validation(st::read_whipple_shots(csv, &skipped), {}, {}, &skipped);
  // Stand-in simulation: perforates everything (right on A2 only).
  st::FunctionExecutor executor(1, [](double, double, double) { return st::Verdict::perforated; });
  st::ValidationRunOptions options;
  options.output_directory = dir / "VAL";
  options.tests_csv = csv;
  (void)st::run_validation(plan, skipped, {}, {}, executor, options);
  return dir / "VAL";
}

}  // namespace

TEST_CASE("sphield-report of a validation directory: confusion, groups, figure, every shot",
          "[unit][validation]") {
  const fs::path dir = temp_dir("ok");
  const fs::path val = make_validation(dir);
  REQUIRE(is_validation_directory(val));
  CHECK_FALSE(is_validation_directory(dir));
  ReportOptions options;
  options.input = val;
  options.output_html = dir / "report.html";
  options.render_particles = false;
  const ReportResult r = build_report(options);
  CHECK(r.missing_headline.empty());
  CHECK(r.input_problems.empty());
  const std::string md = read_text(r.markdown);
  CHECK(md.find("On 3 real test shots the simulation's rear-wall verdict was right for 1 (33 %)") !=
        std::string::npos);
  CHECK(md.find("Whipple BLE on the same shots for 3 (100 %)") != std::string::npos);
  CHECK(md.find("| predicted perforated | 1 | 2 |") != std::string::npos);
  CHECK(md.find("| SeriesA | 2 | 1 (50 %) | 2 (100 %) |") != std::string::npos);
  CHECK(md.find("the rear wall alloy 'AA5154-O' is not in the material library") !=
        std::string::npos);
  REQUIRE(r.figures.size() == 1);
  const auto png = png_size(r.figures[0].png);
  REQUIRE(png);
  CHECK(png->width == 1200);
  CHECK(png->height == 800);
  const std::string html = read_text(r.html);
  CHECK(html.find("<svg") != std::string::npos);  // the plot inlined as SVG
  for (const char* shot : {"SeriesA_1", "SeriesA_2", "SeriesB_2"})
    CHECK(html.find(shot) != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("sphield-report of a validation directory with an unreadable validation.json",
          "[unit][validation]") {
  const fs::path dir = temp_dir("bad");
  const fs::path val = make_validation(dir);
  std::ofstream(val / "validation.json") << "{ not json";
  ReportOptions options;
  options.input = val;
  options.output_html = dir / "report.html";
  options.render_particles = false;
  const ReportResult r = build_report(options);
  CHECK_FALSE(r.missing_headline.empty());
  REQUIRE(r.input_problems.size() == 1);
  CHECK(r.input_problems[0].find("validation.json: unreadable") != std::string::npos);
  fs::remove_all(dir);
}
