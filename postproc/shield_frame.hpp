#pragma once
// The shield's frame as the post-processor sees it: which body is which layer, where each
// layer's faces were before the impact, and the coordinate conventions of geometry/README.md.
//
// Axes: the stacking (axial) axis is y in 2-D (planar, axisymmetric) and z in 3-D; a normal
// impact travels in +axial along the lateral origin. The *lateral distance* of a point is |x| in
// planar runs, x = r >= 0 in axisymmetric runs and sqrt(x^2 + y^2) in 3-D; the *lateral speed*
// of a velocity is |v_x| in 2-D and sqrt(v_x^2 + v_y^2) in 3-D.
// A layer's *rim* is the band of lateral distance >= half_width - 1.5 s: the plate's edge for a
// disk (axisymmetric, 3-D) or a strip (planar), and all four edges of a square 3-D plate (whose
// edge points have r >= max(|x|, |y|) = half width).
#include <cstddef>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "core/particle_set.hpp"

namespace sphield::postproc {

using core::Dimension;
using core::ParticleSet;
using core::Vec3d;

struct LayerFrame {
  std::string name;         // body name (the case's layer name)
  int body = -1;            // body id in the particle files
  double front_m = 0;       // original front face along the axial axis
  double rear_m = 0;        // original rear face
  double half_width_m = 0;  // half the lateral extent (the radius of axisymmetric/3-D plates)
  /// Axial position of the rearmost particle row before the impact: the zero of the rear-face
  /// deflection (the lattice puts it half a row pitch inside the rear face).
  double reference_rear_axial_m = 0;
};

struct ShieldFrame {
  Dimension dimension = Dimension::planar;
  double spacing_m = 0;            // initial lattice spacing s
  int projectile_body = 0;         // "projectile"
  std::vector<LayerFrame> layers;  // front to back; layers.front() the bumper, back() the rear wall

  [[nodiscard]] const LayerFrame& bumper() const { return layers.front(); }
  [[nodiscard]] const LayerFrame& rear_wall() const { return layers.back(); }
  [[nodiscard]] std::size_t rear_wall_index() const { return layers.size() - 1; }
  /// Index into layers of a body id, or -1 when the body is not a layer (the projectile).
  [[nodiscard]] int layer_of_body(int body) const;
};

/// 1 in 2-D (y), 2 in 3-D (z).
[[nodiscard]] int axial_axis(Dimension d);
[[nodiscard]] double axial(Dimension d, const Vec3d& x);
[[nodiscard]] double lateral_distance(Dimension d, const Vec3d& x);
[[nodiscard]] double lateral_speed(Dimension d, const Vec3d& v);

/// The spacing of a set: spacing_m when positive, else the median smoothing length / 1.3 (the
/// layout's default h factor).
[[nodiscard]] double spacing_of(const ParticleSet& particles);

/// The frame from a case (layer faces and widths) and the first snapshot (body ids by name,
/// spacing, reference rear rows). A layer whose particles disagree with the case faces by more
/// than one spacing takes its faces from the particles, with a message appended to warnings.
/// Throws core::InputError when a layer has no particles in the first snapshot.
[[nodiscard]] ShieldFrame frame_from_case(const core::Case& c, const ParticleSet& first,
                                          std::vector<std::string>* warnings = nullptr);
/// The frame from the particles alone (no case text): bodies 1..n-1 are the layers in id order,
/// faces at the extreme particle rows -/+ half a spacing, half width at the largest lateral
/// distance + half a spacing. Throws core::InputError when the set has no layer body.
[[nodiscard]] ShieldFrame frame_from_particles(const ParticleSet& first);

}  // namespace sphield::postproc
