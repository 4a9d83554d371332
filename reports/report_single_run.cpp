// The report of one run: verdict, runs row, rear wall and debris, solver summary, figures,
// shield and materials, provenance.
#include <fmt/format.h>

#include "core/particle_file.hpp"
#include "reports/report_sections.hpp"
#include "reports/text_format.hpp"

namespace sphield::reports::detail {

namespace fs = std::filesystem;

namespace {

/// The run's case, from the first snapshot; `error` says why there is none.
struct RunCase {
  std::optional<core::Case> shield_case;
  std::string error = "the run has no snapshot";
};

RunCase run_case_of(const Context& ctx, const RunInputs& run) {
  RunCase out;
  if (run.snapshots.empty()) return out;
  try {
    const auto first = core::read_particle_file(run.snapshots.front());
    fs::path materials = ctx.options.materials_dir;
    if (materials.empty()) materials = core::find_materials_dir(run.snapshots.front());
    auto rc = read_run_case(first.case_toml, run.snapshots.front(), materials);
    out.shield_case = rc.shield_case;
    out.error = rc.error;
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

/// "Verdict": post.json's, said in one paragraph; its absence makes the headline missing.
void verdict_section(Context& ctx, const RunInputs& run, const std::string& name,
                     const std::optional<core::Case>& shield_case, const std::string& label) {
  ctx.doc.heading(2, "Verdict", "verdict");
  if (run.post) {
    const bool perforated = json_bool(*run.post, {"perforated"}).value_or(false);
    const std::string mode = mode_text(json_string(*run.post, {"failure_mode"}).value_or(""));
    ctx.doc.paragraph(fmt::format(
        "{}{}: the rear wall {} (failure mode: {}). Failure means perforation or detached "
        "spall of the rear wall, the criterion of the ballistic limit equations.",
        shield_case ? shield_case->name : name, label.empty() ? "" : ", " + label,
        perforated ? "FAILED" : "held", mode));
    if (run.solver_failed()) {
      const auto t = run.summary ? json_number(*run.summary, {"simulated_time_s"}) : std::nullopt;
      ctx.notice(fmt::format(
          "The solver stopped early ({}){}: the verdict covers only the simulated time and a "
          "\"held\" rear wall may yet fail.",
          run.status(), t ? fmt::format(" after {:.4g} µs", *t * 1e6) : std::string()));
    }
  } else {
    ctx.missing_headline = "the run has no verdict: post.json is missing or unreadable";
    ctx.input_problem("No verdict: post.json is missing (run sphield-post " +
                      run.directory.string() + " -o " + (run.directory / "post.json").string() +
                      ").");
  }
}

/// The run's row of the runs table: post.json's verdict, else "run failed" when the solver
/// failed, else none ("unknown").
RunRow run_row(const RunInputs& run, const std::string& name,
               const std::optional<core::Case>& shield_case) {
  RunRow row;
  row.id = name;
  if (shield_case) {
    row.diameter_m = shield_case->projectile.diameter_m;
    row.velocity_m_s = shield_case->projectile.velocity_m_s;
    row.angle_deg = shield_case->projectile.angle_rad * rad_to_deg;
  }
  row.no_verdict = "unknown";
  if (run.post) {
    row.verdict = json_bool(*run.post, {"perforated"}).value_or(false)
                      ? studies::Verdict::perforated
                      : studies::Verdict::not_perforated;
    row.failure_mode = json_string(*run.post, {"failure_mode"}).value_or("");
  } else if (run.solver_failed()) {
    row.verdict = studies::Verdict::failed;
  }
  row.status = run_status(&run, "");
  row.run = &run;
  return row;
}

}  // namespace

void single_run_report(Context& ctx, const RunInputs& run) {
  const fs::path abs = fs::absolute(run.directory).lexically_normal();
  std::string name = abs.filename().string();
  if (name.empty()) name = abs.parent_path().filename().string();
  const RunCase rc = run_case_of(ctx, run);
  const std::optional<core::Case>& shield_case = rc.shield_case;
  const fs::path materials_dir = !ctx.options.materials_dir.empty() ? ctx.options.materials_dir
                                 : shield_case
                                     ? shield_case->materials_dir
                                     : core::find_materials_dir(run.directory / "case.toml");
  ctx.doc.title =
      "sphield report: run " + name + (shield_case ? " (" + shield_case->name + ")" : "");

  std::string label;
  if (shield_case) {
    const auto& p = shield_case->projectile;
    label = fmt::format("{:.4g} mm {} at {:.4g} km/s, {:g}°", p.diameter_m * 1e3, p.material,
                        p.velocity_m_s * 1e-3, p.angle_rad * rad_to_deg);
  }
  verdict_section(ctx, run, name, shield_case, label);
  for (const auto& m : run.missing) ctx.input_problem("Missing: " + m);
  ctx.doc.table(runs_table({run_row(run, name, shield_case)}));
  if (run.post) post_tables(ctx, *run.post, run.status());
  solver_table(ctx, run);

  ctx.doc.heading(2, "Figures", "figures");
  RunFigureRequest req;
  req.run = &run;
  req.label = label;
  req.materials_dir = materials_dir;
  req.damage_threshold = damage_threshold_of(ctx.options, run.post);
  run_figures(ctx, req);

  ctx.doc.heading(2, "Shield and materials", "shield");
  if (shield_case) {
    shield_tables(ctx, *shield_case, materials_dir, false);
  } else {
    ctx.input_problem("The shield is not described: the case could not be read (" + rc.error +
                      ").");
  }
  ctx.doc.heading(2, "Provenance", "provenance");
  BuildVersions versions;
  run_versions(run, versions);
  std::vector<std::pair<std::string, std::string>> extra = {{"run directory", abs.string()}};
  if (shield_case) {
    extra.push_back({"case", "the resolved case text stored in " + shield_case->source.string()});
  }
  provenance_table(ctx, extra, versions, false);
}

}  // namespace sphield::reports::detail
