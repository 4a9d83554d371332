#pragma once
// Synthetic particle sets with known answers for the post-processor tests: square/cubic
// lattices of spacing s with particles at cell centres, h = 1.3 s, masses of the modelled
// element (planar: rho s^2 per metre of depth; axisymmetric: the ring, rho 2 pi r s^2;
// 3-D: rho s^3).
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "core/particle_set.hpp"
#include "postproc/shield_frame.hpp"

namespace sphield::postproc::testing {

using core::Dimension;
using core::ParticleSet;
using core::Vec3d;

inline constexpr double density = 2700.0;

/// An empty set with the scalar fields the solver writes, bodies "projectile", "bumper",
/// "rear_wall" (0, 1, 2).
inline ParticleSet empty_set(Dimension d, double s) {
  ParticleSet p;
  p.dimension = d;
  p.spacing_m = s;
  p.body_names = {"projectile", "bumper", "rear_wall"};
  p.material_names = {"Al2017-T4", "Al6061-T6", "Al2219-T87"};
  for (const char* name : {"failed", "volume_damage", "shear_damage", "specific_dissipation",
                           "temperature", "specific_internal_energy"}) {
    p.scalars[name] = {};
  }
  return p;
}

/// Appends one particle (scalars zero, temperature 293 K).
inline std::size_t add_particle(ParticleSet& p, int body, const Vec3d& x, const Vec3d& v,
                                double s) {
  const std::size_t i = p.size();
  p.resize(i + 1);
  p.position[i] = x;
  p.velocity[i] = v;
  const double element = p.dimension == Dimension::three_d ? s * s * s
                         : p.dimension == Dimension::axisymmetric
                             ? 2.0 * std::numbers::pi * x[0] * s * s
                             : s * s;
  p.volume[i] = element;
  p.mass[i] = density * element;
  p.smoothing_length[i] = 1.3 * s;
  p.density[i] = density;
  p.material[i] = body;
  p.body[i] = body;
  for (auto& [name, values] : p.scalars) values.push_back(name == "temperature" ? 293.0 : 0.0);
  return i;
}

/// A plate of body `body`: lateral |x| < half_width (planar), 0 < r < half_width (axisymmetric),
/// |x|, |y| < half_width (3-D), axially [front, front + thickness]. keep(x) filters sites.
/// Returns the indices added.
inline std::vector<std::size_t> add_plate(ParticleSet& p, int body, double front, double thickness,
                                          double half_width, double s,
                                          const std::function<bool(const Vec3d&)>& keep = {},
                                          const Vec3d& velocity = {0, 0, 0}) {
  std::vector<std::size_t> added;
  const int rows = static_cast<int>(std::lround(thickness / s));
  const int half = static_cast<int>(std::lround(half_width / s));
  const bool axisymmetric = p.dimension == Dimension::axisymmetric;
  const bool three_d = p.dimension == Dimension::three_d;
  const int i_lo = axisymmetric ? 0 : -half;
  const int j_lo = three_d ? -half : 0;
  const int j_hi = three_d ? half : 1;
  for (int k = 0; k < rows; ++k) {
    const double a = front + (k + 0.5) * s;
    for (int j = j_lo; j < j_hi; ++j) {
      for (int i = i_lo; i < half; ++i) {
        Vec3d x{(i + 0.5) * s, 0.0, 0.0};
        if (three_d) {
          x[1] = (j + 0.5) * s;
          x[2] = a;
        } else {
          x[1] = a;
        }
        if (keep && !keep(x)) continue;
        added.push_back(add_particle(p, body, x, velocity, s));
      }
    }
  }
  return added;
}

inline void set_scalar(ParticleSet& p, const std::string& name, std::size_t i, double value) {
  p.scalars.at(name).at(i) = value;
}

inline double lateral_of(const ParticleSet& p, const Vec3d& x) {
  return lateral_distance(p.dimension, x);
}

inline std::size_t axial_index(const ParticleSet& p) {
  return static_cast<std::size_t>(axial_axis(p.dimension));
}

}  // namespace sphield::postproc::testing
