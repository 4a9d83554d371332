#pragma once
// Per-particle damage state as the post-processor reads it from a snapshot.
//   damage(i) = max(ω, α, |ω_x|, |ω_y|, |ω_z|, |ω_xy|, |ω_xz|, |ω_yz|) over the fields present
//               (volume_damage, shear_damage, damage_x, damage_y, damage_z — the hoop component
//               in axisymmetric runs —, damage_xy, damage_xz, damage_yz); 1 for a failed
//               particle; 0 when a set carries none of them (a layout).
//   broken(i) = failed(i) != 0  or  damage(i) >= damage_threshold.
// "failed" is the limiting specific dissipation criterion (seed eq. 8) set by the solver; a
// failed particle keeps its mass and momentum but carries no tension or shear.
#include <vector>

#include "core/particle_set.hpp"

namespace sphield::postproc {

/// damage(i) for every particle, as defined above. Throws core::InputError at a non-finite
/// damage value (a NaN would otherwise read as undamaged and give the verdict "none").
[[nodiscard]] std::vector<double> particle_damage(const core::ParticleSet& particles);
/// The failed flag (scalar "failed" > 0.5) for every particle; all false when absent.
[[nodiscard]] std::vector<char> failed_flags(const core::ParticleSet& particles);
/// broken(i) for every particle, as defined above.
[[nodiscard]] std::vector<char> broken_mask(const core::ParticleSet& particles,
                                            double damage_threshold);

}  // namespace sphield::postproc
