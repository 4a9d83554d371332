// docs/study-reference.md from study_keys() (see study_keys.hpp). The prose around the tables
// is written here; everything in the tables comes from the declarations.
#include <string_view>

#include "core/key_reference.hpp"
#include "studies/study_keys.hpp"

namespace sphield::studies {
namespace {

constexpr std::string_view introduction = R"md(# Study-file reference

<!-- Generated from sphield::studies::study_keys() (studies/study_keys.cpp) by
     sphield-gen-docs: do not edit by hand. After changing a declaration run
       build/bin/sphield-gen-docs study-reference > docs/study-reference.md
     (the unit test sphield-tests-docs fails while this file and the declarations differ). -->

A study file is TOML and describes a ballistic-limit search (or a grid of runs) over a base case:
`sphield-study STUDY.toml -o STUDY/` reads it, runs `sphield-layout → sphield-solve →
sphield-post` per diameter and writes `curve.csv` and `study.json` (see [outputs](outputs.md)).
Shipped studies: `studies/examples/whipple-c93.toml` and `studies/examples/whipple-c93-demo.toml`;
the search itself is described in `studies/README.md`.

- Everything is under `[study]`; its sub-tables are `[study.bisection]`, `[study.search]`,
  `[study.resolution]`, `[study.timing]`, `[study.ble]` and `[study.overlay]`.
- **Quantities** are strings with a unit (`"6.5 km/s"`, `"57 ksi"`), with the unit spellings of
  the [case reference](case-reference.md#units); lists of quantities are TOML arrays
  (`["2 km/s", "3 km/s"]`).
- **Unknown keys are errors**, and so are wrong units, values out of range, and keys used
  without the setting they belong to (e.g. `diameters` with `mode = "bisection"`): one line
  `error: FILE:LINE: key 'study.…' = '…': reason`, exit status 2.
- The base case is read when the study is read, with `case_set` and, for every velocity and
  angle, the projectile of the first run, so a case that cannot run is an error at once.
- **Overrides**: `--set KEY=VALUE` (repeatable), KEY the TOML path in the study file, e.g.
  `--set study.bisection.relative_tolerance=0.02`. An override into `[study.bisection]`,
  `[study.search]`, `[study.resolution]`, `[study.timing]` or `[study.overlay]` creates that
  table if the file has none; `[study.ble]` must be in the file to be overridden.
- *none* in the default column: the key has no default (required, or optional with the
  behaviour the description gives).

)md";

constexpr std::string_view ble_note =
    R"md(The shield's values a BLE needs are taken from the base case unless given here: the projectile's
density from its material, the bumper from the first layer, the rear wall from the last, the
standoff from the first layer's rear face to the last layer's front face. `whipple` takes a
two-layer base case (else give `bumper_thickness`, `bumper_density`, `standoff` and
`rear_wall_thickness`); every BLE needs at least a bumper and a rear wall (or those four values).)md";

constexpr std::string_view overlay_note =
    R"md(Test shots (a CSV with the columns of the pyBLOSSUM stuffed-Whipple test database, read by
`studies/overlay.hpp`) fired at a shield close to the study's are put beside the study's verdict for the same conditions, in `study.json`'s
`overlay` and in the report (`studies/overlay.hpp`). Tolerances are relative unless they have a
unit.)md";

constexpr std::string_view search_note =
    R"md(With `multi_fidelity`, each point is bracketed at a coarse spacing (cheap: fewer particles
and longer time steps), then searched at the study's spacing from that bracket widened by `margin`
at each end. The reported d_c is always the fine level's: its bracket is made of fine runs only,
the lower end held and the upper end failed at the study's spacing, and a fine verdict that
contradicts the coarse bracket widens it (study.json's point says so in `fine_widened` and
`message`). study.json and curve.csv count each point's `coarse_runs` and `fine_runs`. With
`from_neighbours`, each level starts from the velocity before it (see `studies/README.md`).)md";

constexpr std::string_view command_line = R"md(## Command line

```
sphield-study STUDY.toml -o STUDY/ [--workers N] [--threads-per-case T] [--set KEY=VALUE]...
              [--dry-run] [--retry-failed] [--progress-interval S] [--help] [--version]
```

| option | meaning |
| --- | --- |
| `-o, --output STUDY/` | study directory; created, or resumed when it holds this study |
| `--workers N` | local worker processes, and diameters per bisection round unless `study.bisection.diameters_per_round` is set (default `study.workers`, else 1; under mpirun the number of ranks) |
| `--threads-per-case T` | solver threads per case (default max(1, cores / workers); under mpirun see [cluster](cluster.md)) |
| `--set KEY=VALUE` | override a study-file key (repeatable) |
| `--dry-run` | print the plan (BLE, workers, threads, the BLE diameter per point) and the first round's commands; run nothing |
| `--retry-failed` | rerun cases whose stored verdict is `failed` |
| `--progress-interval S` | seconds between progress lines on stderr (default 15) |

Exit status: 0 when every run decided, 1 when some run failed (the study is still complete),
2 for bad input (including another sphield-study already running on the directory, and a
directory that holds another study: another base case, `case_set`, resolution or timing, recorded
in `STUDY/case-definition.txt`, or another mode, velocities, angles or grid diameters, recorded
in `STUDY/sweep-definition.txt`; its curve would be replaced, so use a new output directory). The
bisection settings may change on a resume (a tighter tolerance refines the same points).
)md";

}  // namespace

std::string study_reference_markdown() {
  core::ReferenceLayout layout;
  layout.section_notes.emplace("study.ble", ble_note);
  layout.section_notes.emplace("study.overlay", overlay_note);
  layout.section_notes.emplace("study.search", search_note);
  std::string out(introduction);
  out += core::section_tables(study_keys(), layout);
  out += "\n";
  out += command_line;
  return out;
}

}  // namespace sphield::studies
