#include "studies/ble.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace sphield::studies {
namespace {

// SI -> the units of the published equations.
constexpr double to_cm(double m) { return m * 100.0; }
constexpr double to_g_cm3(double kg_m3) { return kg_m3 * 1e-3; }
constexpr double to_km_s(double m_s) { return m_s * 1e-3; }
constexpr double to_ksi(double pa) { return pa / pa_per_ksi; }
constexpr double to_g_cm2(double kg_m2) { return kg_m2 * 0.1; }
constexpr double from_cm(double cm) { return cm * 0.01; }

constexpr double deg = std::numbers::pi / 180.0;

void require_positive(const char* what, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("BLE: ") + what + " must be > 0, got " +
                                std::to_string(value));
  }
}

/// |θ| < 90°, returned as |θ|.
double checked_angle(double angle_rad) {
  const double a = std::abs(angle_rad);
  if (!std::isfinite(a) || a >= 90.0 * deg) {
    throw std::invalid_argument("BLE: impact angle must be below 90 deg from the normal");
  }
  return a;
}

}  // namespace

std::string_view to_string(BleRegime regime) {
  switch (regime) {
    case BleRegime::ballistic:
      return "ballistic";
    case BleRegime::intermediate:
      return "intermediate";
    case BleRegime::hypervelocity:
      return "hypervelocity";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
// Whipple

namespace {
constexpr double whipple_cutoff_rad = 65.0 * deg;

struct WhippleCgs {
  double tb, tw, s, rho_p, rho_b, sigma;
};

WhippleCgs whipple_cgs(const WhippleShield& sh, double rho_p) {
  require_positive("bumper thickness", sh.bumper_thickness_m);
  require_positive("bumper density", sh.bumper_density_kg_m3);
  require_positive("standoff", sh.standoff_m);
  require_positive("rear-wall thickness", sh.rear_wall_thickness_m);
  require_positive("rear-wall yield stress", sh.rear_wall_yield_pa);
  require_positive("projectile density", rho_p);
  return {to_cm(sh.bumper_thickness_m),
          to_cm(sh.rear_wall_thickness_m),
          to_cm(sh.standoff_m),
          to_g_cm3(rho_p),
          to_g_cm3(sh.bumper_density_kg_m3),
          to_ksi(sh.rear_wall_yield_pa)};
}

// Christiansen 1993 eq 9 (V_n <= 3 km/s), in cm.
double whipple_ballistic_cm(const WhippleCgs& w, double v_km_s, double cos_t) {
  const double num = w.tw * std::sqrt(w.sigma / 40.0) + w.tb;
  const double den =
      0.6 * std::pow(cos_t, 5.0 / 3.0) * std::sqrt(w.rho_p) * std::pow(v_km_s, 2.0 / 3.0);
  return std::pow(num / den, 18.0 / 19.0);
}

// Christiansen 1993 eq 11 (V_n >= 7 km/s), in cm.
double whipple_hypervelocity_cm(const WhippleCgs& w, double vn_km_s) {
  return 3.918 * std::pow(w.tw, 2.0 / 3.0) * std::pow(w.rho_p, -1.0 / 3.0) *
         std::pow(w.rho_b, -1.0 / 9.0) * std::pow(vn_km_s, -2.0 / 3.0) * std::cbrt(w.s) *
         std::cbrt(w.sigma / 70.0);
}

// Christiansen 1993 eq 10 (3 < V_n < 7 km/s) with its published constants, in cm.
double whipple_intermediate_cm(const WhippleCgs& w, double vn_km_s, double cos_t) {
  const double ballistic =
      std::pow((w.tw * std::sqrt(w.sigma / 40.0) + w.tb) / (1.248 * std::sqrt(w.rho_p) * cos_t),
               18.0 / 19.0);
  const double hyper = 1.071 * std::pow(w.tw, 2.0 / 3.0) * std::pow(w.rho_p, -1.0 / 3.0) *
                       std::pow(w.rho_b, -1.0 / 9.0) * std::cbrt(w.s) * std::cbrt(w.sigma / 70.0);
  return ballistic * (1.75 - vn_km_s / 4.0) + hyper * (vn_km_s / 4.0 - 0.75);
}
}  // namespace

double whipple_critical_diameter(const WhippleShield& shield, double projectile_density_kg_m3,
                                 double velocity_m_s, double angle_rad) {
  const WhippleCgs w = whipple_cgs(shield, projectile_density_kg_m3);
  require_positive("velocity", velocity_m_s);
  const double theta = std::min(checked_angle(angle_rad), whipple_cutoff_rad);
  const double cos_t = std::cos(theta);
  const double v = to_km_s(velocity_m_s);
  const double vn = v * cos_t;
  double dc_cm = 0;
  if (vn <= 3.0) {
    dc_cm = whipple_ballistic_cm(w, v, cos_t);
  } else if (vn >= 7.0) {
    dc_cm = whipple_hypervelocity_cm(w, vn);
  } else {
    dc_cm = whipple_intermediate_cm(w, vn, cos_t);
  }
  return from_cm(dc_cm);
}

BleRegime whipple_regime(double velocity_m_s, double angle_rad) {
  const double theta = std::min(checked_angle(angle_rad), whipple_cutoff_rad);
  const double vn = to_km_s(velocity_m_s) * std::cos(theta);
  if (vn <= 3.0) return BleRegime::ballistic;
  if (vn >= 7.0) return BleRegime::hypervelocity;
  return BleRegime::intermediate;
}

WhippleSizing whipple_sizing(double projectile_diameter_m, double projectile_density_kg_m3,
                             double bumper_density_kg_m3, double standoff_m,
                             double normal_velocity_m_s, double rear_wall_yield_pa) {
  require_positive("projectile diameter", projectile_diameter_m);
  require_positive("projectile density", projectile_density_kg_m3);
  require_positive("bumper density", bumper_density_kg_m3);
  require_positive("standoff", standoff_m);
  require_positive("normal velocity", normal_velocity_m_s);
  require_positive("rear-wall yield stress", rear_wall_yield_pa);
  const double d = to_cm(projectile_diameter_m);
  const double rho_p = to_g_cm3(projectile_density_kg_m3);
  const double rho_b = to_g_cm3(bumper_density_kg_m3);
  const double s = to_cm(standoff_m);
  const double vn = to_km_s(normal_velocity_m_s);
  const double sigma = to_ksi(rear_wall_yield_pa);
  const double c_b = (s / d < 30.0) ? 0.25 : 0.20;
  const double mass_g = std::numbers::pi / 6.0 * d * d * d * rho_p;
  const double tb = c_b * d * rho_p / rho_b;
  const double tw = 0.16 * std::sqrt(d) * std::pow(rho_p * rho_b, 1.0 / 6.0) * std::cbrt(mass_g) *
                    vn / std::sqrt(s) * std::sqrt(70.0 / sigma);
  return {from_cm(tb), from_cm(tw)};
}

// ---------------------------------------------------------------------------------------------
// Stuffed Whipple

namespace {
struct StuffedCgs {
  double mb, s, tw, rho_w, sigma, rho_p, k_h;
};

StuffedCgs stuffed_cgs(const StuffedWhippleShield& sh, double rho_p) {
  require_positive("shield areal density", sh.areal_density_kg_m2);
  require_positive("standoff", sh.standoff_m);
  require_positive("rear-wall thickness", sh.rear_wall_thickness_m);
  require_positive("rear-wall density", sh.rear_wall_density_kg_m3);
  require_positive("rear-wall yield stress", sh.rear_wall_yield_pa);
  require_positive("K_H", sh.k_h);
  require_positive("projectile density", rho_p);
  return {to_g_cm2(sh.areal_density_kg_m2),
          to_cm(sh.standoff_m),
          to_cm(sh.rear_wall_thickness_m),
          to_g_cm3(sh.rear_wall_density_kg_m3),
          to_ksi(sh.rear_wall_yield_pa),
          to_g_cm3(rho_p),
          sh.k_h};
}

// TM-2009-214785 eq 4-48 (high velocity), cm.
double stuffed_high_cm(const StuffedCgs& s, double v, double cos_t) {
  return s.k_h * std::cbrt(s.tw * s.rho_w) * std::pow(s.rho_p, -1.0 / 3.0) *
         std::pow(v, -1.0 / 3.0) * std::pow(cos_t, -0.5) * std::pow(s.s, 2.0 / 3.0) *
         std::pow(s.sigma / 40.0, 1.0 / 6.0);
}

// TM-2009-214785 eq 4-50 (low velocity), cm.
double stuffed_low_cm(const StuffedCgs& s, double v, double cos_t) {
  return 2.35 * std::pow(v, -2.0 / 3.0) * std::pow(cos_t, -4.0 / 3.0) / std::sqrt(s.rho_p) *
         (s.tw * std::sqrt(s.sigma / 40.0) + 0.37 * s.mb);
}

double stuffed_low_limit(double cos_t) { return 2.6 * std::pow(cos_t, -0.5); }
double stuffed_high_limit(double cos_t) { return 6.5 * std::pow(cos_t, -0.75); }
}  // namespace

double stuffed_whipple_critical_diameter(const StuffedWhippleShield& shield,
                                         double projectile_density_kg_m3, double velocity_m_s,
                                         double angle_rad) {
  const StuffedCgs s = stuffed_cgs(shield, projectile_density_kg_m3);
  require_positive("velocity", velocity_m_s);
  const double cos_t = std::cos(checked_angle(angle_rad));
  const double v = to_km_s(velocity_m_s);
  const double v_low = stuffed_low_limit(cos_t);
  const double v_high = stuffed_high_limit(cos_t);
  double dc_cm = 0;
  if (v <= v_low) {
    dc_cm = stuffed_low_cm(s, v, cos_t);
  } else if (v >= v_high) {
    dc_cm = stuffed_high_cm(s, v, cos_t);
  } else {  // eq 4-49: linear in V between the two boundary values
    const double f = (v - v_low) / (v_high - v_low);
    dc_cm = stuffed_low_cm(s, v_low, cos_t) * (1.0 - f) + stuffed_high_cm(s, v_high, cos_t) * f;
  }
  return from_cm(dc_cm);
}

BleRegime stuffed_whipple_regime(double velocity_m_s, double angle_rad) {
  const double cos_t = std::cos(checked_angle(angle_rad));
  const double v = to_km_s(velocity_m_s);
  if (v <= stuffed_low_limit(cos_t)) return BleRegime::ballistic;
  if (v >= stuffed_high_limit(cos_t)) return BleRegime::hypervelocity;
  return BleRegime::intermediate;
}

// ---------------------------------------------------------------------------------------------
// ESA triple wall

namespace {
struct TripleCgs {
  double tb, rho_b, s, tw, rho_w, sigma, rho_p;
};

TripleCgs triple_cgs(const TripleWallShield& sh, double rho_p) {
  require_positive("bumper thickness", sh.bumper_thickness_m);
  require_positive("bumper density", sh.bumper_density_kg_m3);
  require_positive("standoff", sh.standoff_m);
  require_positive("rear-wall thickness", sh.rear_wall_thickness_m);
  require_positive("rear-wall density", sh.rear_wall_density_kg_m3);
  require_positive("rear-wall yield stress", sh.rear_wall_yield_pa);
  require_positive("projectile density", rho_p);
  return {to_cm(sh.bumper_thickness_m),
          to_g_cm3(sh.bumper_density_kg_m3),
          to_cm(sh.standoff_m),
          to_cm(sh.rear_wall_thickness_m),
          to_g_cm3(sh.rear_wall_density_kg_m3),
          to_ksi(sh.rear_wall_yield_pa),
          to_g_cm3(rho_p)};
}

/// The IADC coefficient set of one regime of eq 4-51.
struct TripleCoefficients {
  double k1, k2, lambda, beta, gamma, kappa, delta, xi, theta1, theta2, mu;
};

TripleCoefficients triple_low(double sigma) {
  const double k1 = 0.312 * std::sqrt(40.0 / sigma);
  return {k1, 1.667 * k1, 1.056, 0.5, 2.0 / 3.0, 0.0, 0.0, 5.0 / 3.0, 0.0, 0.0, 1.0};
}
TripleCoefficients triple_high(double sigma) {
  const double k1 = 0.107 * std::sqrt(70.0 / sigma);
  return {k1, 0.0, 1.5, 0.5, 1.0, 0.0, -0.5, 1.0, 0.167, 0.0, 0.0};
}

// Eq 4-51 for one coefficient set, cm.
double triple_eq_cm(const TripleCgs& t, const TripleCoefficients& c, double v, double cos_t) {
  const double num = t.tw + c.k2 * std::pow(t.tb, c.mu) * std::pow(t.rho_b, c.theta2);
  const double den = c.k1 * std::pow(t.rho_p, c.beta) * std::pow(v, c.gamma) *
                     std::pow(cos_t, c.xi) * std::pow(t.rho_w, c.kappa) * std::pow(t.s, c.delta) *
                     std::pow(t.rho_b, c.theta1);
  return std::pow(num / den, 1.0 / c.lambda);
}
}  // namespace

double triple_wall_critical_diameter(const TripleWallShield& shield,
                                     double projectile_density_kg_m3, double velocity_m_s,
                                     double angle_rad) {
  const TripleCgs t = triple_cgs(shield, projectile_density_kg_m3);
  require_positive("velocity", velocity_m_s);
  const double cos_t = std::cos(checked_angle(angle_rad));
  const double v = to_km_s(velocity_m_s);
  const double vn = v * cos_t;
  double dc_cm = 0;
  if (vn < 3.0) {
    dc_cm = triple_eq_cm(t, triple_low(t.sigma), v, cos_t);
  } else if (vn > 7.0) {
    dc_cm = triple_eq_cm(t, triple_high(t.sigma), v, cos_t);
  } else {  // linear in V_n between the low equation at V_n = 3 and the high one at V_n = 7
    const double at3 = triple_eq_cm(t, triple_low(t.sigma), 3.0 / cos_t, cos_t);
    const double at7 = triple_eq_cm(t, triple_high(t.sigma), 7.0 / cos_t, cos_t);
    dc_cm = at3 * (7.0 - vn) / 4.0 + at7 * (vn - 3.0) / 4.0;
  }
  return from_cm(dc_cm);
}

BleRegime triple_wall_regime(double velocity_m_s, double angle_rad) {
  const double vn = to_km_s(velocity_m_s) * std::cos(checked_angle(angle_rad));
  if (vn < 3.0) return BleRegime::ballistic;
  if (vn > 7.0) return BleRegime::hypervelocity;
  return BleRegime::intermediate;
}

// ---------------------------------------------------------------------------------------------

namespace {
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;
}  // namespace

std::string ble_name(const BleModel& model) {
  return std::visit(
      Overloaded{[](const WhippleShield&) { return std::string("whipple"); },
                 [](const StuffedWhippleShield&) { return std::string("stuffed_whipple"); },
                 [](const TripleWallShield&) { return std::string("triple_wall"); }},
      model);
}

double critical_diameter(const BleModel& model, double projectile_density_kg_m3,
                         double velocity_m_s, double angle_rad) {
  return std::visit(Overloaded{[&](const WhippleShield& s) {
                                 return whipple_critical_diameter(s, projectile_density_kg_m3,
                                                                  velocity_m_s, angle_rad);
                               },
                               [&](const StuffedWhippleShield& s) {
                                 return stuffed_whipple_critical_diameter(
                                     s, projectile_density_kg_m3, velocity_m_s, angle_rad);
                               },
                               [&](const TripleWallShield& s) {
                                 return triple_wall_critical_diameter(s, projectile_density_kg_m3,
                                                                      velocity_m_s, angle_rad);
                               }},
                    model);
}

BleRegime regime(const BleModel& model, double velocity_m_s, double angle_rad) {
  return std::visit(
      Overloaded{
          [&](const WhippleShield&) { return whipple_regime(velocity_m_s, angle_rad); },
          [&](const StuffedWhippleShield&) {
            return stuffed_whipple_regime(velocity_m_s, angle_rad);
          },
          [&](const TripleWallShield&) { return triple_wall_regime(velocity_m_s, angle_rad); }},
      model);
}

std::string ble_source(const BleModel& model) {
  return std::visit(
      Overloaded{
          [](const WhippleShield&) {
            return std::string(
                "Christiansen Whipple BLE: Christiansen 1993, Int. J. Impact Eng. 14:145, eqs "
                "9-12; "
                "NASA/TM-2009-214785 eqs 4-23 to 4-26. Regimes V_n <= 3, 3-7 (linear in V_n), "
                ">= 7 km/s; for angles above 65 deg d_c(65 deg) is used.");
          },
          [](const StuffedWhippleShield&) {
            return std::string(
                "Stuffed Whipple (Nextel/Kevlar) BLE: NASA/TM-2009-214785 eqs 4-48 to 4-50. "
                "Regimes V <= 2.6 (cos t)^-0.5, linear in V, V >= 6.5 (cos t)^-0.75 km/s; "
                "K_H 0.6 (blanket 25-35 % of shield mass) or 0.45 (10-15 %); no 65 deg cutoff.");
          },
          [](const TripleWallShield&) {
            return std::string(
                "ESA triple-wall BLE: NASA/TM-2009-214785 eq 4-51 with IADC coefficients. "
                "Regimes V_n < 3, 3-7 (linear in V_n), > 7 km/s; tb is all bumpers together.");
          }},
      model);
}

std::vector<BleParameter> ble_parameters(const BleModel& model) {
  return std::visit(
      Overloaded{
          [](const WhippleShield& s) {
            return std::vector<BleParameter>{
                {"bumper_thickness", s.bumper_thickness_m, "m", "tb, bumper thickness"},
                {"bumper_density", s.bumper_density_kg_m3, "kg/m^3", "rho_b, bumper density"},
                {"standoff", s.standoff_m, "m",
                 "S, rear face of the bumper to the front face of the rear wall"},
                {"rear_wall_thickness", s.rear_wall_thickness_m, "m", "tw, rear-wall thickness"},
                {"rear_wall_yield", s.rear_wall_yield_pa, "Pa", "sigma, rear-wall yield stress"}};
          },
          [](const StuffedWhippleShield& s) {
            return std::vector<BleParameter>{
                {"areal_density", s.areal_density_kg_m2, "kg/m^2",
                 "m_b, areal density of bumper + blanket + MLI"},
                {"standoff", s.standoff_m, "m",
                 "S, rear face of the bumper to the front face of the rear wall"},
                {"rear_wall_thickness", s.rear_wall_thickness_m, "m", "tw, rear-wall thickness"},
                {"rear_wall_density", s.rear_wall_density_kg_m3, "kg/m^3",
                 "rho_w, rear-wall density"},
                {"rear_wall_yield", s.rear_wall_yield_pa, "Pa", "sigma, rear-wall yield stress"},
                {"k_h", s.k_h, "1", "K_H, 0.6 (blanket 25-35 % of shield mass) or 0.45 (10-15 %)"}};
          },
          [](const TripleWallShield& s) {
            return std::vector<BleParameter>{
                {"bumper_thickness", s.bumper_thickness_m, "m", "tb, all bumpers together"},
                {"bumper_density", s.bumper_density_kg_m3, "kg/m^3",
                 "rho_b, bumpers' thickness-weighted density"},
                {"standoff", s.standoff_m, "m",
                 "S, rear face of the first bumper to the front face of the rear wall"},
                {"rear_wall_thickness", s.rear_wall_thickness_m, "m", "tw, rear-wall thickness"},
                {"rear_wall_density", s.rear_wall_density_kg_m3, "kg/m^3",
                 "rho_w, rear-wall density (enters with kappa = 0)"},
                {"rear_wall_yield", s.rear_wall_yield_pa, "Pa", "sigma, rear-wall yield stress"}};
          }},
      model);
}

BleValidity ble_validity(const BleModel& model) {
  return std::visit(
      Overloaded{
          [](const WhippleShield&) {
            BleValidity v;
            v.velocity_measure = "normal_velocity";
            v.angle_cutoff_deg = whipple_cutoff_rad / deg;
            v.ballistic_max_m_s = 3000.0;
            v.hypervelocity_min_m_s = 7000.0;
            v.boundaries =
                "ballistic V_n <= 3, hypervelocity V_n >= 7 km/s, V_n = V cos(min(theta, 65 deg))";
            return v;
          },
          [](const StuffedWhippleShield&) {
            BleValidity v;
            v.velocity_measure = "velocity";
            v.ballistic_max_m_s = 2600.0;
            v.hypervelocity_min_m_s = 6500.0;
            v.boundaries =
                "ballistic V <= 2.6 (cos theta)^-0.5, hypervelocity V >= 6.5 (cos theta)^-0.75 "
                "km/s";
            return v;
          },
          [](const TripleWallShield&) {
            BleValidity v;
            v.velocity_measure = "normal_velocity";
            v.ballistic_max_m_s = 3000.0;
            v.hypervelocity_min_m_s = 7000.0;
            v.boundaries = "ballistic V_n < 3, hypervelocity V_n > 7 km/s, V_n = V cos theta";
            return v;
          }},
      model);
}

std::pair<double, double> regime_boundaries(const BleModel& model, double angle_rad) {
  const double theta = checked_angle(angle_rad);
  return std::visit(
      Overloaded{[&](const WhippleShield&) {
                   const double c = std::cos(std::min(theta, whipple_cutoff_rad));
                   return std::pair{3000.0 / c, 7000.0 / c};
                 },
                 [&](const StuffedWhippleShield&) {
                   const double c = std::cos(theta);
                   return std::pair{1000.0 * stuffed_low_limit(c), 1000.0 * stuffed_high_limit(c)};
                 },
                 [&](const TripleWallShield&) {
                   const double c = std::cos(theta);
                   return std::pair{3000.0 / c, 7000.0 / c};
                 }},
      model);
}

}  // namespace sphield::studies
