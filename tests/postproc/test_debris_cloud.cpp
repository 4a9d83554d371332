// Debris cloud: selection (beyond the bumper, not an intact layer) and exact metrics on a cloud
// with known particle velocities.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "postproc/run_analysis.hpp"
#include "synthetic.hpp"

using namespace sphield::postproc;
using namespace sphield::postproc::testing;

namespace {

constexpr double s = 1e-3;
constexpr double wall_front = 80 * s;

Vec3d at(Dimension d, double lateral, double axial_position) {
  return d == Dimension::three_d ? Vec3d{lateral, 0.5 * s, axial_position}
                                 : Vec3d{lateral, axial_position, 0.0};
}
Vec3d velocity(Dimension d, double lateral, double axial_velocity) {
  return d == Dimension::three_d ? Vec3d{lateral, 0.0, axial_velocity}
                                 : Vec3d{lateral, axial_velocity, 0.0};
}

ParticleSet intact_shield(Dimension d) {
  ParticleSet p = empty_set(d, s);
  add_plate(p, 1, 0.0, 2 * s, 20 * s, s);
  add_plate(p, 2, wall_front, 4 * s, 20 * s, s);
  return p;
}

struct Cloud {
  ParticleSet particles;
  std::vector<std::size_t> projectile;  // the 30 debris particles of the projectile
};

// The bumper holed (lateral < 3 s), a bumper lip (linked to the plate, past its rear face), two
// failed bumper particles, a projectile particle thrown back in front of the bumper, and 30
// projectile particles 2 s apart on a line, v_axial = 1000 + 100 k m/s, v_lateral = 50 (k - 15)
// m/s.
Cloud cloud(Dimension d) {
  Cloud c{empty_set(d, s), {}};
  auto& p = c.particles;
  add_plate(p, 1, 0.0, 2 * s, 20 * s, s,
            [&](const Vec3d& x) { return lateral_distance(d, x) >= 3 * s; });
  add_plate(p, 2, wall_front, 4 * s, 20 * s, s);
  add_particle(p, 1, at(d, 3.5 * s, 2.5 * s), velocity(d, 0, 50), s);  // lip
  for (const double a : {5 * s, 9 * s}) {  // failed bumper particles: debris, one fragment each
    const auto i = add_particle(p, 1, at(d, 0.5 * s, a), velocity(d, 100, 2000), s);
    set_scalar(p, "failed", i, 1.0);
  }
  add_particle(p, 0, at(d, 0.5 * s, -3 * s), velocity(d, 0, -500), s);  // thrown back
  for (int k = 0; k < 30; ++k) {
    c.projectile.push_back(add_particle(p, 0, at(d, 0.5 * s, (4 + 2 * k) * s),
                                        velocity(d, 50.0 * (k - 15), 1000.0 + 100 * k), s));
  }
  return c;
}

}  // namespace

TEST_CASE("a cloud with known velocities: leading edge, radial velocity, angle exact", "[unit]") {
  for (const auto d : {Dimension::planar, Dimension::axisymmetric, Dimension::three_d}) {
    INFO(sphield::core::to_string(d));
    const auto frame = frame_from_particles(intact_shield(d));
    const Cloud c = cloud(d);
    const auto a = analyse_snapshot(c.particles, frame, PostOptions{});
    const DebrisCloud& dc = a.debris;
    const double m = c.particles.mass[c.projectile.front()];  // all debris sits at the same r
    CHECK(dc.particles == 32);
    CHECK(dc.fragments == 32);
    CHECK(dc.mass_kg == Approx(32 * m).epsilon(1e-14));
    CHECK(dc.leading_edge_velocity_m_s == 3900.0);
    CHECK(dc.leading_edge_velocity_p95_m_s == 3800.0);
    CHECK(dc.radial_velocity_m_s == 750.0);
    CHECK(dc.half_angle_deg ==
          Approx(std::atan(750.0 / 3900.0) * 180.0 / std::numbers::pi).epsilon(1e-14));
    CHECK(dc.leading_edge_position_m == Approx(62 * s).epsilon(1e-14));
    CHECK(dc.projectile.mass_kg == Approx(30 * m).epsilon(1e-14));
    CHECK(dc.bumper.mass_kg == Approx(2 * m).epsilon(1e-14));
    CHECK(dc.other.mass_kg == 0.0);
    const double axial_momentum = m * (30 * 1000.0 + 100.0 * 435 + 2 * 2000.0);
    const std::size_t ax = static_cast<std::size_t>(axial_axis(d));
    CHECK(dc.momentum_kg_m_s[ax] == Approx(axial_momentum).epsilon(1e-13));
    CHECK(dc.projectile.axial_momentum_kg_m_s + dc.bumper.axial_momentum_kg_m_s ==
          Approx(axial_momentum).epsilon(1e-13));
    if (d == Dimension::axisymmetric) {
      CHECK(dc.momentum_kg_m_s[0] == 0.0);  // rings carry no net radial momentum
    } else {
      CHECK(dc.momentum_kg_m_s[0] == Approx(m * (50.0 * (435 - 450) + 200.0)).epsilon(1e-12));
    }
    double energy = 2 * 0.5 * m * (100.0 * 100.0 + 2000.0 * 2000.0);
    for (int k = 0; k < 30; ++k) {
      energy += 0.5 * m * (std::pow(50.0 * (k - 15), 2) + std::pow(1000.0 + 100 * k, 2));
    }
    CHECK(dc.kinetic_energy_j == Approx(energy).epsilon(1e-13));
    CHECK(dc.largest_fragment_mass_kg == Approx(m).epsilon(1e-14));
    REQUIRE(dc.mass_distribution.size() == 1);
    CHECK(dc.mass_distribution[0].fragments == 32);
    CHECK(dc.at_rear_wall.mass_kg == 0.0);
  }
}

TEST_CASE("debris reaching the rear wall is counted with its momentum and energy", "[unit]") {
  const auto d = Dimension::planar;
  const auto frame = frame_from_particles(intact_shield(d));
  Cloud c = cloud(d);
  const std::size_t last = c.projectile.back();
  const double h = c.particles.smoothing_length[last];
  c.particles.position[last][1] = wall_front - 1.5 * h;  // in flight, beyond contact
  auto a = analyse_snapshot(c.particles, frame, PostOptions{});
  CHECK(a.debris.at_rear_wall.mass_kg == 0.0);
  CHECK(a.debris.touching_rear_wall_mass_kg == 0.0);
  c.particles.position[last][1] = wall_front - 0.2 * s + 0.0;  // not yet past the face...
  a = analyse_snapshot(c.particles, frame, PostOptions{});
  CHECK(a.debris.at_rear_wall.mass_kg == 0.0);
  // ... but within its h of it, where contact holds a particle that strikes the wall: arrived
  CHECK(a.debris.touching_rear_wall_mass_kg == Approx(c.particles.mass[last]).epsilon(1e-14));
  c.particles.position[last][1] = wall_front + 0.1 * s;  // at the front face
  a = analyse_snapshot(c.particles, frame, PostOptions{});
  const double m = c.particles.mass[last];
  CHECK(a.debris.at_rear_wall.mass_kg == Approx(m).epsilon(1e-14));
  CHECK(a.debris.at_rear_wall.axial_momentum_kg_m_s == Approx(m * 3900.0).epsilon(1e-14));
  CHECK(a.debris.at_rear_wall.kinetic_energy_j ==
        Approx(0.5 * m * (700.0 * 700.0 + 3900.0 * 3900.0)).epsilon(1e-14));
}

TEST_CASE("intact layers and rear-wall material are not debris; a shattered layer is", "[unit]") {
  const auto d = Dimension::axisymmetric;
  ParticleSet p = empty_set(d, s);
  p.body_names = {"projectile", "bumper", "middle", "rear_wall"};
  add_plate(p, 1, 0.0, 2 * s, 20 * s, s);
  add_plate(p, 2, 10 * s, 2 * s, 20 * s, s);
  add_plate(p, 3, 30 * s, 4 * s, 20 * s, s);
  const auto frame = frame_from_particles(p);
  REQUIRE(frame.layers.size() == 3);
  auto a = analyse_snapshot(p, frame, PostOptions{});
  CHECK(a.debris.particles == 0);
  CHECK(a.debris.half_angle_deg == 0.0);
  // Shatter the middle layer's centre (failed), throw a rear-wall particle off: only the middle
  // layer's broken particles become debris, from "other".
  double broken_mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.body[i] == 2 && p.position[i][0] < 4 * s) {
      p.scalars["failed"][i] = 1.0;
      broken_mass += p.mass[i];
    }
    if (p.body[i] == 3 && p.position[i][0] < 1 * s && p.position[i][1] > 33 * s) {
      p.position[i][1] += 5 * s;
      p.velocity[i][1] = 100;
    }
  }
  a = analyse_snapshot(p, frame, PostOptions{});
  CHECK(a.debris.mass_kg == Approx(broken_mass).epsilon(1e-14));
  CHECK(a.debris.other.mass_kg == Approx(broken_mass).epsilon(1e-14));
  CHECK(a.rear_wall().mode == FailureMode::detached_spall);
}
