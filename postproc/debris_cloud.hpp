#pragma once
// The debris cloud in one snapshot: the material that passed through the bumper.
//   debris(i) = the particle is beyond the first layer's original rear face, is not in the intact
//               part of its layer (layer_integrity.hpp), and is not rear-wall material (the rear
//               wall's own fragments are judged by the verdict: spall) unless the shield has a
//               single layer.
// Metrics, over the debris particles (axisymmetric runs: ring masses, r-z plane):
//   mass_kg, particles; momentum_kg_m_s = sum m v (the radial component is 0 in axisymmetric runs:
//   a ring carries no net lateral momentum); kinetic_energy_j = sum m |v|^2 / 2.
//   fragments: the number of distinct fragments (fragments.hpp, linked across bodies) holding
//   debris particles; each fragment's debris mass (the mass of its debris particles) gives
//   largest_fragment_mass_kg and mass_distribution (decade bins [10^k, 10^(k+1)) kg: fragment
//   count and mass per bin, increasing k).
//   leading_edge_velocity_m_s = max axial velocity of a debris particle (exact; set by one
//   particle); leading_edge_velocity_p95_m_s = the mass-weighted 95th percentile: the smallest
//   debris axial velocity v such that the debris moving no faster than v holds >= 95 % of the
//   debris mass; leading_edge_position_m = max axial position of a debris particle.
//   radial_velocity_m_s = max lateral speed of a debris particle (|v_x| in 2-D,
//   sqrt(v_x^2 + v_y^2) in 3-D).
//   half_angle_deg = atan(radial_velocity / leading_edge_velocity), in degrees: the half-angle of
//   the cone from the impact point whose envelope is set by the fastest lateral and the fastest
//   axial motion of the cloud; 0 without debris; 90 when nothing moves forward.
//   projectile / bumper / other: mass, axial momentum and kinetic energy of the debris from the
//   projectile body, from the first layer's body, and from any other layer.
//   at_rear_wall: the same for debris at or beyond the rear wall's original front face.
//   touching_rear_wall_mass_kg: the mass of debris at the rear wall or within its own smoothing
//   length h short of the front face, where the contact force holds a particle that strikes
//   the wall (it may rebound without ever passing the face): whether the debris has arrived.
//   rear_wall_axial_momentum_kg_m_s, rear_wall_kinetic_energy_j: of the whole rear-wall body
//   (what the wall has received).
#include <cstddef>
#include <vector>

#include "postproc/fragments.hpp"
#include "postproc/shield_frame.hpp"

namespace sphield::postproc {

struct MaterialShare {
  double mass_kg = 0;
  double axial_momentum_kg_m_s = 0;
  double kinetic_energy_j = 0;
};

struct MassBin {
  int decade = 0;  // bin [10^decade, 10^(decade+1)) kg
  std::size_t fragments = 0;
  double mass_kg = 0;
};

struct DebrisCloud {
  double mass_kg = 0;
  std::size_t particles = 0;
  Vec3d momentum_kg_m_s{0, 0, 0};
  double kinetic_energy_j = 0;
  std::size_t fragments = 0;
  double largest_fragment_mass_kg = 0;
  std::vector<MassBin> mass_distribution;
  double leading_edge_velocity_m_s = 0;
  double leading_edge_velocity_p95_m_s = 0;
  double leading_edge_position_m = 0;
  double radial_velocity_m_s = 0;
  double half_angle_deg = 0;
  MaterialShare projectile, bumper, other;
  MaterialShare at_rear_wall;
  double touching_rear_wall_mass_kg = 0;
  double rear_wall_axial_momentum_kg_m_s = 0;
  double rear_wall_kinetic_energy_j = 0;
};

/// debris(i) as defined above; intact_by_layer[k] is LayerIntegrity::intact of frame.layers[k].
[[nodiscard]] std::vector<char> debris_mask(
    const ParticleSet& particles, const ShieldFrame& frame,
    const std::vector<const std::vector<char>*>& intact_by_layer);

/// The metrics above for the particles with debris[i] != 0.
[[nodiscard]] DebrisCloud measure_debris_cloud(const ParticleSet& particles,
                                               const ShieldFrame& frame,
                                               const std::vector<char>& debris,
                                               const Fragmentation& fragments);

}  // namespace sphield::postproc
