#include "reports/report_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>

#include "core/input_error.hpp"
#include "core/particle_file.hpp"
#include "postproc/damage_map.hpp"
#include "reports/ble_curve.hpp"
#include "reports/display.hpp"
#include "reports/html_writer.hpp"
#include "reports/markdown_writer.hpp"
#include "reports/material_records.hpp"
#include "reports/particle_render.hpp"
#include "reports/particle_scene.hpp"
#include "reports/plots.hpp"
#include "reports/png_info.hpp"
#include "reports/run_inputs.hpp"
#include "reports/study_inputs.hpp"
#include "reports/text_format.hpp"
#include "reports/validation_report.hpp"

namespace sphield::reports {

namespace fs = std::filesystem;
using core::ParticleSet;
using nlohmann::json;

namespace {

constexpr double rad_to_deg = 180.0 / std::numbers::pi;
constexpr double default_damage_threshold = 0.9;
const std::array<double, 3> intact_colour{0.80, 0.80, 0.80};
const std::array<double, 3> damaged_colour{1.00, 0.62, 0.11};
const std::array<double, 3> failed_colour{0.12, 0.31, 0.82};

/// The report being built: the document, the figures folder and what was left out.
struct Context {
  const ReportOptions& options;
  fs::path figures_dir;
  Document doc;
  std::vector<std::string> notices;
  std::vector<Figure> figures;
  std::vector<std::string> input_problems;  // the notices about missing or unreadable inputs
  std::string missing_headline;             // why the verdict / curve could not be given

  void notice(const std::string& text) {
    doc.notice(text);
    notices.push_back(text);
  }
  /// A notice about an input that is missing or cannot be read (also said on stderr).
  void input_problem(const std::string& text) {
    notice(text);
    input_problems.push_back(text);
  }
  /// Adds a figure after checking its PNG is there with the size it was drawn at.
  void add_figure(const Figure& f) {
    const auto size = png_size(f.png);
    if (!size) {
      notice(fmt::format("Figure '{}' was not written ({} is missing or not a PNG).", f.id,
                         f.png.filename().string()));
      return;
    }
    if (size->width != f.width || size->height != f.height) {
      notice(fmt::format("Figure '{}' has {}x{} pixels instead of {}x{}; it is shown as it is.",
                         f.id, size->width, size->height, f.width, f.height));
    }
    doc.figure(f);
    figures.push_back(f);
    if (options.progress)
      options.progress(fmt::format("figure {} ({}x{})", f.png.string(), f.width, f.height));
  }
  [[nodiscard]] bool can_render() const { return options.render_particles && display_available(); }
  [[nodiscard]] std::string no_render_reason() const {
    if (!options.render_particles)
      return options.no_render_reason.empty() ? "rendering was switched off (--no-render)"
                                              : options.no_render_reason;
    return options.no_render_reason.empty() ? "no X display (DISPLAY is unset)"
                                            : options.no_render_reason;
  }
};

std::string safe_id(const std::string& text) {
  std::string out;
  for (char c : text) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return out;
}

std::string verdict_text(const std::string& verdict) {
  if (verdict == "perforated") return "perforated";
  if (verdict == "not_perforated") return "not perforated";
  if (verdict == "failed") return "run failed";
  return verdict;
}

std::string mode_text(const std::string& mode) {
  if (mode == "detached_spall") return "detached spall";
  return mode.empty() ? "-" : mode;
}

std::string mm(double m) { return fmt::format("{:.4g} mm", m * 1e3); }
std::string km_s(double v) { return fmt::format("{:.4g} km/s", v * 1e-3); }

std::string format_time_us(double t) { return fmt::format("t = {:.3g} µs", t * 1e6); }

double damage_threshold_of(const ReportOptions& options, const std::optional<json>& post) {
  if (options.damage_threshold) return *options.damage_threshold;
  if (post) {
    if (auto t = json_number(*post, {"thresholds", "damage_threshold"})) return *t;
  }
  return default_damage_threshold;
}

// ---------------------------------------------------------------------------------------------
// Tables

struct RunRow {
  std::string id;
  std::optional<double> diameter_m, velocity_m_s, angle_deg;
  std::string verdict;  // study vocabulary
  std::string failure_mode;
  std::optional<double> wall_seconds;
  std::string status;  // solver status, run message, what is missing
  const RunInputs* run = nullptr;
};

Table runs_table(const std::vector<RunRow>& rows) {
  Table t;
  t.caption = "Runs";
  t.header = {"run",
              "diameter (mm)",
              "velocity (km/s)",
              "angle (deg)",
              "verdict",
              "failure mode",
              "hole diameter (mm)",
              "spall mass (g)",
              "debris leading edge (km/s)",
              "debris radial (km/s)",
              "energy error (%)",
              "wall time (s)",
              "status"};
  t.numeric = {false, true, true, true, false, false, true, true, true, true, true, true, false};
  for (const auto& r : rows) {
    const json* post = r.run != nullptr && r.run->post ? &*r.run->post : nullptr;
    const json* summary = r.run != nullptr && r.run->summary ? &*r.run->summary : nullptr;
    auto post_number = [&](std::initializer_list<const char*> path) {
      return post != nullptr ? json_number(*post, path) : std::nullopt;
    };
    std::optional<double> energy =
        summary != nullptr ? json_number(*summary, {"energy", "relative_error"}) : std::nullopt;
    std::optional<double> wall = r.wall_seconds;
    if (!wall && summary != nullptr) wall = json_number(*summary, {"wall_seconds"});
    t.rows.push_back(
        {r.id, format_number(r.diameter_m, 1e3, 5), format_number(r.velocity_m_s, 1e-3, 4),
         format_number(r.angle_deg, 1, 3), verdict_text(r.verdict), mode_text(r.failure_mode),
         format_number(post_number({"rear_wall", "hole_diameter_m"}), 1e3, 4),
         format_number(post_number({"rear_wall", "spall_mass_kg"}), 1e3, 4),
         format_number(post_number({"debris_cloud", "leading_edge_velocity_m_s"}), 1e-3, 4),
         format_number(post_number({"debris_cloud", "radial_velocity_m_s"}), 1e-3, 4),
         format_number(energy, 100, 3), format_number(wall, 1, 4), r.status});
  }
  return t;
}

/// The run's status for the table: the solver's status, else what is missing.
std::string run_status(const RunInputs* run, const std::string& message) {
  std::vector<std::string> parts;
  if (!message.empty()) parts.push_back(message);
  if (run == nullptr) {
    parts.push_back("no run directory");
  } else {
    if (!run->summary)
      parts.push_back("no summary.json");
    else
      parts.push_back(run->status().empty() ? "no status" : run->status());
    if (!run->post) parts.push_back("no post.json");
  }
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? "; " : "") + parts[i];
  return out;
}

void shield_tables(Context& ctx, const core::Case& c, const fs::path& materials_dir, bool study) {
  Table layers;
  layers.caption =
      "Shield (front to back; positions along the impact axis from the bumper's front face)";
  layers.header = {"layer",           "material",   "thickness (mm)",   "gap (mm)",
                   "front face (mm)", "width (mm)", "layup angle (deg)"};
  layers.numeric = {false, false, true, true, true, true, true};
  for (const auto& l : c.layers) {
    layers.rows.push_back({l.name, l.material, format_number(l.thickness_m, 1e3, 4),
                           format_number(l.gap_m, 1e3, 4), format_number(l.front_m, 1e3, 5),
                           format_number(l.width_m, 1e3, 4),
                           format_number(l.layup_angle_rad, rad_to_deg, 3)});
  }
  ctx.doc.table(layers);
  const auto& p = c.projectile;
  Table threat;
  threat.caption = study
                       ? "Projectile of the base case (the study varies its diameter and velocity)"
                       : "Projectile";
  threat.header = {"material",        "shape",       "diameter (mm)",
                   "velocity (km/s)", "angle (deg)", "standoff (mm)"};
  threat.numeric = {false, false, true, true, true, true};
  threat.rows.push_back({p.material, core::to_string(p.shape), format_number(p.diameter_m, 1e3, 5),
                         format_number(p.velocity_m_s, 1e-3, 4),
                         format_number(p.angle_rad, rad_to_deg, 3),
                         format_number(p.standoff_m, 1e3, 4)});
  ctx.doc.table(threat);
  Table settings;
  settings.caption = "Case settings";
  settings.header = {"setting", "value"};
  settings.rows = {
      {"case", c.name + " (" + c.source.string() + ")"},
      {"dimension", core::to_string(c.dimension)},
      {"particle spacing", mm(c.spacing_m)},
      {"end time", fmt::format("{:.4g} µs", c.end_time_s * 1e6)},
      {"kernel", core::to_string(c.solver.kernel)},
      {"artificial stress", c.solver.artificial_stress
                                ? fmt::format("on (ε = {:g})", c.solver.artificial_stress_epsilon)
                                : "off"},
      {"artificial viscosity",
       fmt::format("α = {:g}, β = {:g}", c.solver.artificial_viscosity_alpha,
                   c.solver.artificial_viscosity_beta)},
      {"material models", c.solver.material_model},
      {"materials folder", materials_dir.string()}};
  ctx.doc.table(settings);

  // Materials with their sources.
  std::map<std::string, std::vector<std::string>> used_by;
  used_by[p.material].push_back("projectile");
  for (const auto& l : c.layers) used_by[l.material].push_back(l.name);
  Table materials;
  materials.caption = "Materials and the sources of their constants (materials/<name>.toml)";
  materials.header = {"material", "used by", "model", "density", "section", "source", "notes"};
  for (const auto& [name, users] : used_by) {
    std::string who;
    for (std::size_t i = 0; i < users.size(); ++i) who += (i ? ", " : "") + users[i];
    const auto record = read_material_record(materials_dir, name);
    if (!record.error.empty()) {
      materials.rows.push_back({name, who, "-", "-", "-", "-", record.error});
      ctx.notices.push_back("material " + name + ": " + record.error);
      ctx.input_problems.push_back(ctx.notices.back());
      continue;
    }
    bool first = true;
    for (const auto& s : record.sections) {
      materials.rows.push_back({first ? name : "", first ? who : "", first ? record.model : "",
                                first ? record.density : "", s.section,
                                s.source.empty() ? "(no source given)" : s.source, s.notes});
      first = false;
    }
  }
  ctx.doc.table(materials);
}

void solver_table(Context& ctx, const RunInputs& run) {
  if (!run.summary) return;
  const json& s = *run.summary;
  Table t;
  t.caption = "Solver summary (summary.json)";
  t.header = {"quantity", "value"};
  auto row = [&](const std::string& name, const std::string& value) {
    t.rows.push_back({name, value});
  };
  row("status", run.status().empty() ? "-" : run.status());
  row("particles", format_number(json_number(s, {"particles"}), 1, 10));
  row("steps", format_number(json_number(s, {"steps"}), 1, 10));
  row("simulated time (µs)", format_number(json_number(s, {"simulated_time_s"}), 1e6, 5));
  row("wall time (s)", format_number(json_number(s, {"wall_seconds"}), 1, 5));
  row("threads", format_number(json_number(s, {"threads"}), 1, 4));
  row("particle-steps per second",
      format_number(json_number(s, {"particle_steps_per_second"}), 1, 4));
  row("energy initial / final (J)", format_number(json_number(s, {"energy", "initial_j"}), 1, 6) +
                                        " / " +
                                        format_number(json_number(s, {"energy", "final_j"}), 1, 6));
  row("energy relative error (%)",
      format_number(json_number(s, {"energy", "relative_error"}), 100, 3));
  auto vec_text = [&](const char* key) {
    if (!s.contains("momentum") || !s["momentum"].contains(key)) return std::string("-");
    const auto& m = s["momentum"][key];
    if (m.is_number()) return fmt::format("{:.5g}", m.get<double>());
    if (m.is_array()) {
      std::string out = "(";
      for (std::size_t i = 0; i < m.size(); ++i)
        out += (i ? ", " : "") +
               (m[i].is_number() ? fmt::format("{:.5g}", m[i].get<double>()) : std::string("?"));
      return out + ")";
    }
    return std::string("-");
  };
  row("momentum initial (kg m/s)", vec_text("initial_kg_m_s"));
  row("momentum final (kg m/s)", vec_text("final_kg_m_s"));
  ctx.doc.table(t);
}

void post_tables(Context& ctx, const json& post, const std::string& solver_status) {
  Table t;
  t.caption = "Rear wall and debris cloud (post.json)";
  t.header = {"quantity", "value"};
  auto row = [&](const std::string& name, const std::string& value) {
    t.rows.push_back({name, value});
  };
  row("perforated (BLE sense: perforation or detached spall)",
      json_bool(post, {"perforated"}).value_or(false) ? "yes" : "no");
  row("failure mode", mode_text(json_string(post, {"failure_mode"}).value_or("")));
  row("first failure at (µs)", format_number(json_number(post, {"failure_time_s"}), 1e6, 4));
  row("rear wall failed fraction (%)",
      format_number(json_number(post, {"rear_wall", "failed_fraction"}), 100, 4));
  row("hole diameter (mm)",
      format_number(json_number(post, {"rear_wall", "hole_diameter_m"}), 1e3, 4));
  row("spall mass (g)", format_number(json_number(post, {"rear_wall", "spall_mass_kg"}), 1e3, 4));
  row("max rear-face deflection (mm)",
      format_number(json_number(post, {"rear_wall", "max_deflection_m"}), 1e3, 4));
  row("debris cloud mass (g)",
      format_number(json_number(post, {"debris_cloud", "mass_kg"}), 1e3, 4));
  row("debris fragments", format_number(json_number(post, {"debris_cloud", "fragments"}), 1, 8));
  row("debris leading-edge velocity (km/s)",
      format_number(json_number(post, {"debris_cloud", "leading_edge_velocity_m_s"}), 1e-3, 4));
  row("debris radial velocity (km/s)",
      format_number(json_number(post, {"debris_cloud", "radial_velocity_m_s"}), 1e-3, 4));
  row("debris half-angle (deg)",
      format_number(json_number(post, {"debris_cloud", "half_angle_deg"}), 1, 3));
  row("debris measured at (µs)",
      format_number(json_number(post, {"debris_cloud", "reference_time_s"}), 1e6, 4));
  row("damage threshold",
      format_number(json_number(post, {"thresholds", "damage_threshold"}), 1, 3));
  ctx.doc.table(t);
  if (post.contains("layers") && post["layers"].is_array() && !post["layers"].empty()) {
    Table layers;
    layers.caption = "Every layer (post.json layers, maxima over the snapshots)";
    layers.header = {"layer",          "failure mode",        "through path", "hole diameter (mm)",
                     "spall mass (g)", "max deflection (mm)", "failed (%)"};
    layers.numeric = {false, false, false, true, true, true, true};
    for (const auto& l : post["layers"]) {
      layers.rows.push_back({json_string(l, {"name"}).value_or("?"),
                             mode_text(json_string(l, {"failure_mode"}).value_or("")),
                             json_bool(l, {"through_path"}).value_or(false) ? "yes" : "no",
                             format_number(json_number(l, {"hole_diameter_m"}), 1e3, 4),
                             format_number(json_number(l, {"spall_mass_kg"}), 1e3, 4),
                             format_number(json_number(l, {"max_deflection_m"}), 1e3, 4),
                             format_number(json_number(l, {"failed_fraction"}), 100, 4)});
    }
    ctx.doc.table(layers);
  }
  if (post.contains("warnings") && post["warnings"].is_array()) {
    for (const auto& w : post["warnings"]) {
      if (!w.is_string()) continue;
      const std::string text = w.get<std::string>();
      if (!solver_status.empty() && text.find(solver_status) != std::string::npos)
        continue;  // said already
      ctx.notice("sphield-post: " + text);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Figures of one run

/// `panels` snapshot indices spread evenly over n snapshots, first and last included.
std::vector<std::size_t> pick_snapshots(std::size_t n, int panels) {
  std::vector<std::size_t> out;
  if (n == 0) return out;
  const std::size_t k = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(panels, 1)));
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t index =
        k == 1 ? n - 1
               : static_cast<std::size_t>(std::llround(static_cast<double>(i) * (n - 1) / (k - 1)));
    if (out.empty() || out.back() != index) out.push_back(index);
  }
  return out;
}

std::string body_name(const ParticleSet& p, int body) {
  return body >= 0 && static_cast<std::size_t>(body) < p.body_names.size()
             ? p.body_names[static_cast<std::size_t>(body)]
             : fmt::format("body {}", body);
}

/// Material name of each body, from the particles.
std::map<int, std::string> body_materials(const ParticleSet& p) {
  std::map<int, std::string> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (out.count(p.body[i]) != 0) continue;
    const auto m = static_cast<std::size_t>(p.material[i]);
    out[p.body[i]] = p.material[i] >= 0 && m < p.material_names.size() ? p.material_names[m] : "";
  }
  return out;
}

struct RunFigureRequest {
  const RunInputs* run = nullptr;
  std::string prefix;  // figure id prefix ("" for a single run)
  std::string label;   // "d = 3 mm, 6.5 km/s"
  fs::path materials_dir;
  double damage_threshold = default_damage_threshold;
};

void damage_state_table(Context& ctx, const ParticleSet& last, double threshold) {
  const auto states = damage_states(last, threshold);
  std::map<int, StateCounts> per_body;
  StateCounts all;
  for (std::size_t i = 0; i < last.size(); ++i) {
    auto& c = per_body[last.body[i]];
    for (StateCounts* s : {&c, &all}) {
      if (states[i] == DamageState::failed)
        ++s->failed;
      else if (states[i] == DamageState::damaged)
        ++s->damaged;
      else
        ++s->intact;
    }
  }
  Table t;
  t.caption = fmt::format(
      "Damage state of the particles at {} (damaged: damage ≥ {:g} and not failed; failed: "
      "limiting specific dissipation, seed eq. 8)",
      format_time_us(last.time_s), threshold);
  t.header = {"body", "particles", "intact", "damaged", "failed", "damaged (%)", "failed (%)"};
  t.numeric = {false, true, true, true, true, true, true};
  auto row = [&](const std::string& name, const StateCounts& c) {
    const double n = static_cast<double>(std::max<std::size_t>(c.total(), 1));
    t.rows.push_back({name, std::to_string(c.total()), std::to_string(c.intact),
                      std::to_string(c.damaged), std::to_string(c.failed),
                      fmt::format("{:.2f}", 100.0 * static_cast<double>(c.damaged) / n),
                      fmt::format("{:.2f}", 100.0 * static_cast<double>(c.failed) / n)});
  };
  for (const auto& [body, c] : per_body) row(body_name(last, body), c);
  row("all", all);
  ctx.doc.table(t);
}

void history_figure(Context& ctx, const RunFigureRequest& req) {
  const json& post = *req.run->post;
  if (!post.contains("time_series") || !post["time_series"].is_array() ||
      post["time_series"].empty()) {
    ctx.notice("post.json has no time series: the rear-wall history is left out.");
    return;
  }
  HistoryPlot plot;
  plot.title = "Rear wall over time" + (req.label.empty() ? std::string() : " — " + req.label);
  for (const auto& e : post["time_series"]) {
    HistoryPoint p;
    p.time_s = json_number(e, {"time_s"}).value_or(0);
    p.deflection_m = json_number(e, {"rear_wall", "max_deflection_m"}).value_or(0);
    p.failed_fraction = json_number(e, {"rear_wall", "failed_fraction"}).value_or(0);
    plot.points.push_back(p);
  }
  plot.failure_time_s = json_number(post, {"failure_time_s"});
  try {
    ctx.add_figure(plot_history(
        plot, ctx.figures_dir, req.prefix + "rear_wall_history",
        std::string("Rear wall over time: the largest rear-face deflection and the failed "
                    "(broken) fraction of the rear wall's mass at each snapshot (post.json "
                    "time series)") +
            (plot.failure_time_s ? "; the dotted line marks the first snapshot showing failure."
                                 : "; no snapshot shows the rear wall failed.")));
  } catch (const std::exception& e) {
    ctx.notice(std::string("The rear-wall history is left out: ") + e.what());
  }
}

void damage_map_figure(Context& ctx, const RunFigureRequest& req, const ParticleSet* last,
                       const postproc::ShieldFrame* frame) {
  DamageMapPlot plot;
  plot.damage_threshold = req.damage_threshold;
  std::string from;
  core::Dimension dimension = frame != nullptr ? frame->dimension : core::Dimension::axisymmetric;
  if (!req.run->damage_map_csv.empty()) {
    try {
      plot.rows = read_damage_map_csv(req.run->damage_map_csv);
      from = "post/rear_wall_damage.csv";
    } catch (const std::exception& e) {
      ctx.input_problem(std::string("post/rear_wall_damage.csv is unreadable: ") + e.what());
    }
  }
  if (plot.rows.empty() && last != nullptr && frame != nullptr && !frame->layers.empty()) {
    plot.rows = [&] {
      std::vector<DamageMapRow> rows;
      for (const auto& b :
           postproc::damage_map(*last, *frame, frame->rear_wall_index(), req.damage_threshold)) {
        rows.push_back({b.lateral_min_m, b.lateral_max_m, static_cast<double>(b.particles),
                        b.mass_kg, b.failed_fraction, b.damaged_fraction, b.mean_damage,
                        b.max_damage});
      }
      return rows;
    }();
    from = "the last snapshot";
  }
  if (plot.rows.empty()) {
    ctx.notice(
        "No rear-wall damage map: neither post/rear_wall_damage.csv nor a snapshot to compute it "
        "from.");
    return;
  }
  plot.lateral_label =
      dimension == core::Dimension::planar ? "lateral position x (mm)" : "radius r (mm)";
  plot.title = "Rear-wall damage map" + (req.label.empty() ? std::string() : " — " + req.label);
  try {
    ctx.add_figure(plot_damage_map(
        plot, ctx.figures_dir, req.prefix + "rear_wall_damage_map",
        fmt::format("Rear-wall damage map from {}: per lateral bin, the mass fractions that "
                    "failed and that are broken (failed or damage ≥ {:g}), and the mean and "
                    "largest damage.",
                    from, req.damage_threshold)));
  } catch (const std::exception& e) {
    ctx.notice(std::string("The rear-wall damage map is left out: ") + e.what());
  }
}

Panel make_panel(std::string title, ScenePoints points, const SceneGeometry& g, ViewBox view,
                 Orientation o, std::size_t scale, std::array<double, 4> viewport) {
  Panel p;
  p.title = std::move(title);
  p.points = std::move(points);
  p.particle_size_m = g.frame.spacing_m;
  p.view = view;
  p.outlines = layer_outlines(g, o);
  p.scale = scale;
  p.viewport = viewport;
  p.axis_note = o == Orientation::axial_horizontal ? "impact direction →"
                                                   : "impact direction ↓ (from the top)";
  return p;
}

void particle_figures(Context& ctx, const RunFigureRequest& req) {
  const RunInputs& run = *req.run;
  if (run.snapshots.empty()) {
    ctx.notice("The run has no snapshots: the impact sequence and damage figures are left out.");
    return;
  }
  ParticleSet first;
  try {
    first = core::read_particle_file(run.snapshots.front());
  } catch (const std::exception& e) {
    ctx.input_problem(std::string("The first snapshot is unreadable, no particle figures: ") +
                      e.what());
    return;
  }
  // The frame: from the case stored in the snapshot, else from the particles.
  postproc::ShieldFrame frame;
  std::optional<core::Case> shield_case;
  {
    const auto rc = read_run_case(first.case_toml, run.snapshots.front(), req.materials_dir);
    shield_case = rc.shield_case;
    std::vector<std::string> warnings;
    try {
      frame = shield_case ? postproc::frame_from_case(*shield_case, first, &warnings)
                          : postproc::frame_from_particles(first);
    } catch (const std::exception& e) {
      ctx.input_problem(
          std::string(
              "The shield's layers cannot be found in the snapshot, no particle figures: ") +
          e.what());
      return;
    }
    if (!shield_case)
      ctx.input_problem("The case stored in the snapshot is unreadable (" + rc.error +
                        "); the layers are taken from the particles.");
    for (const auto& w : warnings) ctx.notice("Shield frame: " + w);
  }
  const SceneGeometry g = scene_geometry(frame, first);
  std::optional<ParticleSet> last_set;
  const auto load_last = [&]() -> const ParticleSet* {
    if (!last_set) {
      try {
        last_set =
            run.snapshots.size() == 1 ? first : core::read_particle_file(run.snapshots.back());
      } catch (const std::exception& e) {
        ctx.input_problem(std::string("The last snapshot is unreadable: ") + e.what());
        return nullptr;
      }
    }
    return &*last_set;
  };

  const bool render = ctx.can_render();
  if (!render) {
    ctx.notice(
        "Particle figures (impact sequence, damage) are left out: " + ctx.no_render_reason() + ".");
  }

  if (render) {
    // Impact sequence (seed Fig. 2).
    double v_max = shield_case ? shield_case->projectile.velocity_m_s * 1e-3 : 0.0;
    if (!(v_max > 0))
      v_max = std::max(max_value(speed_points(first, g, Orientation::axial_horizontal)), 1e-3);
    const auto picks =
        pick_snapshots(run.snapshots.size(), std::clamp(ctx.options.sequence_panels, 4, 6));
    PanelFigure seq;
    seq.width = sequence_width;
    seq.height = sequence_height;
    seq.title = "Impact sequence, particles coloured by speed" +
                (req.label.empty() ? std::string() : " — " + req.label);
    seq.scales.push_back(ContinuousScale{"|v| (km/s)", 0.0, v_max, ColourMap::turbo});
    if (picks.size() < 4) {
      ctx.notice(fmt::format(
          "The run has {} snapshot(s): the impact sequence shows {} time(s) instead of 4-6.",
          run.snapshots.size(), picks.size()));
    }
    const int columns = picks.size() <= 3   ? static_cast<int>(picks.size())
                        : picks.size() == 4 ? 2
                                            : 3;
    const int rows = static_cast<int>((picks.size() + static_cast<std::size_t>(columns) - 1) /
                                      static_cast<std::size_t>(columns));
    const auto viewports = grid_viewports(rows, columns, static_cast<int>(picks.size()));
    const ViewBox whole = whole_view(g, Orientation::axial_horizontal);
    std::vector<double> times;
    bool sequence_ok = true;
    for (std::size_t k = 0; k < picks.size(); ++k) {
      try {
        const ParticleSet p =
            picks[k] == 0 ? first : core::read_particle_file(run.snapshots[picks[k]]);
        times.push_back(p.time_s);
        seq.panels.push_back(make_panel(format_time_us(p.time_s),
                                        speed_points(p, g, Orientation::axial_horizontal), g, whole,
                                        Orientation::axial_horizontal, 0, viewports[k]));
        if (picks[k] + 1 == run.snapshots.size()) last_set = p;
      } catch (const std::exception& e) {
        ctx.input_problem(
            fmt::format("Snapshot {} is unreadable, the impact sequence is left out: {}",
                        run.snapshots[picks[k]].filename().string(), e.what()));
        sequence_ok = false;
        break;
      }
    }
    if (sequence_ok) {
      const fs::path png = ctx.figures_dir / (req.prefix + "sequence.png");
      try {
        render_panel_figure(seq, png);
        std::string list;
        for (std::size_t i = 0; i < times.size(); ++i)
          list += (i ? ", " : "") + fmt::format("{:.3g}", times[i] * 1e6);
        ctx.add_figure(
            {req.prefix + "sequence",
             fmt::format(
                 "Impact sequence at t = {} µs: particles coloured by speed |v| (0 to the impact "
                 "speed {:.3g} km/s, faster particles saturate), the layers' original outlines in "
                 "grey. "
                 "{}; the impact travels left to right.",
                 list, v_max,
                 g.frame.dimension == core::Dimension::axisymmetric
                     ? "Axisymmetric run: the (r, axis) half-plane is mirrored about the axis"
                 : g.frame.dimension == core::Dimension::three_d
                     ? "3-D run: the slice |y| ≤ 0.75 spacing through the axis"
                     : "Planar run"),
             png,
             {},
             seq.width,
             seq.height});
      } catch (const std::exception& e) {
        ctx.notice(std::string("The impact sequence could not be rendered: ") + e.what());
      }
    }
  }

  const ParticleSet* last = load_last();
  if (last == nullptr) return;

  if (render) {
    // Damage states (seed Fig. 3): the whole shield at mid-time and at the end, the rear wall close
    // up.
    const CategoricalScale states{
        "particle state",
        {"intact", fmt::format("damaged (≥ {:g})", req.damage_threshold), "failed"},
        {intact_colour, damaged_colour, failed_colour}};
    PanelFigure fig;
    fig.width = damage_width;
    fig.height = damage_height;
    fig.title = "Damage in the shield" + (req.label.empty() ? std::string() : " — " + req.label);
    fig.scales.push_back(states);
    const ViewBox whole = whole_view(g, Orientation::axial_horizontal);
    std::optional<ParticleSet> mid;
    if (run.snapshots.size() >= 3) {
      try {
        mid = core::read_particle_file(run.snapshots[run.snapshots.size() / 2]);
      } catch (const std::exception& e) {
        ctx.input_problem(std::string("The middle snapshot is unreadable: ") + e.what());
      }
    }
    StateCounts counts;
    const auto last_points =
        state_points(*last, g, Orientation::axial_horizontal, req.damage_threshold, &counts);
    if (mid) {
      fig.panels.push_back(
          make_panel(format_time_us(mid->time_s),
                     state_points(*mid, g, Orientation::axial_horizontal, req.damage_threshold), g,
                     whole, Orientation::axial_horizontal, 0, {0, 0.5, 0.5, 1}));
      fig.panels.push_back(make_panel(format_time_us(last->time_s), last_points, g, whole,
                                      Orientation::axial_horizontal, 0, {0.5, 0.5, 1, 1}));
    } else {
      fig.panels.push_back(make_panel(format_time_us(last->time_s), last_points, g, whole,
                                      Orientation::axial_horizontal, 0, {0, 0.5, 1, 1}));
    }
    const std::size_t rear = frame.rear_wall_index();
    fig.panels.push_back(
        make_panel(fmt::format("rear wall '{}' close up, {}", frame.rear_wall().name,
                               format_time_us(last->time_s)),
                   state_points(*last, g, Orientation::lateral_horizontal, req.damage_threshold), g,
                   layer_view(g, rear, Orientation::lateral_horizontal),
                   Orientation::lateral_horizontal, 0, {0, 0, 1, 0.5}));
    const fs::path png = ctx.figures_dir / (req.prefix + "damage.png");
    try {
      render_panel_figure(fig, png);
      const double n = static_cast<double>(std::max<std::size_t>(counts.total(), 1));
      ctx.add_figure(
          {req.prefix + "damage",
           fmt::format(
               "Damage in the shield: intact (grey), damaged (orange: damage ≥ {:g}, not failed) "
               "and "
               "failed particles (blue: limiting specific dissipation, seed eq. 8){}; below, the "
               "rear "
               "wall close up (lateral position across, the impact from the top). At {}: {:.1f} % "
               "intact, {:.1f} % damaged, {:.1f} % failed of {} particles.",
               req.damage_threshold,
               mid ? fmt::format(", at {} and {}", format_time_us(mid->time_s),
                                 format_time_us(last->time_s))
                   : "",
               format_time_us(last->time_s), 100.0 * static_cast<double>(counts.intact) / n,
               100.0 * static_cast<double>(counts.damaged) / n,
               100.0 * static_cast<double>(counts.failed) / n, counts.total()),
           png,
           {},
           fig.width,
           fig.height});
    } catch (const std::exception& e) {
      ctx.notice(std::string("The damage figure could not be rendered: ") + e.what());
    }

    // Composite layers: the damage-tensor components.
    const auto materials = body_materials(first);
    std::vector<std::size_t> composite_layers;
    for (std::size_t k = 0; k < frame.layers.size(); ++k) {
      const auto it = materials.find(frame.layers[k].body);
      if (it == materials.end() || it->second.empty()) continue;
      if (read_material_record(req.materials_dir, it->second).model == "composite_damage")
        composite_layers.push_back(k);
    }
    if (!composite_layers.empty()) {
      const bool has_fields = last->scalars.count("damage_x") != 0 &&
                              last->scalars.count("damage_y") != 0 &&
                              last->scalars.count("damage_xy") != 0;
      if (!has_fields) {
        ctx.notice(
            "The run has composite layers but its snapshots carry no damage_x, damage_y, "
            "damage_xy: the "
            "damage-tensor figure is left out.");
      } else {
        for (std::size_t layer : composite_layers) {
          PanelFigure cf;
          cf.width = composite_width;
          cf.height = composite_height;
          const auto& lf = frame.layers[layer];
          cf.title = fmt::format("Damage tensor of the composite layer '{}', {}", lf.name,
                                 format_time_us(last->time_s)) +
                     (req.label.empty() ? std::string() : " — " + req.label);
          cf.scales.push_back(ContinuousScale{"damage (-)", 0.0, 1.0, ColourMap::viridis});
          const ViewBox view = layer_view(g, layer, Orientation::lateral_horizontal);
          const std::vector<std::pair<std::string, std::string>> components = {
              {"damage_x", "ω_x (in-plane, laminate 1)"},
              {"damage_y", "ω_y (through the thickness)"},
              {"damage_xy", "|ω_xy| (shear)"}};
          const auto viewports = grid_viewports(3, 1, 3);
          std::string maxima;
          for (std::size_t c = 0; c < components.size(); ++c) {
            auto points = field_points(*last, g, Orientation::lateral_horizontal,
                                       components[c].first, {lf.body});
            maxima += fmt::format("{}{} max {:.3g}", c ? ", " : "", components[c].first,
                                  max_value(points));
            cf.panels.push_back(make_panel(components[c].second, std::move(points), g, view,
                                           Orientation::lateral_horizontal, 0, viewports[c]));
          }
          const std::string id = req.prefix + "composite_damage" +
                                 (composite_layers.size() > 1 ? "_" + safe_id(lf.name) : "");
          const fs::path cpng = ctx.figures_dir / (id + ".png");
          try {
            render_panel_figure(cf, cpng);
            ctx.add_figure(
                {id,
                 fmt::format(
                     "Damage-tensor components of the composite layer '{}' at {} (seed eqs 10-11, "
                     "damage_x, damage_y, damage_xy in the section plane; layer close up, the "
                     "impact "
                     "from the top): {}.",
                     lf.name, format_time_us(last->time_s), maxima),
                 cpng,
                 {},
                 cf.width,
                 cf.height});
          } catch (const std::exception& e) {
            ctx.notice(std::string("The composite damage figure could not be rendered: ") +
                       e.what());
          }
        }
      }
    }
  }
  damage_state_table(ctx, *last, req.damage_threshold);
  damage_map_figure(ctx, req, last, &frame);
}

void run_figures(Context& ctx, const RunFigureRequest& req) {
  particle_figures(ctx, req);
  if (req.run->snapshots.empty()) damage_map_figure(ctx, req, nullptr, nullptr);
  if (req.run->post) history_figure(ctx, req);
}

// ---------------------------------------------------------------------------------------------
// Provenance

/// The sphield builds that made a report's inputs: "0.1.0 (git 8f48aec)" per distinct build,
/// from the files' sphield_version and git_revision (older files: the version text alone).
struct BuildVersions {
  std::set<std::string> study;  // study.json
  std::set<std::string> solve;  // summary.json
  std::set<std::string> post;   // post.json
};

std::optional<std::string> build_of(const nlohmann::json& j) {
  const auto version = json_string(j, {"sphield_version"});
  if (!version || version->empty()) return std::nullopt;
  const auto revision = json_string(j, {"git_revision"});
  return revision && !revision->empty() ? fmt::format("{} (git {})", *version, *revision)
                                        : *version;
}

void run_versions(const RunInputs& run, BuildVersions& versions) {
  if (run.summary) {
    if (auto v = build_of(*run.summary)) versions.solve.insert(*v);
  }
  if (run.post) {
    if (auto v = build_of(*run.post)) versions.post.insert(*v);
  }
}

std::string joined(const std::set<std::string>& items) {
  std::string out;
  for (const auto& v : items) out += (out.empty() ? "" : ", ") + v;
  return out;
}

void provenance_table(Context& ctx, const std::vector<std::pair<std::string, std::string>>& extra,
                      const BuildVersions& versions, bool study) {
  Table t;
  t.caption = "Provenance";
  t.header = {"item", "value"};
  t.rows.push_back({"report made by", fmt::format("sphield-report {} (git {})", SPHIELD_VERSION,
                                                  SPHIELD_GIT_REVISION)});
  if (study) {
    t.rows.push_back({"study run by", versions.study.empty()
                                          ? "- (study.json records no version)"
                                          : "sphield-study " + joined(versions.study)});
  }
  t.rows.push_back({"runs solved by", versions.solve.empty()
                                          ? "- (summary.json records no version)"
                                          : "sphield-solve " + joined(versions.solve)});
  t.rows.push_back({"runs post-processed by", versions.post.empty()
                                                  ? "- (post.json records no version)"
                                                  : "sphield-post " + joined(versions.post)});
  for (const auto& e : extra) t.rows.push_back({e.first, e.second});
  t.rows.push_back({"input", fs::absolute(ctx.options.input).lexically_normal().string()});
  t.rows.push_back({"date", utc_now()});
  if (!ctx.options.command_line.empty()) t.rows.push_back({"command", ctx.options.command_line});
  ctx.doc.table(t);
}

// ---------------------------------------------------------------------------------------------
// The two kinds of report

void single_run_report(Context& ctx, const RunInputs& run) {
  const fs::path abs = fs::absolute(run.directory).lexically_normal();
  std::string name = abs.filename().string();
  if (name.empty()) name = abs.parent_path().filename().string();
  // The case: from the first snapshot.
  std::optional<core::Case> shield_case;
  std::string case_error = "the run has no snapshot";
  if (!run.snapshots.empty()) {
    try {
      const auto first = core::read_particle_file(run.snapshots.front());
      fs::path materials = ctx.options.materials_dir;
      if (materials.empty()) materials = core::find_materials_dir(run.snapshots.front());
      auto rc = read_run_case(first.case_toml, run.snapshots.front(), materials);
      shield_case = rc.shield_case;
      case_error = rc.error;
    } catch (const std::exception& e) {
      case_error = e.what();
    }
  }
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
  for (const auto& m : run.missing) ctx.input_problem("Missing: " + m);
  RunRow row;
  row.id = name;
  if (shield_case) {
    row.diameter_m = shield_case->projectile.diameter_m;
    row.velocity_m_s = shield_case->projectile.velocity_m_s;
    row.angle_deg = shield_case->projectile.angle_rad * rad_to_deg;
  }
  if (run.post) {
    row.verdict =
        json_bool(*run.post, {"perforated"}).value_or(false) ? "perforated" : "not_perforated";
    row.failure_mode = json_string(*run.post, {"failure_mode"}).value_or("");
  } else {
    row.verdict = run.solver_failed() ? "failed" : "unknown";
  }
  row.status = run_status(&run, "");
  row.run = &run;
  ctx.doc.table(runs_table({row}));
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
    ctx.input_problem("The shield is not described: the case could not be read (" + case_error +
                      ").");
  }
  ctx.doc.heading(2, "Provenance", "provenance");
  BuildVersions versions;
  run_versions(run, versions);
  std::vector<std::pair<std::string, std::string>> extra = {{"run directory", abs.string()}};
  if (shield_case)
    extra.push_back({"case", "the resolved case text stored in " + shield_case->source.string()});
  provenance_table(ctx, extra, versions, false);
}

/// Whether two diameters are the same run's (the search rounds them to 6 digits).
bool same_diameter(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::max(std::abs(a), std::abs(b));
}
bool same_point(const StudyRun& r, const CurveRow& p) {
  return std::abs(r.velocity_m_s - p.velocity_m_s) <=
             1e-6 * std::max(1.0, std::abs(p.velocity_m_s)) &&
         std::abs(r.angle_deg - p.angle_deg) <= 1e-6;
}

void study_report(Context& ctx, const StudyInputs& study) {
  ctx.doc.title = "sphield report: ballistic limit study " + study.name;
  const StudyBle ble = study_ble(study);
  const core::Case* base = study.base_case ? &*study.base_case : nullptr;

  // Summary
  ctx.doc.heading(2, "Summary", "summary");
  int perforated = 0, held = 0, failed = 0, unfinished = 0;
  for (const auto& r : study.runs) {
    if (r.verdict == "perforated")
      ++perforated;
    else if (r.verdict == "not_perforated")
      ++held;
    else if (r.verdict == "failed")
      ++failed;
    else
      ++unfinished;
  }
  int closed = 0;
  for (const auto& p : study.curve) closed += p.critical_diameter_m ? 1 : 0;
  std::string shield_text;
  if (base != nullptr) {
    for (std::size_t i = 0; i < base->layers.size(); ++i) {
      const auto& l = base->layers[i];
      shield_text += fmt::format("{}{} {:.4g} mm {}",
                                 i ? (fmt::format(", {:.4g} mm gap, ", l.gap_m * 1e3)) : "", l.name,
                                 l.thickness_m * 1e3, l.material);
    }
  }
  ctx.doc.paragraph(fmt::format(
      "Study '{}'{}. {} of {} points have a critical diameter; {} runs: {} perforated, {} not "
      "perforated, {} failed, {} unfinished. BLE: {}.",
      study.name, shield_text.empty() ? "" : " of the shield " + shield_text, closed,
      study.curve.size(), study.runs.size(), perforated, held, failed, unfinished,
      ble.source.empty() ? ble.label : ble.source));
  for (const auto& m : study.missing) ctx.input_problem("Missing: " + m);
  if (closed == 0) {
    ctx.missing_headline =
        study.curve.empty()
            ? "the study has no curve yet (neither curve.csv nor study.json gives one)"
            : "no point of the curve has a critical diameter yet";
  }
  if (failed > 0)
    ctx.notice(fmt::format("{} run(s) failed; see the runs table for their messages.", failed));
  if (unfinished > 0)
    ctx.notice(fmt::format("{} case(s) are unfinished (running or interrupted).", unfinished));
  if (study.study && json_bool(*study.study, {"non_monotonic"}).value_or(false)) {
    ctx.notice(
        "The verdicts are not monotonic in diameter at some point (a larger projectile held where "
        "a smaller one "
        "perforated); study.json lists the inversions.");
  }

  // The curve
  ctx.doc.heading(2, "Ballistic limit curve", "curve");
  BallisticLimitPlot plot;
  plot.title = "Ballistic limit: " + study.name;
  plot.ble_label = ble.label;
  std::vector<double> angles;
  for (const auto& p : study.curve) {
    if (std::none_of(angles.begin(), angles.end(),
                     [&](double a) { return std::abs(a - p.angle_deg) < 1e-9; }))
      angles.push_back(p.angle_deg);
  }
  double v_min = 1e300, v_max = 0;
  for (const auto& p : study.curve) {
    v_min = std::min(v_min, p.velocity_m_s);
    v_max = std::max(v_max, p.velocity_m_s);
  }
  for (double a : angles) {
    CurveSeries s;
    s.angle_deg = a;
    for (const auto& p : study.curve) {
      if (std::abs(p.angle_deg - a) > 1e-9) continue;
      s.points.push_back({p.velocity_m_s, p.critical_diameter_m, p.lower_m, p.upper_m});
    }
    std::sort(s.points.begin(), s.points.end(),
              [](const auto& x, const auto& y) { return x.velocity_m_s < y.velocity_m_s; });
    if (ble.model) {
      const double v0 = std::max(300.0, v_min - 1000.0), v1 = v_max + 1000.0;
      s.ble = sample_ble(*ble.model, ble.projectile_density_kg_m3, a * std::numbers::pi / 180.0, v0,
                         v1, 400);
      s.ble_dense = true;
    } else {
      for (const auto& p : study.curve) {
        if (std::abs(p.angle_deg - a) <= 1e-9 && p.ble_diameter_m)
          s.ble.emplace_back(p.velocity_m_s, *p.ble_diameter_m);
      }
      std::sort(s.ble.begin(), s.ble.end());
    }
    plot.series.push_back(std::move(s));
  }
  for (const auto& r : study.runs) {
    if (r.verdict == "perforated" || r.verdict == "not_perforated") {
      plot.runs.push_back({r.velocity_m_s, r.diameter_m, r.verdict == "perforated"});
    } else if (r.verdict == "failed" && r.diameter_m > 0 && r.velocity_m_s > 0) {
      plot.failed_runs.emplace_back(r.velocity_m_s, r.diameter_m);
    }
  }
  for (const auto& s : study.shots)
    plot.shots.push_back({s.velocity_m_s, s.diameter_m, s.test_perforated});
  if (!ble.model && !ble.note.empty()) ctx.notice("BLE curve: " + ble.note + ".");
  try {
    std::string caption = fmt::format(
        "Ballistic limit curve: the critical projectile diameter (the geometric mid of the final "
        "bisection bracket) "
        "against the impact velocity, the error bars spanning the bracket from the largest "
        "diameter that held to the "
        "smallest that failed the rear wall; the {} for the same shield {}; every run of the study "
        "as a grey marker "
        "(× rear wall failed, ○ held; runs without a verdict as pink stars)",
        ble.label, ble.model ? "drawn from the equation" : "at the study's points");
    caption +=
        "; a point with one bound only as a triangle (up: the critical diameter lies above the "
        "largest diameter "
        "that held, down: below the smallest that failed)";
    caption += study.shots.empty() ? "."
                                   : "; experimental shots on a close shield as black diamonds "
                                     "(filled: perforated, open: not perforated).";
    ctx.add_figure(plot_ballistic_limit(plot, ctx.figures_dir, "ballistic_limit", caption));
  } catch (const std::exception& e) {
    ctx.notice(std::string("The ballistic-limit figure is left out: ") + e.what());
  }
  if (ble.model) ctx.doc.paragraph("BLE: " + ble.note + ".");

  Table points;
  points.caption = study.has_curve ? "Critical diameter per point (curve.csv)"
                                   : "Critical diameter per point (study.json)";
  points.header = {"velocity (km/s)",   "angle (deg)",       "critical diameter (mm)",
                   "bracket (mm)",      "bracket width (%)", "runs",
                   "BLE diameter (mm)", "simulated / BLE",   "status"};
  points.numeric = {true, true, true, false, true, true, true, true, false};
  for (const auto& p : study.curve) {
    std::string status = "-";
    if (study.study && (*study.study).contains("points") && (*study.study)["points"].is_array()) {
      for (const auto& sp : (*study.study)["points"]) {
        if (std::abs(json_number(sp, {"velocity_m_s"}).value_or(-1) - p.velocity_m_s) < 1e-6 &&
            std::abs(json_number(sp, {"angle_deg"}).value_or(-1) - p.angle_deg) < 1e-6) {
          status = json_string(sp, {"status"}).value_or("-");
        }
      }
    }
    std::optional<double> width, ratio;
    if (p.lower_m && p.upper_m && *p.lower_m > 0)
      width = (*p.upper_m - *p.lower_m) / std::sqrt(*p.lower_m * *p.upper_m);
    if (p.critical_diameter_m && p.ble_diameter_m && *p.ble_diameter_m > 0)
      ratio = *p.critical_diameter_m / *p.ble_diameter_m;
    points.rows.push_back(
        {format_number(p.velocity_m_s, 1e-3, 4), format_number(p.angle_deg, 1, 3),
         format_number(p.critical_diameter_m, 1e3, 4),
         format_number(p.lower_m, 1e3, 4) + " – " + format_number(p.upper_m, 1e3, 4),
         format_number(width, 100, 3), std::to_string(p.runs),
         format_number(p.ble_diameter_m, 1e3, 4), format_number(ratio, 1, 3), status});
  }
  if (!points.rows.empty()) ctx.doc.table(points);

  if (!study.shots.empty()) {
    ctx.doc.heading(2, "Test shots", "shots");
    if (study.shots_compared) {
      ctx.doc.paragraph(fmt::format(
          "{} shots on a shield close to the study's; {} compared (same projectile density, a "
          "simulated verdict available), {} agree with the simulation.",
          study.shots.size(), *study.shots_compared, study.shots_agreeing.value_or(0)));
    }
    Table t;
    t.caption = "Experimental shots (study.json overlay)";
    t.header = {"shot",        "source", "diameter (mm)", "velocity (km/s)",
                "angle (deg)", "test",   "simulated",     "agrees"};
    t.numeric = {false, false, true, true, true, false, false, false};
    for (const auto& s : study.shots) {
      t.rows.push_back({s.shot_id, s.source, format_number(s.diameter_m, 1e3, 4),
                        format_number(s.velocity_m_s, 1e-3, 4), format_number(s.angle_deg, 1, 3),
                        s.test_perforated ? "perforated" : "not perforated",
                        s.simulated_perforated
                            ? (*s.simulated_perforated ? "perforated" : "not perforated")
                            : "-",
                        s.agrees ? (*s.agrees ? "yes" : "no")
                                 : (s.same_projectile_density ? "-" : "other projectile")});
    }
    ctx.doc.table(t);
  }

  // Runs
  ctx.doc.heading(2, "Runs", "runs");
  std::vector<RunRow> rows;
  for (const auto& r : study.runs) {
    RunRow row;
    row.id = r.id;
    row.diameter_m = r.diameter_m > 0 ? std::optional<double>(r.diameter_m) : std::nullopt;
    row.velocity_m_s = r.velocity_m_s > 0 ? std::optional<double>(r.velocity_m_s) : std::nullopt;
    row.angle_deg = r.angle_deg;
    row.verdict = r.verdict;
    row.failure_mode = r.failure_mode;
    row.wall_seconds = r.wall_seconds;
    row.run = r.run ? &*r.run : nullptr;
    row.status = run_status(row.run, r.message);
    rows.push_back(row);
  }
  if (!rows.empty()) {
    Table t = runs_table(rows);
    t.caption = "Every run of the study (wall time: layout + solve + post)";
    ctx.doc.table(t);
  }

  // Figures of the runs that bound each point's bracket.
  ctx.doc.heading(2, "Impact figures", "impacts");
  std::vector<const StudyRun*> chosen;
  auto choose = [&](const StudyRun* r) {
    if (r != nullptr && std::find(chosen.begin(), chosen.end(), r) == chosen.end() &&
        static_cast<int>(chosen.size()) < ctx.options.max_rendered_runs && r->run &&
        !r->run->snapshots.empty()) {
      chosen.push_back(r);
    }
  };
  for (const auto& p : study.curve) {
    const StudyRun* lower = nullptr;
    const StudyRun* upper = nullptr;
    const StudyRun* any = nullptr;
    for (const auto& r : study.runs) {
      if (!same_point(r, p)) continue;
      any = &r;
      if (p.lower_m && same_diameter(r.diameter_m, *p.lower_m)) lower = &r;
      if (p.upper_m && same_diameter(r.diameter_m, *p.upper_m)) upper = &r;
    }
    choose(upper);
    choose(lower);
    if (upper == nullptr && lower == nullptr) choose(any);
  }
  if (chosen.empty()) {
    for (const auto& r : study.runs) choose(&r);
  }
  if (chosen.empty()) {
    ctx.notice("No run has snapshots yet: no impact figures.");
  } else {
    ctx.doc.paragraph(fmt::format(
        "The runs that bound the bracket of each point (the smallest diameter that failed the "
        "rear wall, the largest that held; the last run of a point without a bracket), up "
        "to {} runs.",
        ctx.options.max_rendered_runs));
  }
  for (const StudyRun* r : chosen) {
    ctx.doc.heading(
        3,
        fmt::format("Run {}: {} at {}, {:g}° — {}{}", r->id, mm(r->diameter_m),
                    km_s(r->velocity_m_s), r->angle_deg, verdict_text(r->verdict),
                    r->failure_mode.empty() ? "" : " (" + mode_text(r->failure_mode) + ")"),
        "run-" + safe_id(r->id));
    for (const auto& m : r->run->missing) ctx.input_problem("Run " + r->id + ": " + m);
    RunFigureRequest req;
    req.run = &*r->run;
    req.prefix = safe_id(r->id) + "_";
    req.label = fmt::format("run {}", r->id);
    req.materials_dir = study.materials_dir;
    req.damage_threshold = damage_threshold_of(ctx.options, r->run->post);
    run_figures(ctx, req);
  }

  ctx.doc.heading(2, "Shield and materials", "shield");
  if (base != nullptr) {
    shield_tables(ctx, *base, study.materials_dir, true);
  } else {
    ctx.input_problem("The shield is not described: the study's base case could not be read (" +
                      study.base_case_error + ").");
  }
  if (study.study && study.study->contains("search") && (*study.study)["search"].is_object()) {
    Table t;
    t.caption = "Search settings (study.json)";
    t.header = {"setting", "value"};
    for (const auto& [key, value] : (*study.study)["search"].items())
      t.rows.push_back({key, value.dump()});
    ctx.doc.table(t);
  }

  ctx.doc.heading(2, "Provenance", "provenance");
  BuildVersions versions;
  if (study.study) {
    if (auto v = build_of(*study.study)) versions.study.insert(*v);
  }
  for (const auto& r : study.runs) {
    if (r.run) run_versions(*r.run, versions);
  }
  std::vector<std::pair<std::string, std::string>> extra;
  if (study.study) {
    extra.push_back({"study file", json_string(*study.study, {"study_file"}).value_or("-")});
    extra.push_back({"base case", json_string(*study.study, {"case_file"}).value_or("-")});
    extra.push_back({"executor", json_string(*study.study, {"executor"}).value_or("-")});
    if (auto w = json_number(*study.study, {"totals", "wall_seconds"}))
      extra.push_back({"study wall time", fmt::format("{:.4g} s", *w)});
  }
  extra.push_back({"study directory", fs::absolute(study.directory).lexically_normal().string()});
  provenance_table(ctx, extra, versions, true);
  if (!study.study_toml.empty()) {
    std::ifstream in(study.study_toml);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!text.empty()) {
      ctx.doc.paragraph("The study file as read (STUDY/study.toml):");
      ctx.doc.preformatted(text);
    }
  }
}

void write_text(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + file.string() + ": " +
                             ec.message());
}

}  // namespace

fs::path figures_directory_for(const fs::path& output_html) {
  const fs::path parent = output_html.parent_path();
  return parent / (output_html.stem().string() + "_files");
}

ReportResult build_report(const ReportOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(options.input, ec)) {
    throw core::InputError(options.input.string() +
                           ": no such directory (expected a study or run directory)");
  }
  const bool is_run = is_run_directory(options.input);
  const bool is_study = is_study_directory(options.input);
  const bool is_validation = is_validation_directory(options.input);
  if (!is_run && !is_study && !is_validation) {
    throw core::InputError(
        options.input.string() +
        ": neither a study directory (study.json, curve.csv, cases/), a run directory "
        "(summary.json, post.json, snapshots/) nor a validation directory (validation.json, "
        "shots/)");
  }
  Context ctx{options, figures_directory_for(options.output_html), {}, {}, {}, {}, {}};
  fs::create_directories(ctx.figures_dir, ec);
  if (ec)
    throw std::runtime_error("cannot create " + ctx.figures_dir.string() + ": " + ec.message());
  if (is_validation && !is_run) {
    const ValidationReport v =
        validation_report(options.input, ctx.figures_dir, ctx.doc, ctx.figures);
    ctx.notices.insert(ctx.notices.end(), v.notices.begin(), v.notices.end());
    ctx.input_problems.insert(ctx.input_problems.end(), v.input_problems.begin(),
                              v.input_problems.end());
    ctx.missing_headline = v.missing_headline;
  } else if (is_study && !is_run) {
    study_report(ctx, load_study(options.input, options.materials_dir));
  } else {
    single_run_report(ctx, load_run(options.input));
  }
  ReportResult result;
  result.html = options.output_html;
  result.markdown =
      options.output_html.parent_path() / (options.output_html.stem().string() + ".md");
  result.figures_directory = ctx.figures_dir;
  write_text(result.html, to_html(ctx.doc));
  const fs::path md_dir =
      result.markdown.parent_path().empty() ? fs::path(".") : result.markdown.parent_path();
  write_text(result.markdown, to_markdown(ctx.doc, md_dir));
  result.figures = ctx.figures;
  result.notices = ctx.notices;
  result.input_problems = ctx.input_problems;
  result.missing_headline = ctx.missing_headline;
  return result;
}

}  // namespace sphield::reports
