// solver.heat_conduction: a factor on every material's thermal conductivity (1: the materials'
// own, 0: no conduction). Two aluminium blocks at rest at 300 K and 400 K: the initial rates
// hold nothing but the conduction heating across the interface (no motion, no pressure work),
// which is linear in the conductivity and conserves energy.
#include <catch2/catch.hpp>
#include <cmath>
#include <type_traits>
#include <vector>

#include "solver/particle_fields.hpp"
#include "solver/simulation.hpp"
#include "support.hpp"

using namespace sphield;
using core::Dimension;
using solver::ParticleFields;
using solver::Simulation;

namespace {

struct Heating {
  double into_cold = 0;  // sum of m de/dt over the cold block (W per metre of depth)
  double total = 0;      // over both blocks
  double scale = 0;      // sum of |m de/dt|
};

Heating initial_heating(double factor) {
  const double dx = 1e-3;
  const auto mats = test::write_test_materials(test::temp_dir("heat-conduction"));
  auto c = test::make_case(Dimension::planar, dx, 1e-6, {{"block", "Al6061-T6"}}, mats);
  c.solver.material_model = "auto";  // the metal_damage model, which conducts heat
  c.solver.heat_conduction = factor;
  auto ps = test::empty_set(Dimension::planar, {"block"}, dx);
  test::add_block(ps, 0, 6 * dx, -3 * dx, 3 * dx, dx, 2703, 0, {0, 0, 0},
                  [](double, double) { return true; });
  std::vector<double> temperature(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) temperature[i] = ps.position[i][1] < 0 ? 300 : 400;
  ps.scalars["temperature"] = temperature;
  const Simulation s(c, ps);
  Heating out;
  // de/dt, the field declared as "de" (solver/particle_fields.hpp).
  const std::vector<double>* de = nullptr;
  ParticleFields::for_each([&](const auto& field) {
    if constexpr (std::is_same_v<
                      std::remove_cvref_t<decltype(ParticleFields::array(s, field.member, 0))>,
                      std::vector<double>>) {
      if (field.info.name == "de") de = &ParticleFields::array(s, field.member, 0);
    }
  });
  REQUIRE(de != nullptr);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double q = s.masses()[i] * (*de)[i];
    if (s.coordinate(1)[i] < 0) out.into_cold += q;
    out.total += q;
    out.scale += std::abs(q);
  }
  return out;
}

}  // namespace

TEST_CASE("solver.heat_conduction scales the conductivity: half the factor, half the heat flux",
          "[unit][heat_conduction]") {
  const Heating full = initial_heating(1.0), half = initial_heating(0.5), off = initial_heating(0);
  REQUIRE(full.into_cold > 0);                       // heat flows from the hot block to the cold
  CHECK(std::abs(full.total) < 1e-12 * full.scale);  // and conduction conserves energy
  CHECK(half.into_cold == Approx(0.5 * full.into_cold).epsilon(1e-9));
  CHECK(off.scale == 0.0);  // no conduction, and nothing else acts on blocks at rest
}
