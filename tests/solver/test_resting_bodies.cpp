// solver.skip_resting_bodies (solver/simulation_resting.cpp): a shield layer at rest is left out
// of the pair passes until the debris comes within list reach, and the run is the same bit for
// bit as one that computes every body at every step.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "geometry/layout.hpp"
#include "solver/simulation.hpp"
#include "support.hpp"

using namespace sphield;
using core::Dimension;
using solver::Simulation;

namespace {

void run_to(Simulation& sim, double t_end) {
  while (sim.time() < t_end * (1 - 1e-12)) {
    sim.step(t_end - sim.time());
    if (const auto bad = sim.health()) FAIL(*bad);
  }
}

// A Whipple shield in miniature with the library's Al 6061-T6 (full metal model, heat
// conduction, shock heating and molten spall as by default): a 3 mm sphere at 6 km/s, a 1 mm
// bumper, a 3 mm gap, then a rear wall of two 1 mm layers in contact (the second rests behind
// the first and must wake with it). The debris reaches the wall at about 0.6 us.
core::Case shield(Dimension dim, double spacing) {
  const auto mats = test::write_test_materials(test::temp_dir("resting"));
  core::Case c;
  c.name = "resting-bodies";
  c.dimension = dim;
  c.spacing_m = spacing;
  c.end_time_s = 1.4e-6;
  c.lattice = dim == Dimension::three_d ? core::Lattice::cubic : core::Lattice::square;
  c.symmetry = dim == Dimension::three_d ? core::Symmetry::quarter : core::Symmetry::none;
  c.materials_dir = mats;
  c.projectile.material = "Al6061-T6";
  c.projectile.shape = core::ProjectileShape::sphere;
  c.projectile.diameter_m = 3e-3;
  c.projectile.velocity_m_s = 6000.0;
  c.projectile.standoff_m = 0.5 * spacing;
  const auto layer = [&](const char* name, double thickness, double gap) {
    core::Layer l;
    l.name = name;
    l.material = "Al6061-T6";
    l.thickness_m = thickness;
    l.width_m = 10e-3;
    l.gap_m = gap;
    l.front_m = c.layers.empty() ? 0.0 : c.layers.back().rear_m() + gap;
    c.layers.push_back(l);
  };
  layer("bumper", 1e-3, 0.0);
  layer("wall_front", 1e-3, 3e-3);
  layer("wall_back", 1e-3, 0.0);
  c.output.snapshot_every_s = c.end_time_s;
  return c;
}

struct Outcome {
  core::ParticleSet snapshot;
  std::uint64_t steps = 0, resting_steps = 0;
  std::size_t resting_at = 0;  // resting particles at the start (the rear wall's layers)
  std::size_t resting_end = 0;
  std::uint64_t missed = 0;
};

Outcome run(const core::Case& c, const core::ParticleSet& layout) {
  Simulation sim(c, layout);
  sim.verify_neighbour_lists(true);
  Outcome o;
  o.resting_at = sim.resting_particles();
  run_to(sim, c.end_time_s);
  o.snapshot = sim.snapshot();
  o.steps = sim.steps();
  o.resting_steps = sim.resting_particle_steps();
  o.resting_end = sim.resting_particles();
  o.missed = sim.neighbour_pairs_missed();
  return o;
}

/// Every dataset of two snapshots equal, double for double.
void require_same(const core::ParticleSet& a, const core::ParticleSet& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.position == b.position);
  REQUIRE(a.velocity == b.velocity);
  REQUIRE(a.density == b.density);
  REQUIRE(a.pressure == b.pressure);
  REQUIRE(a.smoothing_length == b.smoothing_length);
  REQUIRE(a.scalars.size() == b.scalars.size());
  for (const auto& [name, values] : a.scalars) {
    INFO("dataset " << name);
    REQUIRE(b.scalars.count(name) == 1);
    REQUIRE(values == b.scalars.at(name));
  }
}

}  // namespace

TEST_CASE(
    "resting bodies: the rear wall skips the pair passes until the debris comes, and the "
    "run is the same bit for bit",
    "[verification][resting]") {
  struct Variant {
    Dimension dim;
    double spacing;
    bool corrected;  // gradient and force correction, artificial stress
  };
  for (const Variant v :
       {Variant{Dimension::axisymmetric, 0.25e-3, false},
        Variant{Dimension::axisymmetric, 0.25e-3, true}, Variant{Dimension::planar, 0.25e-3, false},
        Variant{Dimension::three_d, 0.5e-3, false}}) {
    auto c = shield(v.dim, v.spacing);
    if (v.corrected) {
      c.solver.gradient_correction = true;
      c.solver.force_correction = true;
      c.solver.artificial_stress = true;
    }
    const auto layout = geometry::generate_layout(c);
    std::size_t wall = 0;  // particles of the two rear-wall layers (bodies 2 and 3)
    for (const auto b : layout.body) wall += b >= 2 ? 1 : 0;
    auto off = c;
    off.solver.skip_resting_bodies = false;
    const Outcome with = run(c, layout);
    const Outcome without = run(off, layout);
    INFO(core::to_string(v.dim) << (v.corrected ? ", corrected" : "") << ": " << with.steps
                                << " steps, " << layout.size() << " particles, " << wall
                                << " in the wall, resting particle-steps " << with.resting_steps);
    // Both wall layers rest from the start (the bumper is touched at once); they wake when
    // the debris comes, before the end; nothing rests without the key.
    CHECK(with.resting_at == wall);
    CHECK(with.resting_steps > 0);
    CHECK(with.resting_end == 0);
    CHECK(without.resting_steps == 0);
    CHECK(with.missed == 0);
    REQUIRE(with.steps == without.steps);
    require_same(with.snapshot, without.snapshot);
  }
}

TEST_CASE("resting bodies: a restart while the wall rests equals the uninterrupted run",
          "[verification][resting]") {
  const auto c = shield(Dimension::axisymmetric, 0.25e-3);
  const auto layout = geometry::generate_layout(c);
  const auto dir = test::temp_dir("resting-restart");
  Simulation a(c, layout);
  run_to(a, 0.3e-6);
  REQUIRE(a.resting_particles() > 0);  // the debris is still in the gap
  a.write_checkpoint(dir / "checkpoint.h5");
  a.request_resort();
  run_to(a, c.end_time_s);
  Simulation b = Simulation::from_checkpoint(c, dir / "checkpoint.h5");
  run_to(b, c.end_time_s);
  CHECK(b.resting_particle_steps() > 0);
  REQUIRE(a.steps() == b.steps());
  require_same(a.snapshot(), b.snapshot());
}

TEST_CASE("resting bodies: a layer not exactly at rest is computed from the start",
          "[unit][resting]") {
  // The rest test asks for every particle of a body to be at rest in the same state: one
  // moving particle, or one warmer than the others, keeps its whole layer in the passes, and
  // the layer in contact with it too (a resting body that lists a particle of a body not at
  // rest wakes).
  const auto c = shield(Dimension::axisymmetric, 0.5e-3);
  const auto layout = geometry::generate_layout(c);
  std::size_t wall = 0, last_back = 0;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    wall += layout.body[i] >= 2 ? 1 : 0;
    if (layout.body[i] == 3) last_back = i;  // a particle of the last layer
  }
  REQUIRE(wall > 0);
  CHECK(Simulation(c, layout).resting_particles() == wall);
  auto moving = layout;
  moving.velocity[last_back][1] = 1e-3;  // 1 mm/s
  CHECK(Simulation(c, moving).resting_particles() == 0);
  auto warm = layout;
  warm.scalars["temperature"].assign(layout.size(), c.solver.initial_temperature_k);
  warm.scalars["temperature"][last_back] += 1.0;
  CHECK(Simulation(c, warm).resting_particles() == 0);
  auto off = c;
  off.solver.skip_resting_bodies = false;
  CHECK(Simulation(off, layout).resting_particles() == 0);
}
