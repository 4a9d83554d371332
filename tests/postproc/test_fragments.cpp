// Fragments: connected components of unbroken particles within the link distance.
#include <algorithm>
#include <catch2/catch.hpp>

#include "postproc/fragments.hpp"
#include "postproc/particle_state.hpp"
#include "synthetic.hpp"

using namespace sphield::postproc;
using namespace sphield::postproc::testing;

namespace {

constexpr double s = 1e-3;

// Two blocks side by side, bodies 1 (x < 0) and 2 (x > 0), touching at x = 0; the column of
// particles next to the interface on body 1's side can be marked failed.
ParticleSet touching_blocks(Dimension d, bool failed_column) {
  ParticleSet p = empty_set(d, s);
  const auto a = add_plate(p, 1, 0.0, 4 * s, 6 * s, s, [](const Vec3d& x) { return x[0] < 0; },
                           {100.0, 0.0, 0.0});
  add_plate(p, 2, 0.0, 4 * s, 6 * s, s, [](const Vec3d& x) { return x[0] > 0; }, {-50.0, 0.0, 0.0});
  if (failed_column) {
    for (const auto i : a) {
      if (p.position[i][0] > -s) set_scalar(p, "failed", i, 1.0);
    }
  }
  return p;
}

}  // namespace

TEST_CASE("two touching bodies with failed particles between them are two fragments", "[unit]") {
  for (const auto d : {Dimension::planar, Dimension::three_d}) {
    const ParticleSet p = touching_blocks(d, true);
    const auto broken = broken_mask(p, 0.9);
    const auto fr = find_fragments(p, broken, {1.2, true});
    std::size_t failed = 0;
    for (const auto b : broken) failed += b ? 1 : 0;
    REQUIRE(failed > 0);
    // Every failed particle is its own fragment; the rest form exactly two.
    std::size_t multi = 0;
    for (const auto& f : fr.fragments) {
      if (f.particles > 1)
        ++multi;
      else
        CHECK(broken[f.first_particle]);
    }
    CHECK(multi == 2);
    CHECK(fr.fragments.size() == failed + 2);
    // The heavier one is body 2 (it lost no column), id 0, moving at -50 m/s exactly.
    CHECK(fr.fragments[0].body == 2);
    CHECK(fr.fragments[0].velocity_m_s[0] == Approx(-50.0).epsilon(1e-14));
    CHECK(fr.fragments[1].body == 1);
    CHECK(fr.fragments[1].velocity_m_s[0] == Approx(100.0).epsilon(1e-14));
    CHECK(fr.fragments[0].mass_by_body_kg[1] == 0.0);
  }
}

TEST_CASE("without the failed column the touching bodies weld into one fragment", "[unit]") {
  const ParticleSet p = touching_blocks(Dimension::planar, false);
  const auto broken = broken_mask(p, 0.9);
  const auto across = find_fragments(p, broken, {1.2, true});
  REQUIRE(across.fragments.size() == 1);
  const auto& f = across.fragments[0];
  CHECK(f.particles == p.size());
  // Mass by body and the majority body: equal halves -> lowest id.
  CHECK(f.mass_by_body_kg[1] == Approx(f.mass_by_body_kg[2]).epsilon(1e-14));
  CHECK(f.body == 1);
  // Centre-of-mass velocity of equal masses at +100 and -50 m/s.
  CHECK(f.velocity_m_s[0] == Approx(25.0).epsilon(1e-12));
  CHECK(f.speed_m_s == Approx(25.0).epsilon(1e-12));
  // Size: 12 columns by 4 rows of spacing s -> 12 s.
  CHECK(f.size_m == Approx(12 * s).epsilon(1e-12));
  // Linking within one body only separates them again.
  const auto same_body = find_fragments(p, broken, {1.2, false});
  CHECK(same_body.fragments.size() == 2);
}

TEST_CASE("a one-particle crack separates at the default link factor, full support bridges it",
          "[unit]") {
  ParticleSet p = empty_set(Dimension::planar, s);
  const auto all = add_plate(p, 1, 0.0, 3 * s, 5 * s, s);
  for (const auto i : all) {
    if (std::abs(p.position[i][0] - 0.5 * s) < 1e-9) set_scalar(p, "volume_damage", i, 0.95);
  }
  const auto broken = broken_mask(p, 0.9);
  const auto f12 = find_fragments(p, broken, {1.2, true});
  std::size_t multi = 0;
  for (const auto& f : f12.fragments) multi += f.particles > 1 ? 1 : 0;
  CHECK(multi == 2);
  // 2h = 2.6 s reaches across the 2 s gap.
  const auto f2 = find_fragments(p, broken, {2.0, true});
  multi = 0;
  for (const auto& f : f2.fragments) multi += f.particles > 1 ? 1 : 0;
  CHECK(multi == 1);
  // Below the threshold the damaged column is not broken: one fragment.
  const auto f12_high = find_fragments(p, broken_mask(p, 0.99), {1.2, true});
  CHECK(f12_high.fragments.size() == 1);
}

TEST_CASE("fragment size and velocity in axisymmetric runs", "[unit]") {
  ParticleSet p = empty_set(Dimension::axisymmetric, s);
  // A disk on the axis (r < 3 s, 2 rows) and a ring (6 s < r < 8 s), 4 s apart.
  add_plate(p, 0, 0.0, 2 * s, 3 * s, s, {}, {0.0, 1000.0, 0.0});
  add_plate(p, 0, 0.0, 2 * s, 8 * s, s, [](const Vec3d& x) { return x[0] > 6 * s; },
            {300.0, 500.0, 0.0});
  const auto fr = find_fragments(p, broken_mask(p, 0.9), {1.2, true});
  REQUIRE(fr.fragments.size() == 2);
  // The ring is heavier (ring masses grow with r).
  const auto& ring = fr.fragments[0];
  const auto& disk = fr.fragments[1];
  CHECK(ring.centre_m[0] > 6 * s);
  CHECK(ring.velocity_m_s[0] == Approx(300.0).epsilon(1e-14));
  CHECK(ring.size_m == Approx(2 * s).epsilon(1e-12));  // 2 x 2 cross-section
  CHECK(disk.size_m == Approx(6 * s).epsilon(1e-12));  // touches the axis: diameter 2 x 3 s
  CHECK(disk.velocity_m_s[1] == Approx(1000.0).epsilon(1e-14));
  double total = 0;
  for (const double m : p.mass) total += m;
  CHECK(ring.mass_kg + disk.mass_kg == Approx(total).epsilon(1e-14));
}

TEST_CASE("fragment ids follow decreasing mass and every particle has one", "[unit]") {
  ParticleSet p = empty_set(Dimension::planar, s);
  add_plate(p, 1, 0.0, 2 * s, 2 * s, s);     // 8 particles
  add_plate(p, 1, 10 * s, 2 * s, 4 * s, s);  // 16 particles
  add_plate(p, 1, 20 * s, 1 * s, 1 * s, s);  // 2 particles
  const auto fr = find_fragments(p, broken_mask(p, 0.9), {1.2, true});
  REQUIRE(fr.fragments.size() == 3);
  CHECK(fr.fragments[0].particles == 16);
  CHECK(fr.fragments[1].particles == 8);
  CHECK(fr.fragments[2].particles == 2);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& f = fr.fragments.at(static_cast<std::size_t>(fr.fragment_of[i]));
    CHECK(f.id == fr.fragment_of[i]);
  }
}

TEST_CASE("a composite particle broken in its hoop or out-of-plane damage only counts as broken",
          "[unit]") {
  // Axisymmetric runs write the hoop component of the composite's damage tensor as damage_z, 3-D
  // runs also damage_xz and damage_yz: each alone at 0.95 breaks the particle (threshold 0.9).
  for (const char* field : {"damage_z", "damage_xz", "damage_yz"}) {
    INFO(field);
    ParticleSet p = touching_blocks(Dimension::planar, false);
    p.scalars[field].assign(p.size(), 0.1);
    set_scalar(p, field, 3, -0.95);
    const auto damage = particle_damage(p);
    CHECK(damage[3] == Approx(0.95));
    CHECK(damage[4] == Approx(0.1));
    const auto broken = broken_mask(p, 0.9);
    CHECK(broken[3] == 1);
    CHECK(std::count(broken.begin(), broken.end(), 1) == 1);
  }
}
