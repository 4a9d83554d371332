#pragma once
// A damage-area map of a layer (the rear wall): the layer's particles binned by lateral position
// — the signed x from -half_width to +half_width in planar runs, the radius r from 0 to
// half_width in axisymmetric and 3-D runs — in bins of a given width (default: one spacing).
// Per bin (mass-weighted, ring masses in axisymmetric runs): the failed fraction (failed flag),
// the damaged fraction (broken: failed flag or damage >= threshold), the mean and the maximum
// damage (particle_state.hpp). Particles outside the range (fragments thrown sideways) are left
// out.
#include <cstddef>
#include <string>
#include <vector>

#include "postproc/shield_frame.hpp"

namespace sphield::postproc {

struct DamageBin {
  double lateral_min_m = 0;
  double lateral_max_m = 0;
  std::size_t particles = 0;
  double mass_kg = 0;
  double failed_fraction = 0;
  double damaged_fraction = 0;
  double mean_damage = 0;
  double max_damage = 0;
};

/// bin_width_m <= 0 means one spacing.
[[nodiscard]] std::vector<DamageBin> damage_map(const ParticleSet& particles,
                                                const ShieldFrame& frame, std::size_t layer_index,
                                                double damage_threshold, double bin_width_m = 0);

/// CSV text: lateral_min_m,lateral_max_m,particles,mass_kg,failed_fraction,damaged_fraction,
/// mean_damage,max_damage (one line per bin after the header).
[[nodiscard]] std::string damage_map_csv(const std::vector<DamageBin>& bins);

}  // namespace sphield::postproc
