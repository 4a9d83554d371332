// docs/case-reference.md from case_keys() (see case_reference.hpp). The text around the tables
// is written here; everything in the tables comes from the declarations (core/key_reference.hpp).
#include "core/case_reference.hpp"

#include <string_view>

#include "core/case.hpp"
#include "core/key_reference.hpp"

namespace sphield::core {
namespace {

constexpr std::string_view introduction = R"(# Case-file reference

<!-- Generated from sphield::core::case_keys() (core/case_keys.cpp) by
     sphield-gen-docs: do not edit by hand. After changing a declaration run
       build/bin/sphield-gen-docs case-reference > docs/case-reference.md
     (the unit test sphield-tests-docs fails while this file and the declarations differ). -->

A case file is TOML and describes one impact: the run (`[case]`), the threat (`[projectile]`),
the shield's layers front to back (`[[layer]]`, one table per layer; the last is the rear
wall), and optionally the solver and output settings. `sphield-layout` and `sphield-solve` read
it; `sphield-study` reads a base case and overrides the projectile per run. Example cases are in
`cases/` (see `cases/README.md`).

- **Quantities** are strings with a unit, `thickness = "2.5 mm"`, converted to SI on reading;
  the spellings accepted for each kind are listed at the end. Numbers, integers and booleans
  are plain TOML values (`cfl = 0.3`, `vtk = false`); strings are quoted.
- **Unknown keys are errors**, as are a wrong type, a unit of the wrong kind, a value out of
  range or not among the choices: the program stops with one line
  `error: FILE:LINE: key 'layer[2].thickness' = '-1 mm': must be > 0` and exit status 2.
- **Defaults**: a key with a default may be left out. *none* means the key has no default: it
  is required, or, where the description says so, required only with some other setting (and
  rejected without it). The resolved case (written into every layout and snapshot as
  `case_toml`) records every omitted key with its default.
- **Overrides**: every binary that reads a case takes `--set KEY=VALUE` (repeatable), applied
  after the file and checked like it. KEY is the TOML path; layers are numbered from 1:
  `--set projectile.diameter="4 mm" --set layer.2.thickness="3 mm" --set solver.cfl=0.2`.
  On a shell, quote the whole assignment when the value has spaces.
- Frame: layers are stacked along the last axis (y in 2-D, z in 3-D), the first layer's front
  face at 0; in axisymmetric runs x is the radius. See `geometry/README.md`.

)";

}  // namespace

std::string case_reference_markdown() {
  std::string out(introduction);
  out += section_tables(case_key_table(), ReferenceLayout{});
  out +=
      "\n## Units\n\nQuantity strings are `\"<number> <unit>\"`, e.g. `\"1.5 km/s\"`, `\"6.5e3 "
      "m/s\"`. Case, study and material files share this parser; the kinds and their "
      "spellings:\n\n";
  out += units_table();
  return out;
}

}  // namespace sphield::core
