#pragma once
// The integrity of one layer in one snapshot — for the rear wall, the NASA ballistic-limit
// criterion (failure = perforation OR detached spall); for the other layers, for information.
//
// Definitions (s spacing, F link factor, h_i smoothing length, "broken" as in particle_state.hpp,
// "same-body fragments" = fragments linking only the layer's own unbroken particles):
// * Intact part: the same-body fragments that contain a rim particle (lateral distance >=
//   half_width - 1.5 s), i.e. what the plate's edge still holds. In a planar run a hole splits
//   it into two halves; both belong to it.
// * Occupancy grid: cells of s/2 (coarser if more than 2e7 cells would be needed) cover the
//   plate laterally (within its half width, and within the layer's particles: a symmetry plane
//   or the axis bounds it) and axially from in front of the intact part to behind it. A cell
//   belongs to its nearest layer particle p within p's cover radius F h_p / 2 (half a link) and
//   is *solid* when p is an unbroken particle of the intact part, *open* otherwise (nearest
//   particle broken or detached, or none within reach). A crack of broken particles is thus open
//   over its own width, and an empty gap opens where it is wider than a link. Particles of
//   other bodies neither block nor open cells: debris does not plug a hole.
// * Through path: the open cells connected (4-neighbours in 2-D, 6 in 3-D) to the grid's front
//   face reach its rear face.                                                 -> perforation
// * Hole diameter (0 without a through path): the narrowest aperture of the connected open
//   region, over the grid's axial rows, measured to the edges (centre -/+ s/2) of the solid
//   particles that bound it: planar: from the bounding particle's edge on one side to the one on
//   the other; axisymmetric: 2 x (r of the radially bounding particle - s/2) = 2 x max r of the
//   opening; 3-D: the diameter of the circle of the region's area in the row (mirrored across
//   symmetry planes) plus twice the mean gap between the region's boundary faces and the
//   bounding particles' edges. A hole drilled in a lattice (edge particles at D/2 + s/2) gives D
//   in planar and axisymmetric runs; any hole is measured within one spacing.
// * Material behind: particles of other bodies, laterally within the grid, more than their own
//   h beyond the original rear face, moving in +axial, and in the rear region (open cells
//   connected to the grid's rear face, or past the grid's rear end). A bulged wall's crater is
//   not the rear region, so debris inside it does not count.                  -> perforation
//   (The layer's own material behind its rear face is either the bulge, i.e. the intact part,
//   or a detached fragment, judged below: counting it here would make detached spall
//   indistinguishable from perforation.)
// * Spall (detached fragments leaving the rear face): same-body fragments outside the intact
//   part (unbroken pieces, or single broken particles) whose centre of mass is beyond the
//   original rear face, whose centre-of-mass axial velocity exceeds the velocity threshold,
//   that have lost contact with the wall, and that hold more than half their mass in the rear
//   region. Contact: the layer's particles within link distance of each other, broken or not;
//   a fragment is in contact when a chain of such contacts joins it to the intact part (so
//   broken material still lying on a bulging rear face is not spall, and a spall disk counts
//   once it has flown clear of the wall and of the broken particles around it). -> detached_spall
// * Deflection: max axial position of the intact part's particles minus the rearmost particle
//   row's position before the impact (LayerFrame::reference_rear_axial_m); >= 0.
// * Failed fraction: mass fraction of the layer's particles that are broken (failed flag or
//   damage >= threshold); failed_flag_fraction: of the failed flag alone.
// Failure mode: perforation if a through path or material behind, else detached_spall if any
// spall mass, else none.
#include <cstddef>
#include <string_view>
#include <vector>

#include "postproc/fragments.hpp"
#include "postproc/post_options.hpp"
#include "postproc/shield_frame.hpp"

namespace sphield::postproc {

/// Damage above which a particle that has not failed counts as damaged (1 %).
inline constexpr double damaged_not_failed_threshold = 0.01;

enum class FailureMode { none = 0, detached_spall = 1, perforation = 2 };  // ordered by severity
[[nodiscard]] std::string_view to_string(
    FailureMode mode);  // "none" | "detached_spall" | "perforation"

struct LayerIntegrity {
  std::size_t layer_index = 0;
  double mass_kg = 0;         // the layer body's mass
  double intact_mass_kg = 0;  // mass of the intact part
  bool through_path = false;
  double hole_diameter_m = 0;
  double material_behind_mass_kg = 0;
  std::size_t material_behind_particles = 0;
  double spall_mass_kg = 0;
  std::size_t spall_fragments = 0;
  double max_deflection_m = 0;
  double failed_fraction = 0;
  double failed_flag_fraction = 0;
  /// Mass fraction damaged (damage >= damaged_not_failed_threshold) but not failed: material the
  /// damage model weakened without fracturing it (the seed's conclusion compares it with fracture).
  double damaged_not_failed_fraction = 0;
  FailureMode mode = FailureMode::none;
  std::vector<char> intact;  // per particle: in the intact part
  std::vector<char> spall;   // per particle: in a spall fragment
};

/// Analyses frame.layers[layer_index]. broken: broken_mask(); same_body: link_components() with
/// link_across_bodies = false and the link factor of options; contact: contact_components().
[[nodiscard]] LayerIntegrity analyse_layer(const ParticleSet& particles, const ShieldFrame& frame,
                                           std::size_t layer_index, const std::vector<char>& broken,
                                           const Components& same_body, const Components& contact,
                                           const PostOptions& options);

/// Same-body components linked by distance alone (broken particles included): the contact graph.
[[nodiscard]] Components contact_components(const ParticleSet& particles, double link_factor);

}  // namespace sphield::postproc
