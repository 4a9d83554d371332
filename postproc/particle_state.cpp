// Damage and failure flags of a snapshot's particles.
#include "postproc/particle_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/input_error.hpp"

namespace sphield::postproc {

// eq (8), eq (16): the solver's failure criterion of limiting specific dissipation (D reaches D*
// for the metals, D^C reaches D*^C for the composites) sets the "failed" field; here it is read
// back as the failed flag that makes a particle broken.
std::vector<char> failed_flags(const core::ParticleSet& particles) {
  std::vector<char> failed(particles.size(), 0);
  const auto it = particles.scalars.find("failed");
  if (it == particles.scalars.end()) return failed;
  for (std::size_t i = 0; i < failed.size(); ++i) failed[i] = it->second[i] > 0.5 ? 1 : 0;
  return failed;
}

std::vector<double> particle_damage(const core::ParticleSet& particles) {
  std::vector<double> damage(particles.size(), 0.0);
  // The composite's damage tensor in full: damage_z is the hoop component in axisymmetric runs
  // (and the out-of-plane one in 3-D), damage_xz and damage_yz exist in 3-D only.
  static constexpr std::array<const char*, 8> fields{"volume_damage", "shear_damage", "damage_x",
                                                     "damage_y",      "damage_z",     "damage_xy",
                                                     "damage_xz",     "damage_yz"};
  for (const char* name : fields) {
    const auto it = particles.scalars.find(name);
    if (it == particles.scalars.end()) continue;
    for (std::size_t i = 0; i < damage.size(); ++i) {
      if (!std::isfinite(it->second[i])) {
        throw core::InputError(core::input_error_text(
            "", 0, fmt::format("{}[{}]", name, i), fmt::format("{}", it->second[i]),
            "damage must be finite; the snapshot's state is not usable"));
      }
      damage[i] = std::max(damage[i], std::abs(it->second[i]));
    }
  }
  const auto failed = failed_flags(particles);
  for (std::size_t i = 0; i < damage.size(); ++i) {
    if (failed[i]) damage[i] = 1.0;
  }
  return damage;
}

std::vector<char> broken_mask(const core::ParticleSet& particles, double damage_threshold) {
  const auto damage = particle_damage(particles);
  std::vector<char> broken(damage.size(), 0);
  for (std::size_t i = 0; i < damage.size(); ++i) broken[i] = damage[i] >= damage_threshold ? 1 : 0;
  return broken;
}

}  // namespace sphield::postproc
