// Damage-area map of a layer by lateral position.
#include "postproc/damage_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "postproc/particle_state.hpp"

namespace sphield::postproc {

std::vector<DamageBin> damage_map(const ParticleSet& ps, const ShieldFrame& frame,
                                  std::size_t layer_index, double damage_threshold,
                                  double bin_width_m) {
  const LayerFrame& layer = frame.layers.at(layer_index);
  const double width = bin_width_m > 0 ? bin_width_m : frame.spacing_m;
  const bool signed_lateral = ps.dimension == Dimension::planar;
  const double lo = signed_lateral ? -layer.half_width_m : 0.0;
  const double hi = layer.half_width_m;
  const auto count = static_cast<std::size_t>(std::max(1.0, std::ceil((hi - lo) / width - 1e-9)));
  std::vector<DamageBin> bins(count);
  for (std::size_t b = 0; b < count; ++b) {
    bins[b].lateral_min_m = lo + static_cast<double>(b) * width;
    bins[b].lateral_max_m = std::min(hi, lo + static_cast<double>(b + 1) * width);
  }
  const auto damage = particle_damage(ps);
  const auto failed = failed_flags(ps);
  std::vector<double> failed_mass(count, 0), damaged_mass(count, 0), damage_mass(count, 0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.body[i] != layer.body) continue;
    const double x =
        signed_lateral ? ps.position[i][0] : lateral_distance(ps.dimension, ps.position[i]);
    if (x < lo || x > hi) continue;
    const auto b = std::min(count - 1, static_cast<std::size_t>((x - lo) / width));
    const double m = ps.mass[i];
    auto& bin = bins[b];
    ++bin.particles;
    bin.mass_kg += m;
    if (failed[i]) failed_mass[b] += m;
    if (failed[i] || damage[i] >= damage_threshold) damaged_mass[b] += m;
    damage_mass[b] += m * damage[i];
    bin.max_damage = std::max(bin.max_damage, damage[i]);
  }
  for (std::size_t b = 0; b < count; ++b) {
    if (!(bins[b].mass_kg > 0)) continue;
    bins[b].failed_fraction = failed_mass[b] / bins[b].mass_kg;
    bins[b].damaged_fraction = damaged_mass[b] / bins[b].mass_kg;
    bins[b].mean_damage = damage_mass[b] / bins[b].mass_kg;
  }
  return bins;
}

std::string damage_map_csv(const std::vector<DamageBin>& bins) {
  std::string out =
      "lateral_min_m,lateral_max_m,particles,mass_kg,failed_fraction,damaged_fraction,mean_damage,"
      "max_damage\n";
  for (const auto& b : bins) {
    out += fmt::format("{:.9g},{:.9g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", b.lateral_min_m,
                       b.lateral_max_m, b.particles, b.mass_kg, b.failed_fraction,
                       b.damaged_fraction, b.mean_damage, b.max_damage);
  }
  return out;
}

}  // namespace sphield::postproc
