// The declared keys of study files (see study_keys.hpp). Numeric defaults are the settings
// structs' own (SearchSettings, OverlaySettings), so they are written once.
#include "studies/study_keys.hpp"

#include <fmt/format.h>

#include "studies/ballistic_search.hpp"
#include "studies/study_file.hpp"

namespace sphield::studies {
namespace {

using core::KeyDeclaration;
using Kind = core::QuantityKind;
constexpr Kind none = Kind::dimensionless;

std::string text(double value) { return fmt::format("{}", value); }

void add_sections(std::vector<KeyDeclaration>& keys) {
  keys.push_back(
      {"study", none, "table", "", "", "The study: base case, sweep and search settings."});
  keys.push_back(
      {"study.bisection", none, "table", "{}", "", "Search settings (mode `bisection` only)."});
  keys.push_back({"study.search", none, "table", "{}", "",
                  "Fewer runs per curve (mode `bisection` only): a coarse level first, and "
                  "each velocity started from the one before it."});
  keys.push_back(
      {"study.resolution", none, "table", "{}", "", "How each run's particle spacing is chosen."});
  keys.push_back({"study.timing", none, "table", "{}", "", "How each run's end time is chosen."});
  keys.push_back({"study.ble", none, "table", "required with mode `bisection`", "",
                  "The ballistic limit equation: starting bracket and the curve it is drawn "
                  "against. Optional for a grid (then curve.csv has no BLE column values)."});
  keys.push_back({"study.overlay", none, "table", "{}", "",
                  "Test shots to put beside the study's verdicts. Needs a base case with at "
                  "least two layers."});
}

void add_sweep_keys(std::vector<KeyDeclaration>& keys) {
  keys.push_back(
      {"study.name", none, "string", "", "", "Study name; non-empty, without `/` or `\\`."});
  keys.push_back({"study.case", none, "string", "", "",
                  "The base case file, relative to the study file's folder. It must have at "
                  "least one layer."});
  keys.push_back({"study.mode", none, "string", "bisection", "bisection|grid",
                  "`bisection`: bracket the critical diameter at each velocity and angle. "
                  "`grid`: run every diameter of `diameters` at each velocity and angle."});
  keys.push_back({"study.velocities", Kind::velocity, "quantity list or table", "", "> 0",
                  "Impact speeds: a list such as `[\"3 km/s\", \"6.5 km/s\"]`, or a table "
                  "`{ from = \"2 km/s\", to = \"7 km/s\", count = 6 }` of evenly spaced values. "
                  "No value twice."});
  keys.push_back(
      {"study.velocities.from", Kind::velocity, "quantity", "", "", "First velocity of a range."});
  keys.push_back({"study.velocities.to", Kind::velocity, "quantity", "", "",
                  "Last velocity of a range (equal to `from` when `count = 1`)."});
  keys.push_back({"study.velocities.count", none, "integer", "", "[1, 10000]",
                  "Number of velocities of a range, both ends included."});
  keys.push_back({"study.angles", Kind::angle, "quantity list", "[\"0 deg\"]", "[0 deg, 90 deg)",
                  "Impact angles from the shield normal; each (velocity, angle) is one point of "
                  "the curve. Axisymmetric base cases take 0 only. No value twice."});
  keys.push_back({"study.diameters", Kind::length, "quantity list", "", "> 0",
                  "Projectile diameters of a grid; required with, and only used with, "
                  "`mode = \"grid\"`."});
  keys.push_back({"study.workers", none, "integer", "", "[1, 4096]",
                  "Local worker processes when `--workers` is not given (1 without either; "
                  "under mpirun the number of ranks). Also the number of diameters per "
                  "bisection round unless `study.bisection.diameters_per_round` is set."});
  keys.push_back({"study.case_set", none, "string list", "[]", "",
                  "`KEY=VALUE` overrides applied to every case, as `--set` on the case "
                  "binaries, e.g. `[\"case.spacing=\\\"0.25 mm\\\"\", \"output.vtk=false\"]`."});
}

void add_search_keys(std::vector<KeyDeclaration>& keys) {
  const SearchSettings d;
  keys.push_back({"study.bisection.relative_tolerance", none, "number", text(d.relative_tolerance),
                  fmt::format("[{:g}, {:g}]", min_relative_tolerance, max_relative_tolerance),
                  "The search at a point stops when (U − L) ≤ tolerance · √(L U), L and U the "
                  "bracket's ends."});
  keys.push_back({"study.bisection.lower_factor", none, "number", text(d.lower_factor), "> 0",
                  "The initial bracket is [lower_factor, upper_factor] × the BLE's critical "
                  "diameter."});
  keys.push_back({"study.bisection.upper_factor", none, "number", text(d.upper_factor),
                  "> lower_factor",
                  "Upper end of the initial bracket, as a factor on the BLE's critical "
                  "diameter."});
  keys.push_back({"study.bisection.widening_factor", none, "number", text(d.widening_factor), "> 1",
                  "Geometric step by which the bracket moves while every run held (or every run "
                  "failed)."});
  keys.push_back({"study.bisection.max_runs", none, "integer", text(d.max_runs), "[1, 100000]",
                  "Most runs per (velocity, angle); a round that would pass it is not started."});
  keys.push_back({"study.bisection.diameters_per_round", none, "integer", "", "[1, 4096]",
                  "Diameters tried per round; default: the worker count (`--workers`, "
                  "`study.workers`, or the MPI ranks). Fix it to get the same curve with any "
                  "number of workers."});
  keys.push_back({"study.bisection.min_diameter", Kind::length, "quantity", "", "> 0",
                  "Widening stops below this diameter. Default: 4 × `case.spacing` with "
                  "resolution rule `fixed`, else no limit."});
  keys.push_back({"study.bisection.max_diameter", Kind::length, "quantity", "", "> 0",
                  "Widening stops above this diameter; it must be > min_diameter. Default: no "
                  "limit."});
}

void add_fidelity_keys(std::vector<KeyDeclaration>& keys) {
  const CurveSearchSettings d;
  keys.push_back({"study.search.multi_fidelity", none, "bool", "false", "",
                  "Bracket each point's d_c at a coarse spacing first, then search at the "
                  "study's spacing only inside that bracket (widened by `margin` at each end; "
                  "both ends are run at the study's spacing, and a verdict there that "
                  "contradicts the coarse bracket widens it). Coarse cases are "
                  "`cases/<id>_h<spacing>mm/`."});
  keys.push_back({"study.search.coarse_spacing_factor", none, "number", "2", "[1.2, 10]",
                  "The coarse spacing is this factor × each run's spacing (used with "
                  "`multi_fidelity = true`; the keys of this table are checked even while it is "
                  "false, so `--set study.search.multi_fidelity=false` switches the level off)."});
  keys.push_back({"study.search.coarse_bumper_particles", none, "integer", "", "[2, 1000]",
                  "Instead of `coarse_spacing_factor`: the coarse spacing is the first layer's "
                  "thickness / N (resolution rule `fixed` only; it must be coarser than "
                  "`case.spacing`)."});
  keys.push_back({"study.search.coarse_relative_tolerance", none, "number", "",
                  fmt::format("[{:g}, {:g}]", min_relative_tolerance, max_relative_tolerance),
                  "The coarse level's tolerance. Default: "
                  "`study.bisection.relative_tolerance` (a tighter coarse bracket seldom saves "
                  "a fine run: the margin dominates the fine bracket)."});
  keys.push_back({"study.search.margin", none, "number", text(d.margin), "[1, 2]",
                  "The coarse bracket [L, U] becomes [L / margin, U × margin] at the study's "
                  "spacing (used with `multi_fidelity = true`)."});
  keys.push_back({"study.search.from_neighbours", none, "bool", "false", "",
                  "Start each level of a point from the velocity before it in `velocities` (same "
                  "angle): its d_c / BLE ratio, times this point's BLE, and with "
                  "`multi_fidelity` its ratio of fine to coarse d_c. A point then waits for that "
                  "neighbour, so the curve is the same with any number of workers."});
  keys.push_back({"study.search.neighbour_factor", none, "number", text(d.neighbour_factor),
                  "(1, 4]",
                  "The bracket predicted from the neighbour is [d / f, d × f], f = this factor × "
                  "the neighbour's √(U / L) (used with `from_neighbours = true`)."});
}

void add_run_keys(std::vector<KeyDeclaration>& keys) {
  keys.push_back({"study.resolution.rule", none, "string", "fixed",
                  "fixed|particles_across_projectile",
                  "`fixed`: every run uses the base case's `case.spacing`. "
                  "`particles_across_projectile`: each run's spacing is d / N."});
  keys.push_back({"study.resolution.particles_across_projectile", none, "integer", "", "[4, 1000]",
                  "N, the particles across the projectile's diameter; required with, and only "
                  "used with, `rule = \"particles_across_projectile\"`."});
  keys.push_back({"study.timing.rule", none, "string", "case", "case|transit",
                  "`case`: every run ends at the base case's `case.end_time`. `transit`: end "
                  "time = transit_factor · L / (v cos θ) + after_arrival, L the distance from "
                  "the projectile's leading point to the rear face of the rear wall (projectile "
                  "standoff + the rear wall's rear face)."});
  keys.push_back({"study.timing.transit_factor", none, "number", "1.2", "[0.5, 20]",
                  "Factor on the transit time; only with `rule = \"transit\"`."});
  keys.push_back({"study.timing.after_arrival", Kind::time, "quantity", "10 us", ">= 0",
                  "Time added after the transit; only with `rule = \"transit\"`."});
}

void add_ble_keys(std::vector<KeyDeclaration>& keys) {
  keys.push_back({"study.ble.model", none, "string", "", "whipple|stuffed_whipple|triple_wall",
                  "Christiansen Whipple BLE, stuffed Whipple (Nextel/Kevlar) BLE, or ESA "
                  "triple-wall BLE (`studies/ble.hpp`)."});
  keys.push_back({"study.ble.rear_wall_yield", Kind::pressure, "quantity", "", "> 0",
                  "The rear wall's quasi-static yield stress σ of the BLE (often given in "
                  "ksi)."});
  const struct {
    const char* key;
    Kind kind;
    const char* description;
  } shield[] = {
      {"projectile_density", Kind::density,
       "Default: the density of the base case's projectile material."},
      {"bumper_thickness", Kind::length,
       "Default: the first layer's thickness; `triple_wall`: the thicknesses of all layers but "
       "the last, summed."},
      {"bumper_density", Kind::density,
       "Default: the first layer's material density; `triple_wall`: the thickness-weighted "
       "density of all layers but the last."},
      {"standoff", Kind::length,
       "Default: from the first layer's rear face to the last layer's front face."},
      {"rear_wall_thickness", Kind::length, "Default: the last layer's thickness."},
      {"rear_wall_density", Kind::density, "Default: the last layer's material density."},
  };
  for (const auto& k : shield) {
    keys.push_back(
        {std::string("study.ble.") + k.key, k.kind, "quantity", "", "> 0", k.description});
  }
  keys.push_back({"study.ble.areal_density", none, "areal density", "", "> 0",
                  "`stuffed_whipple` only: areal density of the bumper and stuffing, in `kg/m^2` "
                  "or `g/cm^2`, e.g. `\"1.378 g/cm^2\"`. Default: thickness × density summed "
                  "over all layers but the last."});
  keys.push_back({"study.ble.k_h", none, "number", "0.6", "> 0",
                  "`stuffed_whipple` only: the BLE's k_h coefficient (0.6 or 0.45)."});
}

void add_overlay_keys(std::vector<KeyDeclaration>& keys) {
  const OverlaySettings d;
  keys.push_back({"study.overlay.csv", none, "string", "", "",
                  "The test-shot CSV, relative to the study file's folder; it must exist."});
  const struct {
    const char* key;
    double value;
    const char* description;
  } tolerances[] = {
      {"thickness_tolerance", d.thickness_tolerance,
       "Bumper and rear-wall thickness of a shot vs the study's shield."},
      {"density_tolerance", d.density_tolerance, "Bumper, rear-wall and projectile density."},
      {"standoff_tolerance", d.standoff_tolerance, "Standoff."},
      {"areal_density_tolerance", d.areal_density_tolerance,
       "Stuffing + MLI areal density vs the study's intermediate layers (0 must match 0)."},
      {"velocity_tolerance", d.velocity_tolerance, "Shot velocity vs a run's or a curve point's."},
      {"diameter_tolerance", d.diameter_tolerance, "Shot diameter vs a run's."},
  };
  for (const auto& t : tolerances) {
    keys.push_back({std::string("study.overlay.") + t.key, none, "number", text(t.value), "[0, 10]",
                    t.description});
  }
  keys.push_back({"study.overlay.angle_tolerance", Kind::angle, "quantity", "2 deg", ">= 0",
                  "Shot angle vs a run's or a curve point's (absolute)."});
}

std::vector<KeyDeclaration> declare_study_keys() {
  std::vector<KeyDeclaration> keys;
  add_sections(keys);
  add_sweep_keys(keys);
  add_search_keys(keys);
  add_fidelity_keys(keys);
  add_run_keys(keys);
  add_ble_keys(keys);
  add_overlay_keys(keys);
  return keys;
}

}  // namespace

const core::KeyTable& study_keys() {
  static const core::KeyTable keys("study", declare_study_keys());
  return keys;
}

}  // namespace sphield::studies
