#include "reports/validation_report.hpp"

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "reports/plots.hpp"
#include "reports/text_format.hpp"

namespace sphield::reports {
namespace fs = std::filesystem;

namespace {

std::string percent(const nlohmann::json& share) {
  return share.is_number() ? fmt::format("{:.0f} %", 100.0 * share.get<double>()) : "-";
}

std::string text_of(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return "-";
  if (j[key].is_string()) return j[key].get<std::string>();
  return j[key].dump();
}

void confusion_table(Document& doc, const std::string& caption, const nlohmann::json& c) {
  Table t;
  t.caption = caption;
  t.header = {"", "test: perforated", "test: held"};
  t.numeric = {false, true, true};
  t.rows.push_back(
      {"predicted perforated", text_of(c, "true_positive"), text_of(c, "false_positive")});
  t.rows.push_back({"predicted held", text_of(c, "false_negative"), text_of(c, "true_negative")});
  if (c.value("undecided", 0) > 0)
    t.rows.push_back({"no verdict (counted wrong)", "", text_of(c, "undecided")});
  doc.table(t);
}

void share_table(Document& doc, const std::string& caption, const std::string& first,
                 const nlohmann::json& groups) {
  Table t;
  t.caption = caption;
  t.header = {first, "shots", "simulation right", "BLE right"};
  t.numeric = {false, true, true, true};
  for (const auto& [name, g] : groups.items()) {
    t.rows.push_back(
        {name, text_of(g, "shots"),
         fmt::format("{} ({})", text_of(g, "simulation_right"),
                     percent(g["simulation_share_right"])),
         fmt::format("{} ({})", text_of(g, "ble_right"), percent(g["ble_share_right"]))});
  }
  if (!t.rows.empty()) doc.table(t);
}

}  // namespace

bool is_validation_directory(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "validation.json", ec) && fs::is_directory(dir / "shots", ec);
}

namespace {

/// The validation figure: each shot's d / d_c(BLE) against its velocity, by test verdict and
/// whether the simulation agreed.
void validation_figure(const nlohmann::json& j, const fs::path& figures_dir, Document& doc,
                       std::vector<Figure>& figures, ValidationReport& r) {
  const auto& sim = j["simulation"];
  ValidationPlot plot;
  plot.title = fmt::format("Test shots against the BLE: simulation right on {} of {}",
                           text_of(sim, "right"), text_of(sim, "shots"));
  for (const auto& s : j["shots"]) {
    ValidationMarker m;
    m.velocity_m_s = s.value("velocity_m_s", 0.0);
    m.d_over_dc = s.value("d_over_dc_ble", 0.0);
    m.test_perforated = s.value("test_verdict", "") == "perforated";
    if (s.contains("right") && s.value("simulated_verdict", "") != "undecided")
      m.right = s["right"].get<bool>();
    plot.shots.push_back(m);
  }
  doc.heading(2, "Shots against the BLE", "validation-figure");
  if (plot.shots.empty()) return;
  try {
    Figure f = plot_validation(
        plot, figures_dir, "validation",
        "Each test shot at its velocity and its diameter over the BLE's critical diameter "
        "(above 1 the BLE says perforated); triangles up: the test perforated, down: it "
        "held; green: the simulation agreed, red: it did not, grey: no simulated verdict.");
    doc.figure(f);
    figures.push_back(f);
  } catch (const std::exception& e) {
    const std::string text = std::string("validation figure left out: ") + e.what();
    doc.notice(text);
    r.notices.push_back(text);
  }
}

/// Every planned shot, and the shots left out.
void shot_tables(const nlohmann::json& j, Document& doc) {
  doc.heading(2, "Shots", "validation-shots");
  Table t;
  t.caption =
      "Every planned shot (VAL/cases/<shot>/ holds its run, VAL/shots/<shot>.toml its case)";
  t.header = {"shot", "series",    "v (km/s)", "d (mm)", "d / d_c(BLE)",
              "test", "simulated", "BLE",      "right",  "wall (s)"};
  t.numeric = {false, false, true, true, true, false, false, false, false, true};
  for (const auto& s : j["shots"]) {
    const bool has = s.contains("simulated_verdict") && !s["simulated_verdict"].is_null();
    t.rows.push_back(
        {text_of(s, "id"), text_of(s, "series"),
         format_number(s.value("velocity_m_s", 0.0), 1e-3, 4),
         format_number(s.value("diameter_m", 0.0), 1e3, 4),
         format_number(s.value("d_over_dc_ble", 0.0), 1, 3), text_of(s, "test_verdict"),
         has ? text_of(s, "simulated_verdict") : "(not run yet)", text_of(s, "ble_verdict"),
         s.contains("right") ? (s["right"].get<bool>() ? "yes" : "no") : "-",
         s.contains("wall_seconds") ? format_number(s["wall_seconds"].get<double>(), 1, 3) : "-"});
  }
  doc.table(t);
  if (!j["skipped"].empty()) {
    Table sk;
    sk.caption = "Shots left out";
    sk.header = {"line", "shot", "reason"};
    sk.numeric = {true, false, false};
    for (const auto& s : j["skipped"])
      sk.rows.push_back({text_of(s, "line"), text_of(s, "id"), text_of(s, "reason")});
    doc.table(sk);
  }
}

}  // namespace

ValidationReport validation_report(const fs::path& dir, const fs::path& figures_dir, Document& doc,
                                   std::vector<Figure>& figures) {
  ValidationReport r;
  auto problem = [&](const std::string& text) {
    doc.notice(text);
    r.notices.push_back(text);
    r.input_problems.push_back(text);
  };
  doc.title = "sphield validation: " + dir.filename().string();
  if (doc.title.back() == ' ') doc.title = "sphield validation";
  nlohmann::json j;
  try {
    std::ifstream in(dir / "validation.json");
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    problem(fmt::format("{}: unreadable ({})", (dir / "validation.json").string(), e.what()));
    r.missing_headline = "validation.json is unreadable";
    return r;
  }
  doc.heading(1, "Validation against test shots");
  const auto& counts = j["counts"];
  const auto& sim = j["simulation"];
  const auto& ble = j["ble"]["confusion"];
  const int finished = counts.value("finished", 0);
  if (finished == 0) {
    r.missing_headline = "no shot has finished yet";
    problem("no shot has a result yet: the share right cannot be given");
  } else {
    doc.paragraph(fmt::format(
        "On {} real test shots the simulation's rear-wall verdict was right for {} ({}); the "
        "Christiansen Whipple BLE on the same shots for {} ({}). Runs that gave no verdict: {} "
        "(counted wrong).",
        text_of(sim, "shots"), text_of(sim, "right"), percent(sim["share_right"]),
        text_of(ble, "right"), percent(ble["share_right"]), text_of(sim, "undecided")));
  }
  if (counts.value("pending", 0) > 0) {
    const std::string text = fmt::format(
        "{} of {} planned shots have no result yet (the validation is unfinished "
        "or was stopped); the figures cover the {} finished",
        counts.value("pending", 0), counts.value("planned", 0), finished);
    doc.notice(text);
    r.notices.push_back(text);
  }
  doc.bullets(
      {fmt::format("test database: {}", text_of(j, "tests_csv")),
       fmt::format("shots planned {}, finished {}, skipped {} (listed below)",
                   text_of(counts, "planned"), finished, text_of(counts, "skipped")),
       fmt::format("resolution: {} particles through the bumper; end time {} x transit + {} us",
                   text_of(j["settings"], "bumper_particles"),
                   text_of(j["settings"], "transit_factor"),
                   format_number(j["settings"].value("after_arrival_s", 0.0), 1e6, 3))});

  validation_figure(j, figures_dir, doc, figures, r);
  doc.heading(2, "Confusion matrices", "validation-confusion");
  confusion_table(doc, "Simulation (sphield)", sim);
  confusion_table(doc, "BLE (Christiansen 1993 Whipple equation) on the same shots", ble);
  doc.heading(2, "By series and by velocity regime", "validation-groups");
  share_table(doc, "Share right by test series", "series", j["by_series"]);
  share_table(doc,
              "Share right by the BLE's velocity regime (normal velocity: ballistic <= 3 km/s, "
              "intermediate 3-7 km/s, hypervelocity >= 7 km/s)",
              "regime", j["by_regime"]);
  shot_tables(j, doc);
  doc.heading(2, "Provenance", "validation-provenance");
  doc.bullets({fmt::format("sphield-validate {} ({})", text_of(j, "sphield_version"),
                           text_of(j, "git_revision")),
               fmt::format("validation directory: {}", dir.string()),
               fmt::format("report written {}", utc_now())});
  return r;
}

}  // namespace sphield::reports
