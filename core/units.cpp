// Unit tables and the "<number> <unit>" parser: the one place user quantities become SI.
#include "core/units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>

namespace sphield::core {
namespace {

// SI value = number * factor + offset (offset only for temperatures in C).
struct UnitDefinition {
  std::string_view name;
  double factor;
  double offset = 0.0;
};

constexpr double inch_m = 0.0254;
constexpr double foot_m = 0.3048;
// 1 psi = 1 lbf/in^2 with lbf = 0.45359237 kg * 9.80665 m/s^2 (exact by definition).
constexpr double psi_pa = 0.45359237 * 9.80665 / (inch_m * inch_m);
constexpr double deg_rad = std::numbers::pi / 180.0;
constexpr double celsius_offset_k = 273.15;

constexpr std::array length_units{
    UnitDefinition{"m", 1.0},     UnitDefinition{"cm", 1e-2}, UnitDefinition{"mm", 1e-3},
    UnitDefinition{"um", 1e-6},   UnitDefinition{"µm", 1e-6}, UnitDefinition{"μm", 1e-6},
    UnitDefinition{"nm", 1e-9},   UnitDefinition{"km", 1e3},  UnitDefinition{"in", inch_m},
    UnitDefinition{"ft", foot_m},
};
constexpr std::array time_units{
    UnitDefinition{"s", 1.0},   UnitDefinition{"ms", 1e-3}, UnitDefinition{"us", 1e-6},
    UnitDefinition{"µs", 1e-6}, UnitDefinition{"μs", 1e-6}, UnitDefinition{"ns", 1e-9},
};
constexpr std::array velocity_units{
    UnitDefinition{"m/s", 1.0},        UnitDefinition{"km/s", 1e3},  UnitDefinition{"mm/us", 1e3},
    UnitDefinition{"mm/µs", 1e3},      UnitDefinition{"mm/μs", 1e3}, UnitDefinition{"m/ms", 1.0},
    UnitDefinition{"mm/ms", 1.0},      UnitDefinition{"cm/s", 1e-2}, UnitDefinition{"ft/s", foot_m},
    UnitDefinition{"km/h", 1.0 / 3.6},
};
constexpr std::array angle_units{
    UnitDefinition{"rad", 1.0},
    UnitDefinition{"deg", deg_rad},
    UnitDefinition{"°", deg_rad},
};
constexpr std::array density_units{
    UnitDefinition{"kg/m^3", 1.0}, UnitDefinition{"kg/m3", 1.0}, UnitDefinition{"g/cm^3", 1e3},
    UnitDefinition{"g/cm3", 1e3},  UnitDefinition{"g/cc", 1e3},
};
constexpr std::array pressure_units{
    UnitDefinition{"Pa", 1.0},           UnitDefinition{"kPa", 1e3},
    UnitDefinition{"MPa", 1e6},          UnitDefinition{"GPa", 1e9},
    UnitDefinition{"bar", 1e5},          UnitDefinition{"kbar", 1e8},
    UnitDefinition{"Mbar", 1e11},        UnitDefinition{"psi", psi_pa},
    UnitDefinition{"ksi", 1e3 * psi_pa},
};
constexpr std::array temperature_units{
    UnitDefinition{"K", 1.0},
    UnitDefinition{"C", 1.0, celsius_offset_k},
    UnitDefinition{"degC", 1.0, celsius_offset_k},
    UnitDefinition{"°C", 1.0, celsius_offset_k},
};
constexpr std::array specific_energy_units{
    UnitDefinition{"J/kg", 1.0},
    UnitDefinition{"kJ/kg", 1e3},
    UnitDefinition{"MJ/kg", 1e6},
    UnitDefinition{"m^2/s^2", 1.0},
};
constexpr std::array specific_heat_units{
    UnitDefinition{"J/kg/K", 1.0},
    UnitDefinition{"J/(kg*K)", 1.0},
    UnitDefinition{"kJ/kg/K", 1e3},
    UnitDefinition{"kJ/(kg*K)", 1e3},
};
constexpr std::array conductivity_units{
    UnitDefinition{"W/m/K", 1.0},
    UnitDefinition{"W/(m*K)", 1.0},
};
constexpr std::array viscosity_units{
    UnitDefinition{"Pa*s", 1.0},   UnitDefinition{"Pa.s", 1.0},  UnitDefinition{"mPa*s", 1e-3},
    UnitDefinition{"mPa.s", 1e-3}, UnitDefinition{"MPa*s", 1e6}, UnitDefinition{"GPa*s", 1e9},
};
constexpr std::array inverse_time_units{
    UnitDefinition{"1/s", 1.0},  UnitDefinition{"1/ms", 1e3}, UnitDefinition{"1/us", 1e6},
    UnitDefinition{"1/µs", 1e6}, UnitDefinition{"1/μs", 1e6},
};
constexpr std::array inverse_pressure_time_units{
    UnitDefinition{"1/(Pa*s)", 1.0},
    UnitDefinition{"1/(Pa.s)", 1.0},
    UnitDefinition{"1/(MPa*s)", 1e-6},
    UnitDefinition{"1/(GPa*s)", 1e-9},
};
constexpr std::array inverse_temperature_units{
    UnitDefinition{"1/K", 1.0},
};
constexpr std::array dimensionless_units{
    UnitDefinition{"", 1.0},
    UnitDefinition{"-", 1.0},
    UnitDefinition{"%", 1e-2},
};

constexpr std::array all_kinds{
    QuantityKind::length,
    QuantityKind::time,
    QuantityKind::velocity,
    QuantityKind::angle,
    QuantityKind::density,
    QuantityKind::pressure,
    QuantityKind::temperature,
    QuantityKind::specific_energy,
    QuantityKind::specific_heat,
    QuantityKind::conductivity,
    QuantityKind::viscosity,
    QuantityKind::inverse_time,
    QuantityKind::inverse_pressure_time,
    QuantityKind::inverse_temperature,
    QuantityKind::dimensionless,
};

}  // namespace

std::span<const QuantityKind> dimensional_kinds() {
  static_assert(all_kinds.back() == QuantityKind::dimensionless);
  return std::span<const QuantityKind>(all_kinds.data(), all_kinds.size() - 1);
}

namespace {

std::span<const UnitDefinition> units_of(QuantityKind kind) {
  switch (kind) {
    case QuantityKind::length:
      return length_units;
    case QuantityKind::time:
      return time_units;
    case QuantityKind::velocity:
      return velocity_units;
    case QuantityKind::angle:
      return angle_units;
    case QuantityKind::density:
      return density_units;
    case QuantityKind::pressure:
      return pressure_units;
    case QuantityKind::temperature:
      return temperature_units;
    case QuantityKind::specific_energy:
      return specific_energy_units;
    case QuantityKind::specific_heat:
      return specific_heat_units;
    case QuantityKind::conductivity:
      return conductivity_units;
    case QuantityKind::viscosity:
      return viscosity_units;
    case QuantityKind::inverse_time:
      return inverse_time_units;
    case QuantityKind::inverse_pressure_time:
      return inverse_pressure_time_units;
    case QuantityKind::inverse_temperature:
      return inverse_temperature_units;
    case QuantityKind::dimensionless:
      return dimensionless_units;
  }
  throw std::logic_error("units_of: unhandled QuantityKind");
}

const UnitDefinition* find_unit(QuantityKind kind, std::string_view name) {
  for (const auto& unit : units_of(kind)) {
    if (unit.name == name) return &unit;
  }
  return nullptr;
}

// "m, cm, mm or in" (the dimensionless kind lists "a plain number" for the empty unit).
std::string unit_list(QuantityKind kind) {
  std::vector<std::string> names;
  for (const auto& unit : units_of(kind)) {
    names.emplace_back(unit.name.empty() ? "a plain number" : std::string(unit.name));
  }
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += (i + 1 == names.size()) ? " or " : ", ";
    text += names[i];
  }
  return text;
}

std::string_view trim(std::string_view text) {
  constexpr std::string_view blanks = " \t\r\n";
  const auto first = text.find_first_not_of(blanks);
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(blanks);
  return text.substr(first, last - first + 1);
}

struct NumberAndUnit {
  double number = 0.0;
  std::string_view unit;
};

// Splits "2.5 mm", "2.5mm", "+1e-3 m" into the number and the (trimmed) unit.
NumberAndUnit split_number(std::string_view text) {
  const std::string_view original = text;
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  NumberAndUnit out;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out.number);
  if (error != std::errc{}) {
    throw std::invalid_argument("missing number in '" + std::string(original) +
                                "'; expected '<number> <unit>' such as '2.5 mm'");
  }
  if (!std::isfinite(out.number)) {
    throw std::invalid_argument("'" + std::string(original) + "' is not a finite number");
  }
  out.unit = trim(text.substr(static_cast<std::size_t>(end - text.data())));
  return out;
}

[[noreturn]] void throw_unit_error(std::string_view unit, QuantityKind kind) {
  const std::string allowed = "; use " + unit_list(kind);
  if (unit.empty()) {
    throw std::invalid_argument("missing unit for " + std::string(to_string(kind)) + allowed);
  }
  for (const auto other : all_kinds) {
    if (other != kind && find_unit(other, unit) != nullptr) {
      throw std::invalid_argument("'" + std::string(unit) + "' is a unit of " +
                                  std::string(to_string(other)) + ", not " +
                                  std::string(to_string(kind)) + allowed);
    }
  }
  throw std::invalid_argument("unknown unit '" + std::string(unit) + "' for " +
                              std::string(to_string(kind)) + allowed);
}

}  // namespace

std::string_view to_string(QuantityKind kind) {
  switch (kind) {
    case QuantityKind::length:
      return "length";
    case QuantityKind::time:
      return "time";
    case QuantityKind::velocity:
      return "velocity";
    case QuantityKind::angle:
      return "angle";
    case QuantityKind::density:
      return "density";
    case QuantityKind::pressure:
      return "pressure";
    case QuantityKind::temperature:
      return "temperature";
    case QuantityKind::specific_energy:
      return "specific energy";
    case QuantityKind::specific_heat:
      return "specific heat";
    case QuantityKind::conductivity:
      return "thermal conductivity";
    case QuantityKind::viscosity:
      return "viscosity";
    case QuantityKind::inverse_time:
      return "inverse time";
    case QuantityKind::inverse_pressure_time:
      return "inverse pressure-time";
    case QuantityKind::inverse_temperature:
      return "inverse temperature";
    case QuantityKind::dimensionless:
      return "dimensionless number";
  }
  throw std::logic_error("to_string: unhandled QuantityKind");
}

std::string_view si_unit(QuantityKind kind) {
  switch (kind) {
    case QuantityKind::length:
      return "m";
    case QuantityKind::time:
      return "s";
    case QuantityKind::velocity:
      return "m/s";
    case QuantityKind::angle:
      return "rad";
    case QuantityKind::density:
      return "kg/m^3";
    case QuantityKind::pressure:
      return "Pa";
    case QuantityKind::temperature:
      return "K";
    case QuantityKind::specific_energy:
      return "J/kg";
    case QuantityKind::specific_heat:
      return "J/kg/K";
    case QuantityKind::conductivity:
      return "W/m/K";
    case QuantityKind::viscosity:
      return "Pa*s";
    case QuantityKind::inverse_time:
      return "1/s";
    case QuantityKind::inverse_pressure_time:
      return "1/(Pa*s)";
    case QuantityKind::inverse_temperature:
      return "1/K";
    case QuantityKind::dimensionless:
      return "";
  }
  throw std::logic_error("si_unit: unhandled QuantityKind");
}

std::vector<std::string_view> allowed_units(QuantityKind kind) {
  std::vector<std::string_view> names;
  for (const auto& unit : units_of(kind)) names.push_back(unit.name);
  return names;
}

double parse_quantity(std::string_view text, QuantityKind kind) {
  const std::string_view trimmed = trim(text);
  if (trimmed.empty()) {
    throw std::invalid_argument("empty quantity; expected '<number> <unit>' such as '2.5 mm'");
  }
  const NumberAndUnit parsed = split_number(trimmed);
  const UnitDefinition* unit = find_unit(kind, parsed.unit);
  if (unit == nullptr) throw_unit_error(parsed.unit, kind);
  return parsed.number * unit->factor + unit->offset;
}

}  // namespace sphield::core
