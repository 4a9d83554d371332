// A run's VTK particle figures: the impact sequence (seed Fig. 2), the damage states (seed
// Fig. 3) and the damage-tensor components of each composite layer; then the damage-state table
// and the rear-wall damage map (report_run_figures.cpp).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "core/particle_file.hpp"
#include "reports/material_records.hpp"
#include "reports/particle_render.hpp"
#include "reports/particle_scene.hpp"
#include "reports/report_sections.hpp"
#include "reports/run_inputs.hpp"

namespace sphield::reports::detail {

namespace fs = std::filesystem;
using core::ParticleSet;

namespace {

const std::array<double, 3> intact_colour{0.80, 0.80, 0.80};
const std::array<double, 3> damaged_colour{1.00, 0.62, 0.11};
const std::array<double, 3> failed_colour{0.12, 0.31, 0.82};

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

/// What a run's particle figures are drawn from.
struct RunScene {
  ParticleSet first;                      // the first snapshot
  std::optional<core::Case> shield_case;  // the case stored in it, when readable
  postproc::ShieldFrame frame;
  SceneGeometry g;
  std::optional<ParticleSet> last;  // the last snapshot, once read
};

/// The first snapshot and the shield's frame: from the case stored in the snapshot, else from
/// the particles. Empty, and said, when the snapshot or the layers cannot be read.
std::optional<RunScene> load_scene(Context& ctx, const RunFigureRequest& req) {
  const RunInputs& run = *req.run;
  RunScene scene;
  try {
    scene.first = core::read_particle_file(run.snapshots.front());
  } catch (const std::exception& e) {
    ctx.input_problem(std::string("The first snapshot is unreadable, no particle figures: ") +
                      e.what());
    return std::nullopt;
  }
  const auto rc = read_run_case(scene.first.case_toml, run.snapshots.front(), req.materials_dir);
  scene.shield_case = rc.shield_case;
  std::vector<std::string> warnings;
  try {
    scene.frame = scene.shield_case
                      ? postproc::frame_from_case(*scene.shield_case, scene.first, &warnings)
                      : postproc::frame_from_particles(scene.first);
  } catch (const std::exception& e) {
    ctx.input_problem(
        std::string("The shield's layers cannot be found in the snapshot, no particle figures: ") +
        e.what());
    return std::nullopt;
  }
  if (!scene.shield_case) {
    ctx.input_problem("The case stored in the snapshot is unreadable (" + rc.error +
                      "); the layers are taken from the particles.");
  }
  for (const auto& w : warnings) ctx.notice("Shield frame: " + w);
  scene.g = scene_geometry(scene.frame, scene.first);
  return scene;
}

/// The last snapshot, read once; nullptr, and said, when it is unreadable.
const ParticleSet* last_snapshot(Context& ctx, const RunInputs& run, RunScene& scene) {
  if (!scene.last) {
    try {
      scene.last =
          run.snapshots.size() == 1 ? scene.first : core::read_particle_file(run.snapshots.back());
    } catch (const std::exception& e) {
      ctx.input_problem(std::string("The last snapshot is unreadable: ") + e.what());
      return nullptr;
    }
  }
  return &*scene.last;
}

std::string sequence_caption(const std::vector<double>& times, double v_max,
                             core::Dimension dimension) {
  std::string list;
  for (std::size_t i = 0; i < times.size(); ++i) {
    list += (i ? ", " : "") + fmt::format("{:.3g}", times[i] * 1e6);
  }
  const char* plane = dimension == core::Dimension::axisymmetric
                          ? "Axisymmetric run: the (r, axis) half-plane is mirrored about the axis"
                      : dimension == core::Dimension::three_d
                          ? "3-D run: the slice |y| ≤ 0.75 spacing through the axis"
                          : "Planar run";
  return fmt::format(
      "Impact sequence at t = {} µs: particles coloured by speed |v| (0 to the impact speed "
      "{:.3g} km/s, faster particles saturate), the layers' original outlines in grey. {}; the "
      "impact travels left to right.",
      list, v_max, plane);
}

/// The impact sequence (seed Fig. 2): particles coloured by speed at 4-6 snapshot times. Keeps
/// the last snapshot when it is one of them.
void sequence_figure(Context& ctx, const RunFigureRequest& req, RunScene& scene) {
  const RunInputs& run = *req.run;
  const SceneGeometry& g = scene.g;
  double v_max = scene.shield_case ? scene.shield_case->projectile.velocity_m_s * 1e-3 : 0.0;
  if (!(v_max > 0)) {
    v_max = std::max(max_value(speed_points(scene.first, g, Orientation::axial_horizontal)), 1e-3);
  }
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
  for (std::size_t k = 0; k < picks.size(); ++k) {
    try {
      const ParticleSet p =
          picks[k] == 0 ? scene.first : core::read_particle_file(run.snapshots[picks[k]]);
      times.push_back(p.time_s);
      seq.panels.push_back(make_panel(format_time_us(p.time_s),
                                      speed_points(p, g, Orientation::axial_horizontal), g, whole,
                                      Orientation::axial_horizontal, 0, viewports[k]));
      if (picks[k] + 1 == run.snapshots.size()) scene.last = p;
    } catch (const std::exception& e) {
      ctx.input_problem(
          fmt::format("Snapshot {} is unreadable, the impact sequence is left out: {}",
                      run.snapshots[picks[k]].filename().string(), e.what()));
      return;
    }
  }
  const fs::path png = ctx.figures_dir / (req.prefix + "sequence.png");
  try {
    render_panel_figure(seq, png);
    ctx.add_figure({req.prefix + "sequence",
                    sequence_caption(times, v_max, g.frame.dimension),
                    png,
                    {},
                    seq.width,
                    seq.height});
  } catch (const std::exception& e) {
    ctx.notice(std::string("The impact sequence could not be rendered: ") + e.what());
  }
}

/// The damage states (seed Fig. 3): the whole shield at mid-time and at the end, the rear wall
/// close up.
void damage_figure(Context& ctx, const RunFigureRequest& req, const RunScene& scene,
                   const ParticleSet& last) {
  const RunInputs& run = *req.run;
  const SceneGeometry& g = scene.g;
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
      state_points(last, g, Orientation::axial_horizontal, req.damage_threshold, &counts);
  if (mid) {
    fig.panels.push_back(
        make_panel(format_time_us(mid->time_s),
                   state_points(*mid, g, Orientation::axial_horizontal, req.damage_threshold), g,
                   whole, Orientation::axial_horizontal, 0, {0, 0.5, 0.5, 1}));
    fig.panels.push_back(make_panel(format_time_us(last.time_s), last_points, g, whole,
                                    Orientation::axial_horizontal, 0, {0.5, 0.5, 1, 1}));
  } else {
    fig.panels.push_back(make_panel(format_time_us(last.time_s), last_points, g, whole,
                                    Orientation::axial_horizontal, 0, {0, 0.5, 1, 1}));
  }
  const std::size_t rear = scene.frame.rear_wall_index();
  fig.panels.push_back(
      make_panel(fmt::format("rear wall '{}' close up, {}", scene.frame.rear_wall().name,
                             format_time_us(last.time_s)),
                 state_points(last, g, Orientation::lateral_horizontal, req.damage_threshold), g,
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
             "and failed particles (blue: limiting specific dissipation, seed eq. 8){}; below, "
             "the rear wall close up (lateral position across, the impact from the top). At {}: "
             "{:.1f} % intact, {:.1f} % damaged, {:.1f} % failed of {} particles.",
             req.damage_threshold,
             mid ? fmt::format(", at {} and {}", format_time_us(mid->time_s),
                               format_time_us(last.time_s))
                 : "",
             format_time_us(last.time_s), 100.0 * static_cast<double>(counts.intact) / n,
             100.0 * static_cast<double>(counts.damaged) / n,
             100.0 * static_cast<double>(counts.failed) / n, counts.total()),
         png,
         {},
         fig.width,
         fig.height});
  } catch (const std::exception& e) {
    ctx.notice(std::string("The damage figure could not be rendered: ") + e.what());
  }
}

/// The layers whose material is a composite_damage one.
std::vector<std::size_t> composite_layers(const RunFigureRequest& req, const RunScene& scene) {
  const auto materials = body_materials(scene.first);
  std::vector<std::size_t> layers;
  for (std::size_t k = 0; k < scene.frame.layers.size(); ++k) {
    const auto it = materials.find(scene.frame.layers[k].body);
    if (it == materials.end() || it->second.empty()) continue;
    if (read_material_record(req.materials_dir, it->second).model == "composite_damage") {
      layers.push_back(k);
    }
  }
  return layers;
}

/// |ω_x|, |ω_y|, |ω_xy| of one composite layer, close up. several: the run has more than one
/// composite layer (the figure id then names the layer).
void composite_layer_figure(Context& ctx, const RunFigureRequest& req, const RunScene& scene,
                            const ParticleSet& last, std::size_t layer, bool several) {
  const SceneGeometry& g = scene.g;
  PanelFigure cf;
  cf.width = composite_width;
  cf.height = composite_height;
  const auto& lf = scene.frame.layers[layer];
  cf.title = fmt::format("Damage tensor of the composite layer '{}', {}", lf.name,
                         format_time_us(last.time_s)) +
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
    auto points =
        field_points(last, g, Orientation::lateral_horizontal, components[c].first, {lf.body});
    maxima += fmt::format("{}{} max {:.3g}", c ? ", " : "", components[c].first, max_value(points));
    cf.panels.push_back(make_panel(components[c].second, std::move(points), g, view,
                                   Orientation::lateral_horizontal, 0, viewports[c]));
  }
  const std::string id = req.prefix + "composite_damage" + (several ? "_" + safe_id(lf.name) : "");
  const fs::path cpng = ctx.figures_dir / (id + ".png");
  try {
    render_panel_figure(cf, cpng);
    ctx.add_figure(
        {id,
         fmt::format(
             "Damage-tensor components of the composite layer '{}' at {} (seed eqs 10-11, "
             "damage_x, damage_y, damage_xy in the section plane; layer close up, the impact "
             "from the top): {}.",
             lf.name, format_time_us(last.time_s), maxima),
         cpng,
         {},
         cf.width,
         cf.height});
  } catch (const std::exception& e) {
    ctx.notice(std::string("The composite damage figure could not be rendered: ") + e.what());
  }
}

/// The damage-tensor figure of every composite layer.
void composite_figures(Context& ctx, const RunFigureRequest& req, const RunScene& scene,
                       const ParticleSet& last) {
  const auto layers = composite_layers(req, scene);
  if (layers.empty()) return;
  const bool has_fields = last.scalars.count("damage_x") != 0 &&
                          last.scalars.count("damage_y") != 0 &&
                          last.scalars.count("damage_xy") != 0;
  if (!has_fields) {
    ctx.notice(
        "The run has composite layers but its snapshots carry no damage_x, damage_y, damage_xy: "
        "the damage-tensor figure is left out.");
    return;
  }
  for (std::size_t layer : layers) {
    composite_layer_figure(ctx, req, scene, last, layer, layers.size() > 1);
  }
}

}  // namespace

void particle_figures(Context& ctx, const RunFigureRequest& req) {
  const RunInputs& run = *req.run;
  if (run.snapshots.empty()) {
    ctx.notice("The run has no snapshots: the impact sequence and damage figures are left out.");
    return;
  }
  auto scene = load_scene(ctx, req);
  if (!scene) return;
  const bool render = ctx.can_render();
  if (!render) {
    ctx.notice(
        "Particle figures (impact sequence, damage) are left out: " + ctx.no_render_reason() + ".");
  }
  if (render) sequence_figure(ctx, req, *scene);
  const ParticleSet* last = last_snapshot(ctx, run, *scene);
  if (last == nullptr) return;
  if (render) {
    damage_figure(ctx, req, *scene, *last);
    composite_figures(ctx, req, *scene, *last);
  }
  damage_state_table(ctx, *last, req.damage_threshold);
  damage_map_figure(ctx, req, last, &scene->frame);
}

}  // namespace sphield::reports::detail
