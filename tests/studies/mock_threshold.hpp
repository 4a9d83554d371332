#pragma once
// The known threshold curve of the mock toolchain (mock_toolchain.cpp): the rear wall fails iff
// d >= mock_critical_diameter(v, θ) = 1.6 x the Christiansen Whipple BLE of the Christiansen 1993
// fig. 2 shield (1.27 mm bumper ρ 2713, S 102 mm, 3.2 mm rear wall σ 57 ksi, projectile ρ 2800).
// 1.6 lies outside the study's initial bracket [0.7, 1.4] x BLE, so the searches must widen.
#include "studies/ble.hpp"

namespace sphield::studies::testing {

inline constexpr double mock_threshold_factor = 1.6;

inline WhippleShield mock_shield() {
  WhippleShield s;
  s.bumper_thickness_m = 1.27e-3;
  s.bumper_density_kg_m3 = 2713.0;
  s.standoff_m = 0.102;
  s.rear_wall_thickness_m = 3.2e-3;
  s.rear_wall_yield_pa = 57.0 * pa_per_ksi;
  return s;
}

inline double mock_critical_diameter(double velocity_m_s, double angle_rad) {
  return mock_threshold_factor *
         whipple_critical_diameter(mock_shield(), 2800.0, velocity_m_s, angle_rad);
}

}  // namespace sphield::studies::testing
