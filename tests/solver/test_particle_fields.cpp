// The particle fields' declaration (solver/particle_fields.hpp) and the operations that iterate
// it: every declared field is re-sorted, ghosted, checkpointed and written to snapshots as its
// entry says. Each test fills every field of a small run with values that tell particles,
// components and fields apart, applies the operation, and checks each field against what its
// declaration asks for, so a field the operations handle otherwise (or a new kind of entry they
// do not handle) fails here.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "core/particle_set.hpp"
#include "solver/detail/checkpoint_io.hpp"
#include "solver/particle_fields.hpp"
#include "solver/simulation.hpp"
#include "support.hpp"

using namespace sphield;
using core::Dimension;
using solver::FieldRole;
using solver::GhostCopy;
using solver::GhostTransform;
using solver::Mat3;
using solver::MaterialPoint;
using solver::ParticleFields;
using solver::Simulation;

namespace {

template <class Member>
using element_t = typename std::remove_extent_t<solver::detail::member_t<Member>>::value_type;

/// A value that differs for every (field, component, particle) and is exact in every type.
template <class T>
T tag(std::size_t field, std::size_t component, std::size_t i) {
  const double v = 1e4 * static_cast<double>(field + 1) + 1e3 * static_cast<double>(component) +
                   static_cast<double>(i) + 0.25;
  if constexpr (std::is_same_v<T, double>) {
    return v;
  } else if constexpr (std::is_same_v<T, std::int32_t>) {
    return static_cast<std::int32_t>(v);
  } else if constexpr (std::is_same_v<T, std::uint8_t>) {
    return static_cast<std::uint8_t>((field + component + i) % 251);
  } else if constexpr (std::is_same_v<T, Mat3>) {
    Mat3 m;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m(a, b) = v + 0.5 * (3 * a + b);
    return m;
  } else {
    MaterialPoint p;
    p.deviatoric_stress = tag<Mat3>(field, component, i);
    p.pressure = v;
    p.temperature = v + 1;
    p.volume_damage = 1 / v;
    p.damage_yz = 2 / v;
    p.failed = i % 2 == 1;
    return p;
  }
}

template <class T>
bool same(const T& a, const T& b) {
  if constexpr (std::is_same_v<T, MaterialPoint>) {
    double pa[solver::detail::material_point_doubles], pb[solver::detail::material_point_doubles];
    solver::detail::pack(a, pa);
    solver::detail::pack(b, pb);
    return std::equal(std::begin(pa), std::end(pa), std::begin(pb));
  } else {
    return a == b;
  }
}

/// Calls f(field, index) for each declared field that is in use in s (optional fields: only
/// where the run allocated them).
template <class F>
void each_field_in_use(const Simulation& s, F&& f) {
  std::size_t index = 0;
  ParticleFields::for_each([&](const auto& field) {
    const bool used = !ParticleFields::array(s, field.member, 0).empty();
    if (used) f(field, index);
    ++index;
  });
}

/// The array of the one-component double field of this name.
const std::vector<double>& scalar_field(const Simulation& s, std::string_view name) {
  const std::vector<double>* out = nullptr;
  ParticleFields::for_each([&](const auto& field) {
    using T = element_t<decltype(field.member)>;
    constexpr std::size_t c = ParticleFields::components<decltype(field.member)>;
    if constexpr (std::is_same_v<T, double> && c == 1) {
      if (field.info.name == name) out = &ParticleFields::array(s, field.member, 0);
    }
  });
  REQUIRE(out != nullptr);
  return *out;
}

/// Overwrites entries [0, count) of every field in use with tag values.
void tag_fields(Simulation& s, std::size_t count) {
  each_field_in_use(s, [&](const auto& field, std::size_t index) {
    using T = element_t<decltype(field.member)>;
    for (std::size_t k = 0; k < ParticleFields::components<decltype(field.member)>; ++k) {
      auto& values = ParticleFields::array(s, field.member, k);
      REQUIRE(values.size() >= count);
      for (std::size_t i = 0; i < count; ++i) values[i] = tag<T>(index, k, i);
    }
  });
}

// A planar block of two bodies with every optional field in use: hourglass control (X0, F),
// the force correction (C), a clamp (fixed).
Simulation planar_run(const std::filesystem::path& dir) {
  const double dx = 1e-3;
  const auto mats = test::write_test_materials(dir);
  auto c = test::make_case(Dimension::planar, dx, 1e-6,
                           {{"upper", "Al6061-T6"}, {"lower", "Al6061-T6"}}, mats);
  c.solver.gradient_correction = true;
  c.solver.force_correction = true;
  c.solver.hourglass_stiffness = 1.0;
  auto ps = test::empty_set(Dimension::planar, {"upper", "lower"}, dx);
  auto all = [](double, double) { return true; };
  test::add_block(ps, 0, 8 * dx, 0, 4 * dx, dx, 2703, 0, {0, -100, 0}, all);
  test::add_block(ps, 0, 8 * dx, -4 * dx, 0, dx, 2703, 1, {0, 0, 0}, all);
  Simulation s(c, ps);
  s.fix_particles({0, 1, 2});
  return s;
}

}  // namespace

TEST_CASE("every state field is re-sorted with its particle, per-step fields are not",
          "[unit][particle_fields]") {
  Simulation s = planar_run(test::temp_dir("fields-permute"));
  const std::size_t n = s.size();
  tag_fields(s, n);
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), std::mt19937(7));
  ParticleFields::permute(s, order);
  std::size_t checked = 0;
  each_field_in_use(s, [&](const auto& field, std::size_t index) {
    using T = element_t<decltype(field.member)>;
    INFO("field " << field.info.name);
    const bool moves = field.info.role == FieldRole::state;
    for (std::size_t k = 0; k < ParticleFields::components<decltype(field.member)>; ++k) {
      const auto& values = ParticleFields::array(s, field.member, k);
      for (std::size_t i = 0; i < n; ++i) {
        REQUIRE(same(values[i], tag<T>(index, k, moves ? order[i] : i)));
      }
    }
    ++checked;
  });
  CHECK(checked == std::tuple_size_v<decltype(ParticleFields::all)>);  // all in use here
}

TEST_CASE("ghosts take their sources' ghosted fields, transformed as declared",
          "[unit][particle_fields]") {
  // A 3-D quarter model (mirror images across x = 0, y = 0 and both) with the force correction
  // (the matrix C), and a periodic planar strip (shifted images).
  const auto dir = test::temp_dir("fields-ghosts");
  const auto mats = test::write_test_materials(dir);
  const double dx = 1e-3;
  auto quarter = test::make_case(Dimension::three_d, dx, 1e-6, {{"plate", "Al6061-T6"}}, mats);
  quarter.symmetry = core::Symmetry::quarter;
  quarter.solver.gradient_correction = true;
  quarter.solver.force_correction = true;
  auto cube = test::empty_set(Dimension::three_d, {"plate"}, dx);
  for (double z = 0.5 * dx; z < 3 * dx; z += dx) {
    auto before = cube.size();
    test::add_block(cube, 0, 4 * dx, 0, 4 * dx, dx, 2703, 0, {0, 0, 0},
                    [](double, double) { return true; });
    for (auto i = before; i < cube.size(); ++i) {
      cube.position[i][2] = z;
      cube.mass[i] *= dx;
    }
  }
  auto strip = test::make_case(Dimension::planar, dx, 1e-6, {{"gas", "gas"}}, mats);
  auto gas = test::empty_set(Dimension::planar, {"gas"}, dx);
  test::add_block(gas, 0, 6 * dx, 0, 3 * dx, dx, 1, 0, {0, 0, 0},
                  [](double, double) { return true; });

  for (const bool periodic : {false, true}) {
    Simulation s = periodic ? Simulation(strip, gas) : Simulation(quarter, cube);
    if (periodic) s.set_periodic_x(0, 6 * dx);
    INFO((periodic ? "periodic strip" : "quarter model"));
    const std::size_t n = s.size(), ghosts = s.ghosts().size();
    REQUIRE(ghosts > 0);
    tag_fields(s, n);
    ParticleFields::make_ghost_arrays(s);
    ParticleFields::copy_to_ghosts(s, GhostCopy::kinematics);
    ParticleFields::copy_to_ghosts(s, GhostCopy::stress);
    each_field_in_use(s, [&](const auto& field, std::size_t index) {
      using T = element_t<decltype(field.member)>;
      constexpr std::size_t c = ParticleFields::components<decltype(field.member)>;
      INFO("field " << field.info.name);
      const bool ghosted = field.info.ghost != GhostCopy::none;
      for (std::size_t k = 0; k < c; ++k) {
        REQUIRE(ParticleFields::array(s, field.member, k).size() == (ghosted ? n + ghosts : n));
      }
      if (!ghosted) return;
      for (std::size_t g = 0; g < ghosts; ++g) {
        const auto src = s.ghosts().source(g);
        const auto map = s.ghosts().map(g);
        const double sign[3] = {map.sign_x, map.sign_y, 1.0};
        for (std::size_t k = 0; k < c; ++k) {
          const T& got = ParticleFields::array(s, field.member, k)[n + g];
          T want = tag<T>(index, k, src);
          if constexpr (std::is_same_v<T, double>) {
            switch (field.info.transform) {
              case GhostTransform::position:
                want = sign[k] * want + (k == 0 ? map.shift_x : 0.0);
                break;
              case GhostTransform::vector:
                want = sign[k] * want;
                break;
              case GhostTransform::symmetric_tensor: {
                const double shear[3] = {sign[0] * sign[1], sign[0], sign[1]};  // xy xz yz
                want = k < 3 ? want : shear[k - 3] * want;
                break;
              }
              default:
                break;
            }
          }
          if constexpr (std::is_same_v<T, Mat3>) {
            if (field.info.transform == GhostTransform::matrix) {
              for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) want(a, b) *= sign[a] * sign[b];
            }
          }
          REQUIRE(same(got, want));
        }
      }
    });
  }
}

TEST_CASE("a checkpoint restores every state field bit for bit", "[unit][particle_fields]") {
  const auto dir = test::temp_dir("fields-checkpoint");
  Simulation a = planar_run(dir);
  for (int k = 0; k < 3; ++k) a.step();
  a.write_checkpoint(dir / "checkpoint.h5");
  const Simulation b = Simulation::from_checkpoint(a.case_definition(), dir / "checkpoint.h5");
  REQUIRE(b.size() == a.size());
  std::size_t compared = 0;
  each_field_in_use(a, [&](const auto& field, std::size_t) {
    if (field.info.role != FieldRole::state) return;
    if (field.info.presence == solver::FieldPresence::clamp) return;  // set by the test, not a run
    INFO("field " << field.info.name);
    for (std::size_t k = 0; k < ParticleFields::components<decltype(field.member)>; ++k) {
      const auto& want = ParticleFields::array(a, field.member, k);
      const auto& got = ParticleFields::array(b, field.member, k);
      REQUIRE(got.size() >= a.size());
      for (std::size_t i = 0; i < a.size(); ++i) REQUIRE(same(got[i], want[i]));
    }
    ++compared;
  });
  CHECK(compared >= 20);

  // A checkpoint written before rho_init was kept restarts with rho_init = rho.
  auto data = solver::detail::read_checkpoint_file(dir / "checkpoint.h5");
  REQUIRE(data.doubles.erase("p_rho_init") == 1);
  solver::detail::write_checkpoint_file(dir / "older.h5", data);
  const Simulation c = Simulation::from_checkpoint(a.case_definition(), dir / "older.h5");
  const auto& rho_init = scalar_field(c, "rho_init");
  for (std::size_t i = 0; i < c.size(); ++i) REQUIRE(rho_init[i] == data.doubles.at("p_rho")[i]);

  // One written before the viscosity's heating rate was kept restarts with that rate zero.
  REQUIRE(data.doubles.erase("p_de_visc") == 1);
  REQUIRE(std::any_of(data.doubles.at("p_de").begin(), data.doubles.at("p_de").end(),
                      [](double x) { return x != 0.0; }));
  solver::detail::write_checkpoint_file(dir / "older-visc.h5", data);
  const Simulation d = Simulation::from_checkpoint(a.case_definition(), dir / "older-visc.h5");
  const auto& visc_heat = scalar_field(d, "de_visc");
  REQUIRE(visc_heat.size() >= d.size());
  for (std::size_t i = 0; i < d.size(); ++i) REQUIRE(visc_heat[i] == 0.0);

  // A checkpoint without a field the case needs is refused, naming the dataset.
  REQUIRE(data.doubles.erase("deformation_gradient") == 1);
  solver::detail::write_checkpoint_file(dir / "no-hourglass.h5", data);
  CHECK_THROWS_WITH(
      Simulation::from_checkpoint(a.case_definition(), dir / "no-hourglass.h5"),
      Catch::Contains("d_deformation_gradient") && Catch::Contains("solver.hourglass_stiffness"));
}

TEST_CASE("snapshots carry every field with a snapshot dataset, in the layout's order",
          "[unit][particle_fields]") {
  Simulation s = planar_run(test::temp_dir("fields-snapshot"));
  for (int k = 0; k < 2; ++k) s.step();
  const auto snap = s.snapshot();
  const std::size_t n = s.size();
  REQUIRE(snap.size() == n);
  snap.check_consistent();
  const auto& id = s.ids();
  std::size_t written = 0;
  ParticleFields::for_each([&](const auto& field) {
    using T = element_t<decltype(field.member)>;
    constexpr std::size_t c = ParticleFields::components<decltype(field.member)>;
    if (field.info.snapshot.empty()) return;
    INFO("field " << field.info.name << " as " << field.info.snapshot);
    const std::string name(field.info.snapshot);
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(id[i]);
      if constexpr (std::is_same_v<T, double> && c == 3) {
        const auto& vectors = name == "position" ? snap.position : snap.velocity;
        REQUIRE((name == "position" || name == "velocity"));
        for (std::size_t d = 0; d < 2; ++d) {
          REQUIRE(vectors[k][d] == ParticleFields::array(s, field.member, d)[i]);
        }
        REQUIRE(vectors[k][2] == 0.0);  // planar: the third component is 0
      } else if constexpr (std::is_same_v<T, double>) {
        const double want = ParticleFields::array(s, field.member, 0)[i];
        const double got = name == "mass"               ? snap.mass[k]
                           : name == "smoothing_length" ? snap.smoothing_length[k]
                           : name == "density"          ? snap.density[k]
                                                        : snap.scalars.at(name)[k];
        REQUIRE(got == want);
      } else if constexpr (std::is_same_v<T, std::int32_t>) {
        const auto& ints = name == "body" ? snap.body : snap.material;
        REQUIRE(ints[k] == ParticleFields::array(s, field.member, 0)[i]);
      }
    }
    ++written;
  });
  CHECK(written == 9);
  for (const auto& output : ParticleFields::snapshot_outputs) {
    const std::string name(output.name);
    INFO("output " << name);
    const bool base = name == "volume" || name == "pressure";
    CHECK((base || snap.scalars.count(name) == (output.three_d_only ? 0u : 1u)));
  }
  CHECK(snap.tensors.count("deviatoric_stress") == 1);
}
