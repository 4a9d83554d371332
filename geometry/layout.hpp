#pragma once
// Particle layouts from CGAL geometry: plates, spheres, cylinders and closed triangle meshes
// (STL/OFF/OBJ), on square/hexagonal (2-D) or cubic/close-packed (3-D) lattices, in 2-D planar
// cross-section, 2-D axisymmetric (r-z half plane, ring volumes) or 3-D with symmetry planes.
#include <string>
#include <vector>

#include "core/case.hpp"
#include "core/particle_set.hpp"

namespace sphield::geometry {

using core::Case;
using core::ParticleSet;

struct BodyReport {
  std::string name;
  std::string material;
  std::size_t particles = 0;
  double mass_kg = 0;
  double exact_volume_m3 = 0;   // of the modelled part (after symmetry), analytic or mesh volume
  double layout_volume_m3 = 0;  // sum of particle volumes
  int particles_through_thickness = 0;  // layers only
  // Added by the layout generator:
  std::string shape;             // e.g. "sphere of diameter 0.015 m"
  double density_kg_m3 = 0;      // material density (mass = density x volume per particle)
  double lattice_volume_m3 = 0;  // sum of the lattice's own particle volumes, before correction
  double volume_correction =
      1;                        // exact / lattice volume, applied uniformly to the body's particles
  double stacking_pitch_m = 0;  // lattice pitch along the body's axis (adjusted to the thickness)
};

struct LayoutReport {
  std::vector<BodyReport> bodies;
  std::vector<std::string> warnings;  // e.g. "layer 'bumper' has 3 particles through its thickness"
};

/// Builds the layout of a case: projectile (body 0, named "projectile") then each layer
/// (body k, named after the layer). Velocity of the projectile from its speed and angle.
///
/// Conventions (SI; geometry/README.md has the full description):
/// - Layers are stacked along the last axis (y in 2-D, z in 3-D), front to back, each starting at
///   its Layer::front_m; a layer is a disc of diameter width (a width x thickness rectangle in
///   planar runs, per metre of depth). The projectile lies in front (negative stacking
///   coordinate), its leading point standoff_m ahead of the first layer's front face, centred on
///   the lateral origin; its velocity is V (sin a, cos a) in 2-D, V (sin a, 0, cos a) in 3-D.
///   A cylinder's axis and a mesh's +z axis point along the velocity.
/// - Oblique impact (a != 0) is planar or 3-D without symmetry only: axisymmetric runs and the
///   3-D half (x >= 0) and quarter (x, y >= 0) models are normal impacts (InputError otherwise).
/// - Each body has its own lattice (lattice.hpp) aligned with its faces; particles sit at the
///   lattice sites inside the body (cell-centre membership). Particle volume: the site's cell
///   area x 1 m (planar), the ring 2 pi r dA (axisymmetric), the cell volume (3-D). Each body's
///   particle volumes are then scaled uniformly by exact / lattice volume (reported as
///   BodyReport::volume_correction; 1 to round-off for plates in 2-D) so that every body's mass
///   is rho x its exact volume, and a diameter sweep sees a mass that varies smoothly with the
///   diameter. A correction beyond 2 % adds a warning (the resolution is too coarse).
/// - smoothing_length = smoothing_length_factor x spacing; density = the material's density;
///   pressure 0. Fewer than 4 particles through a layer's thickness: a warning; fewer than
///   Case::min_particles_through_thickness: InputError.
/// Throws InputError (e.g. fewer than 2 particles through a layer, unreadable mesh).
[[nodiscard]] ParticleSet generate_layout(const Case& c, LayoutReport* report = nullptr);

}  // namespace sphield::geometry
