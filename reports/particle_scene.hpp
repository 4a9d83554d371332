#pragma once
// What the particle figures show, as plain data (the drawing is particle_render.hpp): each
// particle of a snapshot placed in the figure's plane, with the value it is coloured by.
//
// The plane: in planar runs (x, y); in axisymmetric runs the (r, axis) half-plane mirrored to
// -r so the section reads as the full shield; in 3-D runs the slice |y| <= 0.75 spacing through
// the axis (mirrored to -x when the run keeps only x >= 0). Two orientations:
//   axial_horizontal    the impact travels left to right (whole-shield views);
//   lateral_horizontal  the plate lies flat and the impact comes from the top (close-ups of a
//                       thin, wide layer).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/particle_set.hpp"
#include "postproc/shield_frame.hpp"

namespace sphield::reports {

enum class Orientation { axial_horizontal, lateral_horizontal };

struct ViewBox {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // m, in the figure plane
  [[nodiscard]] double width() const { return x1 - x0; }
  [[nodiscard]] double height() const { return y1 - y0; }
};

struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// Particles in the figure plane: x, y (m) and a depth (drawing order, larger on top), and the
/// value each is coloured by. One entry per drawn copy (mirrored particles twice).
struct ScenePoints {
  std::vector<std::array<double, 3>> xyz;
  std::vector<double> values;
};

/// The shield seen by the figures: the frame (layers, bodies, spacing) and where the
/// projectile starts, from the first snapshot.
struct SceneGeometry {
  postproc::ShieldFrame frame;
  bool mirrored = false;  // the lateral axis is shown on both sides of the axis
  double projectile_axial_min_m = 0;
  double projectile_axial_max_m = 0;
  double projectile_lateral_max_m = 0;
};
[[nodiscard]] SceneGeometry scene_geometry(const postproc::ShieldFrame& frame,
                                           const core::ParticleSet& first);

/// The whole shield and the projectile's start, with a margin, behind the rear wall a tenth of
/// the shield's depth more (spall and perforation debris), and room above and below for the
/// panel's title and scale bar.
[[nodiscard]] ViewBox whole_view(const SceneGeometry& g,
                                 Orientation o = Orientation::axial_horizontal);
/// One layer and one thickness (at least 2 mm) in front of and behind it, its full width.
[[nodiscard]] ViewBox layer_view(const SceneGeometry& g, std::size_t layer,
                                 Orientation o = Orientation::lateral_horizontal);
/// The layers' original outlines in the figure plane.
[[nodiscard]] std::vector<Rect> layer_outlines(const SceneGeometry& g, Orientation o);

/// |v| in km/s.
[[nodiscard]] ScenePoints speed_points(const core::ParticleSet& p, const SceneGeometry& g,
                                       Orientation o);

/// Damage state of a particle, as the post-processor defines it (postproc/particle_state.hpp):
/// failed (the failed flag, seed eq. 8), damaged (damage >= threshold, not failed), intact.
enum class DamageState { intact = 0, damaged = 1, failed = 2 };
struct StateCounts {
  std::size_t intact = 0, damaged = 0, failed = 0;
  [[nodiscard]] std::size_t total() const { return intact + damaged + failed; }
};
/// Values 0, 1, 2 (DamageState); failed drawn above damaged above intact. counts: per particle
/// of the snapshot (not per drawn copy), all bodies.
[[nodiscard]] ScenePoints state_points(const core::ParticleSet& p, const SceneGeometry& g,
                                       Orientation o, double damage_threshold,
                                       StateCounts* counts = nullptr);
[[nodiscard]] std::vector<DamageState> damage_states(const core::ParticleSet& p,
                                                     double damage_threshold);

/// |field| of the particles of the given bodies (all bodies when empty); particles without the
/// field are left out.
[[nodiscard]] ScenePoints field_points(const core::ParticleSet& p, const SceneGeometry& g,
                                       Orientation o, const std::string& field,
                                       const std::vector<int>& bodies = {});

/// The largest value, 0 when empty.
[[nodiscard]] double max_value(const ScenePoints& points);

}  // namespace sphield::reports
