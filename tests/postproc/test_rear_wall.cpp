// Rear-wall verdict on synthetic walls: intact, drilled, failed-filled, spalled, bulged, and
// material behind the wall.
#include <catch2/catch.hpp>
#include <cmath>

#include "postproc/fragments.hpp"
#include "postproc/layer_integrity.hpp"
#include "postproc/particle_state.hpp"
#include "synthetic.hpp"

using namespace sphield::postproc;
using namespace sphield::postproc::testing;

namespace {

constexpr double s = 1e-3;
constexpr double rear_front = 12 * s;
constexpr double thickness = 4 * s;
constexpr double rear_face = rear_front + thickness;
constexpr double half_width = 20 * s;

// A shield: bumper (body 1, [0, 2 s]) and rear wall (body 2, [12 s, 16 s]), half width 20 s.
// keep filters the rear wall's sites.
ParticleSet shield(Dimension d, const std::function<bool(const Vec3d&)>& keep = {}) {
  ParticleSet p = empty_set(d, s);
  add_plate(p, 1, 0.0, 2 * s, half_width, s);
  add_plate(p, 2, rear_front, thickness, half_width, s, keep);
  return p;
}

ShieldFrame intact_frame(Dimension d) { return frame_from_particles(shield(d)); }

LayerIntegrity rear_wall(const ParticleSet& p, const ShieldFrame& frame,
                         const PostOptions& o = {}) {
  const auto broken = broken_mask(p, o.damage_threshold);
  const auto same_body = link_components(p, broken, {o.link_factor, false});
  const auto contact = contact_components(p, o.link_factor);
  return analyse_layer(p, frame, frame.rear_wall_index(), broken, same_body, contact, o);
}

const Dimension all_dimensions[] = {Dimension::planar, Dimension::axisymmetric, Dimension::three_d};

}  // namespace

TEST_CASE("the frame from the particles finds the layers' faces", "[unit]") {
  for (const auto d : all_dimensions) {
    const auto frame = intact_frame(d);
    REQUIRE(frame.layers.size() == 2);
    CHECK(frame.rear_wall().body == 2);
    CHECK(frame.rear_wall().name == "rear_wall");
    CHECK(frame.rear_wall().front_m == Approx(rear_front).epsilon(1e-12));
    CHECK(frame.rear_wall().rear_m == Approx(rear_face).epsilon(1e-12));
    CHECK(frame.rear_wall().reference_rear_axial_m == Approx(rear_face - 0.5 * s).epsilon(1e-12));
    CHECK(frame.bumper().rear_m == Approx(2 * s).epsilon(1e-12));
    CHECK(frame.rear_wall().half_width_m ==
          Approx(d == Dimension::three_d
                     ? half_width * std::sqrt(2.0) - 0.5 * s * std::sqrt(2.0) + 0.5 * s
                     : half_width)
              .epsilon(1e-12));
  }
}

TEST_CASE("an intact plate: none", "[unit]") {
  for (const auto d : all_dimensions) {
    INFO(sphield::core::to_string(d));
    const auto p = shield(d);
    const auto r = rear_wall(p, intact_frame(d));
    CHECK(r.mode == FailureMode::none);
    CHECK_FALSE(r.through_path);
    CHECK(r.hole_diameter_m == 0.0);
    CHECK(r.spall_mass_kg == 0.0);
    CHECK(r.max_deflection_m == 0.0);
    CHECK(r.failed_fraction == 0.0);
    CHECK(r.intact_mass_kg == Approx(r.mass_kg).epsilon(1e-14));
  }
}

TEST_CASE("a drilled hole: perforation, diameter within one spacing", "[unit]") {
  for (const auto d : all_dimensions) {
    for (const double diameter : {8 * s, 7.4 * s, 12 * s}) {
      INFO(sphield::core::to_string(d) << " D = " << diameter / s << " s");
      const auto p =
          shield(d, [&](const Vec3d& x) { return lateral_distance(d, x) >= 0.5 * diameter; });
      const auto r = rear_wall(p, intact_frame(d));
      CHECK(r.mode == FailureMode::perforation);
      CHECK(r.through_path);
      CHECK(std::abs(r.hole_diameter_m - diameter) < s);
      // Lattice-aligned holes in 2-D measure exactly.
      if (d != Dimension::three_d && std::abs(diameter / s - std::round(diameter / s)) < 1e-9) {
        CHECK(r.hole_diameter_m == Approx(diameter).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("a hole filled with failed particles: perforation, its diameter", "[unit]") {
  for (const auto d : all_dimensions) {
    INFO(sphield::core::to_string(d));
    const double diameter = 6 * s;
    auto p = shield(d);
    std::size_t failed = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.body[i] == 2 && lateral_distance(d, p.position[i]) < 0.5 * diameter) {
        set_scalar(p, "failed", i, 1.0);
        ++failed;
      }
    }
    const auto r = rear_wall(p, intact_frame(d));
    CHECK(r.mode == FailureMode::perforation);
    CHECK(std::abs(r.hole_diameter_m - diameter) < s);
    if (d != Dimension::three_d) CHECK(r.hole_diameter_m == Approx(diameter).epsilon(1e-12));
    CHECK(r.failed_fraction > 0.0);
    CHECK(r.failed_flag_fraction == Approx(r.failed_fraction).epsilon(1e-14));
  }
}

TEST_CASE("failure that does not go through the thickness is not perforation", "[unit]") {
  for (const auto d : all_dimensions) {
    INFO(sphield::core::to_string(d));
    auto p = shield(d);
    // Three of the four rows fail over the central 10 s: a deep crater of broken material.
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.body[i] == 2 && lateral_distance(d, p.position[i]) < 5 * s &&
          p.position[i][axial_index(p)] < rear_front + 3 * s) {
        set_scalar(p, "shear_damage", i, 0.97);
      }
    }
    const auto r = rear_wall(p, intact_frame(d));
    CHECK(r.mode == FailureMode::none);
    CHECK_FALSE(r.through_path);
    CHECK(r.failed_fraction > 0.0);
    CHECK(r.failed_flag_fraction == 0.0);
    // Damaged (alpha 0.97) without the failed flag: all of the broken mass is damaged-not-failed.
    CHECK(r.damaged_not_failed_fraction == Approx(r.failed_fraction).epsilon(1e-12));
    // ... but the fourth row failing too opens the path.
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.body[i] == 2 && lateral_distance(d, p.position[i]) < 5 * s)
        set_scalar(p, "failed", i, 1.0);
    }
    CHECK(rear_wall(p, intact_frame(d)).mode == FailureMode::perforation);
  }
}

TEST_CASE("a detached spall disk moving off the rear face: detached_spall, its mass exact",
          "[unit]") {
  for (const auto d : {Dimension::planar, Dimension::axisymmetric, Dimension::three_d}) {
    INFO(sphield::core::to_string(d));
    const auto frame = intact_frame(d);
    const std::size_t ax = static_cast<std::size_t>(axial_axis(d));
    auto in_disk = [&](const Vec3d& x) {
      return lateral_distance(d, x) < 5 * s && x[ax] > rear_front + 2 * s;
    };
    for (const double speed : {200.0, 5.0}) {
      auto p = shield(d);
      double expected = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.body[i] != 2 || !in_disk(p.position[i])) continue;
        p.position[i][ax] += 3 * s;  // the rear two rows, moved 3 s off the rear face
        p.velocity[i][ax] = speed;
        expected += p.mass[i];
      }
      REQUIRE(expected > 0);
      const auto r = rear_wall(p, frame);
      if (speed > PostOptions{}.velocity_threshold_m_s) {
        CHECK(r.mode == FailureMode::detached_spall);
        CHECK(r.spall_fragments == 1);
        CHECK(std::abs(r.spall_mass_kg - expected) <= 1e-12 * expected);
      } else {
        CHECK(r.mode == FailureMode::none);  // slower than the threshold: not leaving
        CHECK(r.spall_mass_kg == 0.0);
      }
      CHECK_FALSE(r.through_path);
      CHECK(r.material_behind_mass_kg == 0.0);
      CHECK(r.max_deflection_m == 0.0);  // the intact part did not move
    }
  }
}

TEST_CASE("rear-wall fragments that have not left are not spall; a plug is perforation", "[unit]") {
  for (const auto d : {Dimension::planar, Dimension::axisymmetric, Dimension::three_d}) {
    INFO(sphield::core::to_string(d));
    const auto frame = intact_frame(d);
    const std::size_t ax = static_cast<std::size_t>(axial_axis(d));
    // (a) The rear two rows of the central disk cut out by failed particles (a failed row in
    // front of it, a failed ring two spacings wide around it, so
    // that no diagonal link crosses it on a cubic lattice), moving at 300 m/s but still in place:
    // its centre has not passed the rear face.
    auto p = shield(d);
    std::vector<std::size_t> disk;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.body[i] != 2) continue;
      const double lat = lateral_distance(d, p.position[i]);
      const double a = p.position[i][ax];
      if (lat < 5 * s && std::abs(a - (rear_front + 1.5 * s)) < 1e-9)
        set_scalar(p, "failed", i, 1.0);
      if (lat >= 5 * s && lat < 7 * s && a > rear_front + 1 * s) set_scalar(p, "failed", i, 1.0);
      if (lat < 5 * s && a > rear_front + 2 * s) {
        p.velocity[i][ax] = 300.0;
        disk.push_back(i);
      }
    }
    auto r = rear_wall(p, frame);
    CHECK(r.mode == FailureMode::none);
    CHECK(r.spall_mass_kg == 0.0);
    // (b) The same disk 1.5 s further back: its centre is past the rear face, but it still
    // touches the broken ring, which touches the wall: not yet detached.
    for (const auto i : disk) p.position[i][ax] += 1.5 * s;
    r = rear_wall(p, frame);
    CHECK(r.mode == FailureMode::none);
    // (b') 3 s back it has flown clear of the broken particles: detached spall.
    double expected = 0;
    for (const auto i : disk) {
      p.position[i][ax] += 1.5 * s;
      expected += p.mass[i];
    }
    r = rear_wall(p, frame);
    CHECK(r.mode == FailureMode::detached_spall);
    CHECK(std::abs(r.spall_mass_kg - expected) <= 1e-12 * expected);
    // (c) Failed particles on the rear face of a wall bulging at 300 m/s sit past the original
    // rear face and move fast, but touch the intact wall: not spall.
    auto q = shield(d);
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (q.body[i] != 2) continue;
      const double lat = lateral_distance(d, q.position[i]);
      if (lat >= 12 * s) continue;
      q.position[i][ax] += 2 * s * (1 - lat * lat / (144 * s * s));
      q.velocity[i][ax] = 300.0;
      if (lat < 5 * s && q.position[i][ax] > rear_front + 5 * s) set_scalar(q, "failed", i, 1.0);
    }
    r = rear_wall(q, frame);
    CHECK(r.mode == FailureMode::none);
    CHECK(r.max_deflection_m > 0.0);
    // (d) A plug: the central column sheared off along a failed ring through the thickness and
    // pushed 6 s back, clear of the wall (thicker than 4 s).
    auto g = shield(d);
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (g.body[i] != 2) continue;
      const double lat = lateral_distance(d, g.position[i]);
      if (lat < 5 * s && lat > 3 * s) set_scalar(g, "failed", i, 1.0);
      if (lat < 3 * s) {
        g.position[i][ax] += 6 * s;
        g.velocity[i][ax] = 300.0;
      }
    }
    r = rear_wall(g, frame);
    CHECK(r.mode == FailureMode::perforation);
    CHECK(r.through_path);
    CHECK(r.spall_mass_kg > 0.0);      // the plug is also a fragment that left the rear face
    CHECK(r.hole_diameter_m > 5 * s);  // the hole is the ring's outer edge: 10 s
    CHECK(r.hole_diameter_m < 11 * s);
  }
}

TEST_CASE("a bulged wall: its deflection, and debris in its crater does not count", "[unit]") {
  for (const auto d : all_dimensions) {
    INFO(sphield::core::to_string(d));
    const auto frame = intact_frame(d);
    const std::size_t ax = static_cast<std::size_t>(axial_axis(d));
    const double bulge = 6 * s;  // more than the thickness: the crater floor is past the rear face
    const double radius = 18 * s;
    auto shift = [&](double lat) {
      return lat < radius ? bulge * (1 - lat * lat / (radius * radius)) : 0.0;
    };
    auto p = shield(d);
    double expected = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.body[i] != 2) continue;
      const double dz = shift(lateral_distance(d, p.position[i]));
      p.position[i][ax] += dz;
      p.velocity[i][ax] = 50.0;
      if (std::abs(p.position[i][ax] - dz - (rear_face - 0.5 * s)) < 1e-9) {
        expected = std::max(expected, dz);
      }
    }
    // Projectile debris resting in the crater, more than h past the original rear face.
    for (const double x : {0.5 * s, 1.5 * s}) {
      Vec3d pos{x, 0, 0};
      pos[ax] = rear_face + 1.35 * s;
      add_particle(
          p, 0, pos,
          Vec3d{0, d == Dimension::three_d ? 0.0 : 100.0, d == Dimension::three_d ? 100.0 : 0.0},
          s);
    }
    const auto r = rear_wall(p, frame);
    CHECK(r.max_deflection_m == Approx(expected).epsilon(1e-12));
    CHECK(r.mode == FailureMode::none);
    CHECK(r.material_behind_mass_kg == 0.0);
  }
}

TEST_CASE("material behind an intact-looking wall: perforation", "[unit]") {
  for (const auto d : all_dimensions) {
    INFO(sphield::core::to_string(d));
    const auto frame = intact_frame(d);
    const std::size_t ax = static_cast<std::size_t>(axial_axis(d));
    auto p = shield(d);
    Vec3d pos{0.5 * s, 0, 0};
    pos[ax] = rear_face + 3 * s;
    Vec3d v{0, 0, 0};
    v[ax] = 800.0;
    const auto i = add_particle(p, 0, pos, v, s);
    auto r = rear_wall(p, frame);
    CHECK(r.mode == FailureMode::perforation);
    CHECK_FALSE(r.through_path);
    CHECK(r.material_behind_mass_kg == Approx(p.mass[i]).epsilon(1e-14));
    // Within one h of the rear face, or moving back towards the wall: not (yet) behind.
    p.position[i][ax] = rear_face + 1.2 * s;
    CHECK(rear_wall(p, frame).mode == FailureMode::none);
    p.position[i][ax] = rear_face + 3 * s;
    p.velocity[i][ax] = -10.0;
    CHECK(rear_wall(p, frame).mode == FailureMode::none);
  }
}

TEST_CASE("a 3-D disk wall: its edge is no hole, with or without symmetry planes", "[unit]") {
  // A 3-D layer is a disk; the occupancy grid is a box around it. Before the fix the box's
  // corners beyond the disk were open from front to rear, and every 3-D run (full, half or
  // quarter model) had its rear wall "perforated" from t = 0.
  const Dimension d = Dimension::three_d;
  const double radius = half_width;
  struct Model {
    const char* name;
    bool x_plane, y_plane;
  };
  for (const Model m :
       {Model{"full", false, false}, Model{"half", true, false}, Model{"quarter", true, true}}) {
    INFO(m.name);
    auto in_model = [&](const Vec3d& x) {
      return (!m.x_plane || x[0] > 0) && (!m.y_plane || x[1] > 0);
    };
    auto disk = [&](const std::function<bool(const Vec3d&)>& extra) {
      ParticleSet p = empty_set(d, s);
      auto keep = [&](const Vec3d& x) {
        return in_model(x) && lateral_distance(d, x) < radius && (!extra || extra(x));
      };
      add_plate(p, 1, 0.0, 2 * s, half_width, s, keep);
      add_plate(p, 2, rear_front, thickness, half_width, s, keep);
      return p;
    };
    const auto intact = disk({});
    const auto frame = frame_from_particles(intact);
    {
      const auto r = rear_wall(intact, frame);
      CHECK_FALSE(r.through_path);
      CHECK(r.mode == FailureMode::none);
      CHECK(r.hole_diameter_m == 0.0);
    }
    {
      // A bumper particle that flew past the disk's edge, in the box's corner behind the wall:
      // not material behind the wall.
      auto p = intact;
      const double corner = 0.9 * radius;  // lateral distance 1.27 radius: beyond the edge
      add_particle(p, 1, Vec3d{corner, corner, rear_face + 5 * s}, Vec3d{0, 0, 3000}, s);
      const auto r = rear_wall(p, frame);
      CHECK(r.material_behind_mass_kg == 0.0);
      CHECK(r.mode == FailureMode::none);
    }
    {
      // The same particle behind the wall's centre is material behind it.
      auto p = intact;
      add_particle(p, 1, Vec3d{2.5 * s, 2.5 * s, rear_face + 5 * s}, Vec3d{0, 0, 3000}, s);
      const auto r = rear_wall(p, frame);
      CHECK(r.material_behind_mass_kg > 0.0);
      CHECK(r.mode == FailureMode::perforation);
    }
    {
      // The rim pulled in by 0.8 s (a bulge draws the edge inwards): still no hole.
      auto p = intact;
      const double scale = (radius - 0.8 * s) / radius;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.body[i] != 2) continue;
        p.position[i][0] *= scale;
        p.position[i][1] *= scale;
      }
      const auto r = rear_wall(p, frame);
      CHECK_FALSE(r.through_path);
      CHECK(r.mode == FailureMode::none);
    }
    {
      // A central hole of diameter 10 s: perforation, and its diameter.
      const auto p = disk(
          [&](const Vec3d& x) { return x[2] < rear_front || lateral_distance(d, x) >= 5 * s; });
      const auto r = rear_wall(p, frame);
      CHECK(r.through_path);
      CHECK(r.mode == FailureMode::perforation);
      CHECK(r.hole_diameter_m == Approx(10 * s).epsilon(0.15));
    }
    {
      // The hole and a one-spacing slot from it to 2 s inside the edge (a crack that stops at
      // the rim band): still a perforation; the slot does not make the hole "the edge".
      const auto p = disk([&](const Vec3d& x) {
        if (x[2] < rear_front) return true;
        const bool hole = lateral_distance(d, x) < 5 * s;
        const bool slot = x[0] > 0 && x[0] < radius - 2 * s && std::abs(x[1] - 0.5 * s) < 0.6 * s;
        return !hole && !slot;
      });
      const auto r = rear_wall(p, frame);
      CHECK(r.through_path);
      CHECK(r.mode == FailureMode::perforation);
    }
  }
}
