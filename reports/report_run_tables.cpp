// The tables of a run: the runs table (one row per run), the rear wall and debris cloud of
// post.json, the solver summary of summary.json.
#include <fmt/format.h>

#include "reports/report_sections.hpp"
#include "reports/text_format.hpp"

namespace sphield::reports::detail {

using nlohmann::json;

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
         format_number(r.angle_deg, 1, 3), verdict_text(r.verdict, r.no_verdict),
         mode_text(r.failure_mode),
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

}  // namespace sphield::reports::detail
