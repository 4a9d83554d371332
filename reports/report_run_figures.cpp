// A run's figures apart from the VTK particle figures (report_particle_figures.cpp): the table
// of damage states per body, the rear-wall history and the rear-wall damage map.
#include <fmt/format.h>

#include <map>

#include "postproc/damage_map.hpp"
#include "reports/particle_scene.hpp"
#include "reports/plots.hpp"
#include "reports/report_sections.hpp"
#include "reports/text_format.hpp"

namespace sphield::reports::detail {

using core::ParticleSet;
using nlohmann::json;

namespace {

std::string body_name(const ParticleSet& p, int body) {
  return body >= 0 && static_cast<std::size_t>(body) < p.body_names.size()
             ? p.body_names[static_cast<std::size_t>(body)]
             : fmt::format("body {}", body);
}

}  // namespace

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

void run_figures(Context& ctx, const RunFigureRequest& req) {
  particle_figures(ctx, req);
  if (req.run->snapshots.empty()) damage_map_figure(ctx, req, nullptr, nullptr);
  if (req.run->post) history_figure(ctx, req);
}

}  // namespace sphield::reports::detail
