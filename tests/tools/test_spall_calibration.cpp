// The shipped spall calibration against the measurements it was calibrated on:
// Al 6061 plate impacts at 196 / 288 / 490 m/s, spall strength 0.81 / 0.96 / 1.08 GPa, peak
// stress 1.4 / 2.2 / 3.8 GPa (the published plate-impact tests "Determination of Hugoniot and
// strength properties of 6061 aluminium alloy under dynamic loading"), simulated with the
// calibration tool's 1-D model and the library's material file as shipped (failure on).
#include <catch2/catch.hpp>
#include <filesystem>
#include <variant>

#include "solver/materials/material_library.hpp"
#include "tools/calibrate-spall/flyer_plate.hpp"

using namespace sphield;

TEST_CASE("the shipped Al6061-spall-tests constants reproduce the measured spall strengths",
          "[verification]") {
  const auto mat = solver::load_material(std::filesystem::path(SPHIELD_SOURCE_DIR) / "materials",
                                         "Al6061-spall-tests");
  const auto* model = std::get_if<solver::MetalDamageModel>(&mat.model);
  REQUIRE(model != nullptr);
  struct Measured {
    double velocity, spall, stress;
  };
  const Measured tests[] = {{196, 0.81e9, 1.4e9}, {288, 0.96e9, 2.2e9}, {490, 1.08e9, 3.8e9}};
  for (const auto& t : tests) {
    calibration::FlyerPlateSetup s;
    s.material = model->params();
    s.flyer_thickness = 3e-3;   // the calibration geometry (studies/calibration/README.md):
    s.target_thickness = 6e-3;  // release strain rates 2.5-3.9e4 /s, measured 1.8-3.7e4 /s
    s.cell_size = 20e-6;
    s.impact_velocity = t.velocity;
    const auto r = calibration::simulate_flyer_plate(s);
    WARN(t.velocity << " m/s: spall " << r.spall_strength / 1e9 << " GPa (measured "
                    << t.spall / 1e9 << "), peak -sigma_xx " << r.peak_stress / 1e9
                    << " GPa (measured " << t.stress / 1e9 << "), strain rate " << r.strain_rate);
    // The targets: spall strength within 15 %, peak stress (a manganin gauge reads the
    // longitudinal stress -sigma_xx) within 5 %. Stored set: +2.1/+1.4/+2.4 % and +4.6/-1.9/-1.7 %.
    CHECK(r.spall_strength == Approx(t.spall).epsilon(0.15));
    CHECK(r.peak_stress == Approx(t.stress).epsilon(0.05));
  }
}
