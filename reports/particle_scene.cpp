#include "reports/particle_scene.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "postproc/particle_state.hpp"

namespace sphield::reports {

using core::Dimension;
using core::ParticleSet;

namespace {

/// (axial, signed lateral) of a particle in the figure's section, or false when a 3-D particle
/// is outside the slice.
bool section_coordinates(const ParticleSet& p, std::size_t i, double spacing, double& axial,
                         double& lateral) {
  const auto& x = p.position[i];
  switch (p.dimension) {
    case Dimension::planar:
    case Dimension::axisymmetric:
      axial = x[1];
      lateral = x[0];
      return true;
    case Dimension::three_d:
      if (std::abs(x[1]) > 0.75 * spacing) return false;
      axial = x[2];
      lateral = x[0];
      return true;
  }
  return false;
}

std::array<double, 2> plane(Orientation o, double axial, double lateral) {
  if (o == Orientation::axial_horizontal) return {axial, lateral};
  return {lateral, -axial};
}

ScenePoints collect(const ParticleSet& p, const SceneGeometry& g, Orientation o,
                    const std::function<bool(std::size_t, double&, double&)>& value_of) {
  ScenePoints out;
  const double s = g.frame.spacing_m > 0 ? g.frame.spacing_m : postproc::spacing_of(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    double axial = 0, lateral = 0;
    if (!section_coordinates(p, i, s, axial, lateral)) continue;
    double value = 0, depth = 0;
    if (!value_of(i, value, depth)) continue;
    const auto a = plane(o, axial, lateral);
    out.xyz.push_back({a[0], a[1], depth});
    out.values.push_back(value);
    if (g.mirrored && lateral > 0) {
      const auto b = plane(o, axial, -lateral);
      out.xyz.push_back({b[0], b[1], depth});
      out.values.push_back(value);
    }
  }
  return out;
}

ViewBox oriented(Orientation o, double axial0, double axial1, double lateral0, double lateral1) {
  if (o == Orientation::axial_horizontal) return {axial0, axial1, lateral0, lateral1};
  return {lateral0, lateral1, -axial1, -axial0};
}

}  // namespace

SceneGeometry scene_geometry(const postproc::ShieldFrame& frame, const ParticleSet& first) {
  SceneGeometry g;
  g.frame = frame;
  const double s = frame.spacing_m > 0 ? frame.spacing_m : postproc::spacing_of(first);
  double min_lateral = std::numeric_limits<double>::infinity();
  double pa0 = std::numeric_limits<double>::infinity(), pa1 = -pa0, pl = 0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    double axial = 0, lateral = 0;
    if (!section_coordinates(first, i, s, axial, lateral)) continue;
    min_lateral = std::min(min_lateral, lateral);
    if (first.body[i] == frame.projectile_body) {
      pa0 = std::min(pa0, axial);
      pa1 = std::max(pa1, axial);
      pl = std::max(pl, std::abs(lateral));
    }
  }
  g.mirrored = first.dimension == Dimension::axisymmetric ||
               (first.dimension == Dimension::three_d && min_lateral >= -0.01 * s);
  if (std::isfinite(pa0)) {
    g.projectile_axial_min_m = pa0 - 0.5 * s;
    g.projectile_axial_max_m = pa1 + 0.5 * s;
    g.projectile_lateral_max_m = pl + 0.5 * s;
  } else if (!frame.layers.empty()) {
    g.projectile_axial_min_m = g.projectile_axial_max_m = frame.layers.front().front_m;
  }
  return g;
}

ViewBox whole_view(const SceneGeometry& g, Orientation o) {
  double a0 = g.projectile_axial_min_m, a1 = g.projectile_axial_max_m,
         half = g.projectile_lateral_max_m;
  for (const auto& l : g.frame.layers) {
    a0 = std::min(a0, l.front_m);
    a1 = std::max(a1, l.rear_m);
    half = std::max(half, l.half_width_m);
  }
  const double depth = std::max(a1 - a0, 1e-6);
  const double margin = 0.04 * std::max(depth, 2 * half);
  a0 -= margin;
  a1 += margin + 0.1 * depth;
  half += margin;
  const double lateral0 = g.mirrored || g.frame.dimension == Dimension::planar ? -half : -margin;
  ViewBox box = oriented(o, a0, a1, lateral0, half);
  // Room for the panel's title at the top and its scale bar at the bottom, clear of the plates.
  const double h = box.height();
  box.y0 -= 0.10 * h;
  box.y1 += 0.07 * h;
  return box;
}

ViewBox layer_view(const SceneGeometry& g, std::size_t layer, Orientation o) {
  const auto& l = g.frame.layers.at(layer);
  const double t = std::max(l.rear_m - l.front_m, 2e-3);
  const double margin = 0.03 * l.half_width_m;
  const double half = l.half_width_m + margin;
  const double lateral0 = g.mirrored || g.frame.dimension == Dimension::planar ? -half : -margin;
  return oriented(o, l.front_m - t, l.rear_m + t, lateral0, half);
}

std::vector<Rect> layer_outlines(const SceneGeometry& g, Orientation o) {
  std::vector<Rect> out;
  for (const auto& l : g.frame.layers) {
    const double lateral0 =
        g.mirrored || g.frame.dimension == Dimension::planar ? -l.half_width_m : 0.0;
    const ViewBox b = oriented(o, l.front_m, l.rear_m, lateral0, l.half_width_m);
    out.push_back({b.x0, b.y0, b.x1, b.y1});
  }
  return out;
}

ScenePoints speed_points(const ParticleSet& p, const SceneGeometry& g, Orientation o) {
  return collect(p, g, o, [&](std::size_t i, double& value, double& depth) {
    const auto& v = p.velocity[i];
    value = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * 1e-3;
    depth = 0;
    return true;
  });
}

std::vector<DamageState> damage_states(const ParticleSet& p, double damage_threshold) {
  const auto damage = postproc::particle_damage(p);
  const auto failed = postproc::failed_flags(p);
  std::vector<DamageState> states(p.size(), DamageState::intact);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (i < failed.size() && failed[i]) {
      states[i] = DamageState::failed;
    } else if (i < damage.size() && damage[i] >= damage_threshold) {
      states[i] = DamageState::damaged;
    }
  }
  return states;
}

ScenePoints state_points(const ParticleSet& p, const SceneGeometry& g, Orientation o,
                         double damage_threshold, StateCounts* counts) {
  const auto states = damage_states(p, damage_threshold);
  if (counts != nullptr) {
    *counts = {};
    for (auto s : states) {
      if (s == DamageState::failed)
        ++counts->failed;
      else if (s == DamageState::damaged)
        ++counts->damaged;
      else
        ++counts->intact;
    }
  }
  return collect(p, g, o, [&](std::size_t i, double& value, double& depth) {
    value = static_cast<double>(states[i]);
    depth = 1e-4 * value;
    return true;
  });
}

ScenePoints field_points(const ParticleSet& p, const SceneGeometry& g, Orientation o,
                         const std::string& field, const std::vector<int>& bodies) {
  const auto it = p.scalars.find(field);
  if (it == p.scalars.end() || it->second.size() != p.size()) return {};
  const auto& values = it->second;
  return collect(p, g, o, [&](std::size_t i, double& value, double& depth) {
    if (!bodies.empty() && std::find(bodies.begin(), bodies.end(), p.body[i]) == bodies.end())
      return false;
    value = std::abs(values[i]);
    depth = 1e-4 * value;
    return true;
  });
}

double max_value(const ScenePoints& points) {
  double m = 0;
  for (double v : points.values) m = std::max(m, v);
  return m;
}

}  // namespace sphield::reports
