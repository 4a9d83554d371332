#pragma once
// Fragments: connected components of the particle graph in which two particles are linked when
//   neither is broken (postproc/particle_state.hpp) and |x_i - x_j| < F (h_i + h_j) / 2,
// F = PostOptions::link_factor (default 1.2, reasons there). A broken particle is debris or dust
// on its own: a fragment of one particle. Distances are taken in the modelled plane (2-D) or
// space (3-D). The search uses a cell list of edge F * median(h): O(N) at bounded density; a
// particle with a larger h searches its own, larger ball, so every link is found.
//
// Per fragment (in axisymmetric runs masses are ring masses and positions lie in the r-z plane):
//   mass_kg        sum of particle masses
//   centre_m       mass-weighted mean position
//   velocity_m_s   mass-weighted mean velocity (the centre-of-mass velocity; in axisymmetric runs
//                  the x component is the mass-weighted radial velocity, the ring's expansion
//                  rate, as a ring has no net lateral momentum)
//   size_m         the largest extent of the fragment: over the modelled axes, max - min of the
//                  particle centres plus one spacing s (each particle's own width); in
//                  axisymmetric runs a fragment with a particle within one spacing of the axis
//                  spans 2 r_max + s radially (its meridian cross-section, mirrored).
//   body           the body contributing the most mass (lowest id on a tie), with the mass from
//                  each body in mass_by_body_kg
// Fragment ids are 0, 1, ... in decreasing mass (ties: lowest first particle index first).
#include <cstddef>
#include <vector>

#include "core/particle_set.hpp"

namespace sphield::postproc {

struct FragmentOptions {
  double link_factor = 1.2;
  /// false: only particles of the same body link (the per-body components used to find the
  /// intact part of each layer).
  bool link_across_bodies = true;
};

struct Fragment {
  int id = 0;
  double mass_kg = 0;
  core::Vec3d centre_m{0, 0, 0};
  core::Vec3d velocity_m_s{0, 0, 0};
  double speed_m_s = 0;
  double size_m = 0;
  std::size_t particles = 0;
  int body = 0;
  std::vector<double> mass_by_body_kg;  // indexed by body id
  std::size_t first_particle = 0;       // lowest particle index in the fragment
};

struct Fragmentation {
  std::vector<int> fragment_of;     // per particle: fragment id
  std::vector<Fragment> fragments;  // by id
};

/// Connected components alone: label[i] in 0 .. count-1, numbered in order of first particle.
struct Components {
  std::vector<int> label;
  std::size_t count = 0;
};
[[nodiscard]] Components link_components(const core::ParticleSet& particles,
                                         const std::vector<char>& broken,
                                         const FragmentOptions& options);

/// Fragments of a particle set; broken[i] != 0 marks broken particles (size N).
[[nodiscard]] Fragmentation find_fragments(const core::ParticleSet& particles,
                                           const std::vector<char>& broken,
                                           const FragmentOptions& options);

}  // namespace sphield::postproc
