#pragma once
// A synthetic run: 13 snapshots, 1 us apart, of a shield (bumper [0, 2 s] holed at lateral < 3 s,
// rear wall [12 s, 16 s], half width 20 s, s = 1 mm). The rear wall bulges at 250 m/s until
// 8 us (quadratic profile of radius 15 s, 2 s deep at the centre); a debris cloud of projectile
// particles flies at 4.0 .. 3.6 km/s and stops at the wall's front face (12 s); from snapshot
// `hole_from` on, the wall's particles within lateral 4 s have failed (a hole of 8 s); from
// `spall_from` on, the rear row between lateral 6 s and 9 s, cut free by failed particles on
// either side (5..6 s, 9..10 s), flies off at 300 m/s.
#include <algorithm>
#include <vector>

#include "synthetic.hpp"

namespace sphield::postproc::testing {

struct SequenceSpec {
  int snapshots = 13;
  int hole_from = 7;    // -1: never
  int spall_from = -1;  // -1: never
};

inline ParticleSet make_snapshot(Dimension d, const SequenceSpec& spec, int k) {
  constexpr double s = 1e-3;
  const double t = k * 1e-6;
  ParticleSet p = empty_set(d, s);
  p.time_s = t;
  add_plate(p, 1, 0.0, 2 * s, 20 * s, s,
            [&](const Vec3d& x) { return lateral_distance(d, x) >= 3 * s; });
  const auto wall = add_plate(p, 2, 12 * s, 4 * s, 20 * s, s);
  const std::size_t ax = static_cast<std::size_t>(axial_axis(d));
  const double depth = 250.0 * std::min(t, 8e-6);  // 2 mm at 8 us
  const double speed = t < 8e-6 ? 250.0 : 0.0;
  const double radius = 15 * s;
  for (const auto i : wall) {
    const double lat = lateral_distance(d, p.position[i]);
    const double shape = lat < radius ? 1 - lat * lat / (radius * radius) : 0.0;
    p.position[i][ax] += depth * shape;
    p.velocity[i][ax] = speed * shape;
    if (spec.hole_from >= 0 && k >= spec.hole_from && lat < 4 * s) set_scalar(p, "failed", i, 1.0);
    const bool rear_row = p.position[i][ax] - depth * shape > 15 * s;
    if (spec.spall_from >= 0 && k >= spec.spall_from && rear_row) {
      if (lat > 6 * s && lat < 9 * s) {
        p.position[i][ax] += 300.0 * (t - (spec.spall_from - 1) * 1e-6);
        p.velocity[i][ax] = 300.0;
      } else if ((lat > 5 * s && lat < 6 * s) || (lat > 9 * s && lat < 10 * s)) {
        set_scalar(p, "failed", i, 1.0);
      }
    }
  }
  // Debris: 5 particles on the axis, starting 2 s apart, 4.0 .. 3.6 km/s, lateral 0 .. 400 m/s,
  // stopping (at rest, 0.3 s apart) when they pass the wall's front face.
  for (int j = 0; j < 5; ++j) {
    const double v = 4000.0 - 100.0 * j;
    double a = (3 - 2 * j) * s + v * t;
    double va = v;
    if (a > 12 * s) {
      a = (12 + 0.3 * j) * s;
      va = 0.0;
    }
    Vec3d x{0.5 * s, 0, 0};
    x[ax] = a;
    Vec3d vel{0, 0, 0};
    vel[0] = 100.0 * j;
    vel[ax] = va;
    add_particle(p, 0, x, vel, s);
  }
  return p;
}

}  // namespace sphield::postproc::testing
