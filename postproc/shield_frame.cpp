// Coordinate conventions and the shield frame built from a case or from the particles.
#include "postproc/shield_frame.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/input_error.hpp"

namespace sphield::postproc {

int ShieldFrame::layer_of_body(int body) const {
  for (std::size_t k = 0; k < layers.size(); ++k) {
    if (layers[k].body == body) return static_cast<int>(k);
  }
  return -1;
}

int axial_axis(Dimension d) { return d == Dimension::three_d ? 2 : 1; }

double axial(Dimension d, const Vec3d& x) { return x[static_cast<std::size_t>(axial_axis(d))]; }

double lateral_distance(Dimension d, const Vec3d& x) {
  if (d == Dimension::three_d) return std::hypot(x[0], x[1]);
  return std::abs(x[0]);
}

double lateral_speed(Dimension d, const Vec3d& v) {
  if (d == Dimension::three_d) return std::hypot(v[0], v[1]);
  return std::abs(v[0]);
}

double spacing_of(const ParticleSet& particles) {
  if (particles.spacing_m > 0) return particles.spacing_m;
  if (particles.smoothing_length.empty()) return 0.0;
  std::vector<double> h = particles.smoothing_length;
  const auto mid = h.begin() + static_cast<std::ptrdiff_t>(h.size() / 2);
  std::nth_element(h.begin(), mid, h.end());
  return *mid / 1.3;
}

namespace {

struct BodyExtent {
  double axial_min = std::numeric_limits<double>::infinity();
  double axial_max = -std::numeric_limits<double>::infinity();
  double lateral_max = 0;
  std::size_t particles = 0;
};

std::vector<BodyExtent> body_extents(const ParticleSet& ps, std::size_t bodies) {
  std::vector<BodyExtent> extents(bodies);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto b = static_cast<std::size_t>(ps.body[i]);
    if (ps.body[i] < 0 || b >= bodies) continue;
    auto& e = extents[b];
    const double a = axial(ps.dimension, ps.position[i]);
    e.axial_min = std::min(e.axial_min, a);
    e.axial_max = std::max(e.axial_max, a);
    e.lateral_max = std::max(e.lateral_max, lateral_distance(ps.dimension, ps.position[i]));
    ++e.particles;
  }
  return extents;
}

std::size_t body_count(const ParticleSet& ps) {
  std::size_t n = ps.body_names.size();
  for (const auto b : ps.body) n = std::max(n, static_cast<std::size_t>(std::max(b, 0)) + 1);
  return n;
}

int projectile_body_of(const ParticleSet& ps) {
  const auto it = std::find(ps.body_names.begin(), ps.body_names.end(), "projectile");
  return it == ps.body_names.end() ? 0 : static_cast<int>(it - ps.body_names.begin());
}

}  // namespace

ShieldFrame frame_from_particles(const ParticleSet& first) {
  ShieldFrame frame;
  frame.dimension = first.dimension;
  frame.spacing_m = spacing_of(first);
  frame.projectile_body = projectile_body_of(first);
  const std::size_t bodies = body_count(first);
  const auto extents = body_extents(first, bodies);
  const double s = frame.spacing_m;
  for (std::size_t b = 0; b < bodies; ++b) {
    if (static_cast<int>(b) == frame.projectile_body || extents[b].particles == 0) continue;
    LayerFrame layer;
    layer.body = static_cast<int>(b);
    layer.name = b < first.body_names.size() ? first.body_names[b] : fmt::format("body{}", b);
    layer.front_m = extents[b].axial_min - 0.5 * s;
    layer.rear_m = extents[b].axial_max + 0.5 * s;
    layer.half_width_m = extents[b].lateral_max + 0.5 * s;
    layer.reference_rear_axial_m = extents[b].axial_max;
    frame.layers.push_back(layer);
  }
  if (frame.layers.empty()) {
    throw core::InputError("particle set has no layer body (only the projectile)");
  }
  std::sort(frame.layers.begin(), frame.layers.end(),
            [](const LayerFrame& a, const LayerFrame& b) { return a.front_m < b.front_m; });
  return frame;
}

ShieldFrame frame_from_case(const core::Case& c, const ParticleSet& first,
                            std::vector<std::string>* warnings) {
  ShieldFrame frame;
  frame.dimension = first.dimension;
  frame.spacing_m = spacing_of(first) > 0 ? spacing_of(first) : c.spacing_m;
  frame.projectile_body = projectile_body_of(first);
  const std::size_t bodies = body_count(first);
  const auto extents = body_extents(first, bodies);
  const double s = frame.spacing_m;
  auto warn = [&](std::string text) {
    if (warnings) warnings->push_back(std::move(text));
  };
  for (std::size_t k = 0; k < c.layers.size(); ++k) {
    const auto& in = c.layers[k];
    LayerFrame layer;
    layer.name = in.name;
    const auto it = std::find(first.body_names.begin(), first.body_names.end(), in.name);
    layer.body = it != first.body_names.end() ? static_cast<int>(it - first.body_names.begin())
                                              : static_cast<int>(k) + 1;
    if (it == first.body_names.end()) {
      warn(fmt::format("layer '{}' is not among the snapshot's body names; using body id {}",
                       in.name, layer.body));
    }
    layer.front_m = in.front_m;
    layer.rear_m = in.rear_m();
    layer.half_width_m = 0.5 * in.width_m;
    layer.reference_rear_axial_m = layer.rear_m - 0.5 * s;
    const auto b = static_cast<std::size_t>(layer.body);
    if (b < extents.size() && extents[b].particles > 0) {
      const auto& e = extents[b];
      const bool agrees =
          std::abs(e.axial_min - layer.front_m) <= s && std::abs(e.axial_max - layer.rear_m) <= s;
      if (!agrees) {
        warn(
            fmt::format("layer '{}': case faces [{:.6g}, {:.6g}] m disagree with its particles "
                        "[{:.6g}, {:.6g}] m; using the particles",
                        in.name, layer.front_m, layer.rear_m, e.axial_min, e.axial_max));
        layer.front_m = e.axial_min - 0.5 * s;
        layer.rear_m = e.axial_max + 0.5 * s;
        layer.half_width_m = e.lateral_max + 0.5 * s;
      }
      // The deflection's zero is the rear particle row of the undeformed layer; a first snapshot
      // taken after the start cannot give it, so the lattice convention (half a row inside) does.
      if (first.time_s <= 0.0 || !agrees) layer.reference_rear_axial_m = e.axial_max;
    } else {
      // Without its particles a layer would read as gone, i.e. perforated: refuse instead.
      throw core::InputError(
          fmt::format("layer '{}' (body {}) has no particles in the first "
                      "snapshot",
                      in.name, layer.body));
    }
    frame.layers.push_back(layer);
  }
  if (frame.layers.empty()) throw core::InputError("case has no [[layer]]");
  return frame;
}

}  // namespace sphield::postproc
