// The layout generator: case -> bodies (shapes.hpp) -> lattices (lattice.hpp) -> particles.
// Conventions are documented in layout.hpp and geometry/README.md.
#include "geometry/layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "core/lattice.hpp"
#include "core/material_density.hpp"
#include "geometry/shapes.hpp"

namespace sphield::geometry {
using core::input_error_text;
using core::InputError;
using core::LatticeGrid;
using core::Layer;
using core::material_density;
using core::Projectile;
using core::ProjectileShape;

namespace {

constexpr double pi = std::numbers::pi;
constexpr int warn_particles_through_thickness = 4;
constexpr int warn_particles_across_projectile = 4;
constexpr double warn_volume_correction = 0.02;

/// Where a body's local frame (u, v, w) sits: layout = origin + R(tilt) local, R a rotation
/// about v that takes w to (sin tilt, cos tilt) in the (x, stacking) plane.
struct Placement {
  Vec3d origin{0, 0, 0};
  double tilt_rad = 0;
};

Vec3d to_layout(const Placement& pl, const Vec3d& local, int dims) {
  const double c = std::cos(pl.tilt_rad);
  const double s = std::sin(pl.tilt_rad);
  const double x = local[0] * c + local[2] * s;
  const double stack = -local[0] * s + local[2] * c;
  if (dims == 2) return {pl.origin[0] + x, pl.origin[1] + stack, 0.0};
  return {pl.origin[0] + x, pl.origin[1] + local[1], pl.origin[2] + stack};
}

struct Body {
  std::string name;
  std::string material;
  std::unique_ptr<Shape> shape;
  Placement placement;
  Vec3d velocity{0, 0, 0};
  bool is_layer = false;
};

class CaseChecker {
 public:
  explicit CaseChecker(const Case& c) : file_(c.source.string()) {}
  [[noreturn]] void fail(const std::string& key, const std::string& value,
                         const std::string& reason) const {
    throw InputError(input_error_text(file_, 0, key, value, reason));
  }
  void positive(const std::string& key, double value) const {
    if (!(value > 0) || !std::isfinite(value)) fail(key, fmt::format("{:g}", value), "must be > 0");
  }
  void non_negative(const std::string& key, double value) const {
    if (!(value >= 0) || !std::isfinite(value))
      fail(key, fmt::format("{:g}", value), "must be >= 0");
  }

 private:
  std::string file_;
};

std::string layer_key(std::size_t index, const char* key) {
  return fmt::format("layer[{}].{}", index + 1, key);
}

void check_case(const Case& c) {
  const CaseChecker check(c);
  check.positive("case.spacing", c.spacing_m);
  check.positive("case.smoothing_length_factor", c.smoothing_length_factor);
  if (c.layers.empty()) check.fail("layer", "", "a case needs at least one [[layer]]");
  const Projectile& p = c.projectile;
  const double angle_deg = p.angle_rad * 180.0 / pi;
  if (!(p.angle_rad >= 0.0 && p.angle_rad < 0.5 * pi)) {
    check.fail("projectile.angle", fmt::format("{:g} deg", angle_deg), "must be in [0, 90) deg");
  }
  if (p.angle_rad != 0.0 && c.dimension == Dimension::axisymmetric) {
    check.fail("projectile.angle", fmt::format("{:g} deg", angle_deg),
               "an axisymmetric run is a normal impact; use dimension = \"3d\" or \"planar\" for "
               "oblique impact");
  }
  if (c.symmetry != Symmetry::none && c.dimension != Dimension::three_d) {
    check.fail("case.symmetry", c.symmetry == Symmetry::half ? "half" : "quarter",
               "symmetry planes apply to 3d runs only");
  }
  if (c.symmetry != Symmetry::none && p.angle_rad != 0.0) {
    check.fail("projectile.angle", fmt::format("{:g} deg", angle_deg),
               "a half or quarter model is a normal impact; use case.symmetry = \"none\" for "
               "oblique impact");
  }
  if (p.shape != ProjectileShape::mesh) check.positive("projectile.diameter", p.diameter_m);
  if (p.shape == ProjectileShape::cylinder) check.positive("projectile.length", p.length_m);
  check.non_negative("projectile.velocity", p.velocity_m_s);
  check.non_negative("projectile.standoff", p.standoff_m);
  for (std::size_t k = 0; k < c.layers.size(); ++k) {
    const Layer& l = c.layers[k];
    check.positive(layer_key(k, "thickness"), l.thickness_m);
    check.positive(layer_key(k, "width"), l.width_m);
    if (k > 0 && l.front_m < c.layers[k - 1].rear_m() - 1e-12 * c.layers[k - 1].rear_m()) {
      check.fail(layer_key(k, "gap"), fmt::format("{:g} m", l.front_m - c.layers[k - 1].rear_m()),
                 fmt::format("layer '{}' overlaps layer '{}'", l.name, c.layers[k - 1].name));
    }
  }
}

// The particles a mesh projectile will get: its modelled bounding box's lattice sites times
// the fraction of that box its exact measure fills (check_case_size, case.hpp).
double mesh_estimate(const Case& c, const Shape& mesh) {
  const Vec3d lo = mesh.lower();
  const Vec3d hi = mesh.upper();
  double u = hi[0] - lo[0];
  double v = hi[1] - lo[1];
  const double w = hi[2] - lo[2];
  double measure = mesh.exact_volume(c.dimension, c.symmetry);
  if (c.dimension != Dimension::three_d) {
    // 2-D: the section at v = 0 (axisymmetric: the same fill of the r >= 0 half).
    measure = mesh.exact_volume(Dimension::planar, Symmetry::none);
    return estimated_body_particles(c, c.dimension == Dimension::axisymmetric ? 0.5 * u : u, 0.0, w,
                                    std::min(1.0, measure / (u * w)));
  }
  if (c.symmetry != Symmetry::none) u = hi[0];
  if (c.symmetry == Symmetry::quarter) v = hi[1];
  return estimated_body_particles(c, u, v, w, std::min(1.0, measure / (u * v * w)));
}

/// The projectile's body: its shape, placed `standoff` in front of the first layer (a cylinder
/// or mesh tilted with its axis along the velocity), and its velocity.
Body projectile_body(const Case& c, LayoutReport& rep) {
  const int dims = spatial_dimension(c.dimension);
  const std::size_t stack_axis = dims == 2 ? 1 : 2;
  const Projectile& proj = c.projectile;
  Body b;
  b.name = "projectile";
  b.material = proj.material;
  switch (proj.shape) {
    case ProjectileShape::sphere:
      b.shape = make_sphere(proj.diameter_m);
      break;
    case ProjectileShape::cylinder:
      b.shape = make_cylinder(proj.diameter_m, proj.length_m);
      break;
    case ProjectileShape::mesh:
      b.shape = make_mesh_shape(proj.mesh_file, proj.mesh_scale);
      break;
  }
  // A sphere keeps a lattice aligned with the layers; a cylinder or mesh is tilted with
  // its axis along the velocity.
  b.placement.tilt_rad = proj.shape == ProjectileShape::sphere ? 0.0 : proj.angle_rad;
  b.placement.origin[stack_axis] = c.layers.front().front_m - proj.standoff_m -
                                   b.shape->leading_extent(b.placement.tilt_rad, c.dimension);
  const double sa = std::sin(proj.angle_rad);
  const double ca = std::cos(proj.angle_rad);
  b.velocity = dims == 2 ? Vec3d{proj.velocity_m_s * sa, proj.velocity_m_s * ca, 0.0}
                         : Vec3d{proj.velocity_m_s * sa, 0.0, proj.velocity_m_s * ca};
  const double across = b.shape->lateral_size() / c.spacing_m;
  if (across < warn_particles_across_projectile) {
    rep.warnings.push_back(
        fmt::format("the projectile is only {:.1f} spacings across ({:g} m "
                    "at spacing {:g} m); refine the spacing",
                    across, b.shape->lateral_size(), c.spacing_m));
  }
  return b;
}

/// The bodies: the projectile, then each layer.
std::vector<Body> make_bodies(const Case& c, LayoutReport& rep) {
  const std::size_t stack_axis = spatial_dimension(c.dimension) == 2 ? 1 : 2;
  std::vector<Body> bodies;
  bodies.push_back(projectile_body(c, rep));
  for (const Layer& l : c.layers) {
    Body b;
    b.name = l.name;
    b.material = l.material;
    b.is_layer = true;
    b.shape = make_plate(l.width_m, l.thickness_m);
    b.placement.origin[stack_axis] = l.front_m;
    bodies.push_back(std::move(b));
  }
  return bodies;
}

/// The resolution of each layer, checked before anything is sampled: too few rows through its
/// thickness is an error below case.min_particles_through_thickness, a warning below 4.
void check_layer_rows(const Case& c, const CaseChecker& check, LayoutReport& rep) {
  const int dims = spatial_dimension(c.dimension);
  for (std::size_t k = 0; k < c.layers.size(); ++k) {
    const Layer& l = c.layers[k];
    const int rows = rows_through_thickness(c.lattice, dims, c.spacing_m, l.thickness_m);
    if (rows < c.min_particles_through_thickness) {
      check.fail(layer_key(k, "thickness"), fmt::format("{:g} m", l.thickness_m),
                 fmt::format("layer '{}' gets {} particle row(s) through its thickness at "
                             "case.spacing = {:g} m; at least {} are needed (refine the spacing)",
                             l.name, rows, c.spacing_m, c.min_particles_through_thickness));
    }
    if (rows < warn_particles_through_thickness) {
      rep.warnings.push_back(
          fmt::format("layer '{}' has {} particles through its thickness "
                      "({:g} m at spacing {:g} m); 4 or more are advised",
                      l.name, rows, l.thickness_m, c.spacing_m));
    }
  }
}

/// Samples body `id` on its lattice and appends its particles to `out` (volumes scaled to the
/// shape's exact volume); returns its report.
BodyReport sample_body(const Case& c, const CaseChecker& check, const Body& b, std::size_t id,
                       double density_kg_m3, std::int32_t material, ParticleSet& out,
                       LayoutReport& rep) {
  const int dims = spatial_dimension(c.dimension);
  const double spacing = c.spacing_m;
  const Shape& shape = *b.shape;

  // The modelled part of the local bounding box: r >= 0 (axisymmetric), the symmetry planes.
  Vec3d lo = shape.lower();
  Vec3d hi = shape.upper();
  if (c.dimension == Dimension::axisymmetric) lo[0] = 0.0;
  if (c.dimension == Dimension::three_d && c.symmetry != Symmetry::none) lo[0] = 0.0;
  if (c.dimension == Dimension::three_d && c.symmetry == Symmetry::quarter) lo[1] = 0.0;
  const LatticeGrid grid = make_lattice_grid(c.lattice, dims, spacing, lo, hi);
  const double site = grid.site_measure();

  const std::size_t first = out.size();
  std::vector<Vec3d> positions;
  std::vector<double> volumes;
  grid.for_each_site([&](const Vec3d& local) {
    if (!shape.contains(local)) return;
    double volume = site;  // planar: area x 1 m depth; 3-D: cell volume
    if (c.dimension == Dimension::axisymmetric) volume = 2.0 * pi * local[0] * site;
    positions.push_back(to_layout(b.placement, local, dims));
    volumes.push_back(volume);
  });
  if (positions.empty()) {
    check.fail(b.is_layer ? layer_key(id - 1, "thickness") : std::string("projectile.diameter"), "",
               fmt::format("body '{}' ({}) gets no particle at case.spacing = {:g} m", b.name,
                           shape.description(), spacing));
  }

  BodyReport br;
  br.name = b.name;
  br.material = b.material;
  br.shape = shape.description();
  br.density_kg_m3 = density_kg_m3;
  br.exact_volume_m3 = shape.exact_volume(c.dimension, c.symmetry);
  for (double v : volumes) br.lattice_volume_m3 += v;
  br.volume_correction = br.exact_volume_m3 / br.lattice_volume_m3;
  br.stacking_pitch_m = grid.cell_size[2];
  br.particles_through_thickness = b.is_layer ? grid.rows(2) : 0;
  if (std::abs(br.volume_correction - 1.0) > warn_volume_correction) {
    rep.warnings.push_back(fmt::format(
        "body '{}': the lattice volume differs from the exact volume by {:+.1f} %; particle "
        "volumes scaled by {:.4f} (refine the spacing)",
        b.name, 100.0 * (1.0 / br.volume_correction - 1.0), br.volume_correction));
  }

  const double h = c.smoothing_length_factor * spacing;
  out.resize(first + positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const std::size_t p = first + i;
    out.position[p] = positions[i];
    out.velocity[p] = b.velocity;
    out.volume[p] = volumes[i] * br.volume_correction;
    out.mass[p] = br.density_kg_m3 * out.volume[p];
    out.smoothing_length[p] = h;
    out.density[p] = br.density_kg_m3;
    out.pressure[p] = 0.0;
    out.material[p] = material;
    out.body[p] = static_cast<std::int32_t>(id);
    br.layout_volume_m3 += out.volume[p];
    br.mass_kg += out.mass[p];
  }
  br.particles = positions.size();
  return br;
}

}  // namespace

ParticleSet generate_layout(const Case& c, LayoutReport* report) {
  check_case(c);
  const CaseChecker check(c);
  LayoutReport local_report;
  LayoutReport& rep = report != nullptr ? *report : local_report;
  rep = LayoutReport{};

  const std::vector<Body> bodies = make_bodies(c, rep);
  // The size (case.max_particles) and the widths, before any lattice is made; a mesh
  // projectile's share is known now that it is read.
  {
    const Shape& projectile = *bodies.front().shape;
    double mesh_particles = 0.0;
    double mesh_width = 0.0;
    if (c.projectile.shape == ProjectileShape::mesh) {
      mesh_particles = mesh_estimate(c, projectile);
      mesh_width = projectile.lateral_size();
    }
    check_case_size(c, mesh_particles, mesh_width);
  }
  check_layer_rows(c, check, rep);

  ParticleSet out;
  out.dimension = c.dimension;
  out.time_s = 0.0;
  out.case_toml = c.resolved_toml;
  out.spacing_m = c.spacing_m;
  std::map<std::string, double> densities;
  std::map<std::string, std::int32_t> material_ids;
  for (const Body& b : bodies) {
    if (!material_ids.contains(b.material)) {
      material_ids[b.material] = static_cast<std::int32_t>(out.material_names.size());
      out.material_names.push_back(b.material);
      densities[b.material] = material_density(c.materials_dir, b.material);
    }
  }
  for (std::size_t id = 0; id < bodies.size(); ++id) {
    const Body& b = bodies[id];
    out.body_names.push_back(b.name);
    rep.bodies.push_back(sample_body(c, check, b, id, densities.at(b.material),
                                     material_ids.at(b.material), out, rep));
  }
  out.check_consistent();
  return out;
}

}  // namespace sphield::geometry
