// docs/material-reference.md from the material key tables (see material_keys.hpp). The prose
// around the tables is written here; everything in the tables comes from the declarations.
#include <string_view>

#include "core/key_reference.hpp"
#include "solver/materials/material_keys.hpp"

namespace sphield::solver {
namespace {

constexpr std::string_view introduction = R"md(# Material-file reference

<!-- Generated from the key tables of solver/materials/material_keys.cpp by sphield-gen-docs:
     do not edit by hand. After changing a declaration run
       build/bin/sphield-gen-docs material-reference > docs/material-reference.md
     (the unit test sphield-tests-docs fails while this file and the declarations differ). -->

A material file is TOML, `materials/<NAME>.toml`, chosen by name from a case
(`material = "Al6061-T6"`). `[material]` and `[eos]` are read for every model; `[material].model`
decides which other sections the file has and how they are read. The library's files, their
constants and the calibrations behind them are described in [materials](materials.md) and
`materials/README.md`; the equations each model implements (the seed's numbering) are stated in
its header in `solver/materials/`.

- **Quantities** are strings with a unit (`"27.6 GPa"`, `"4.4e-5 1/(Pa*s)"`), with the unit
  spellings of the [case reference](case-reference.md#units); dimensionless constants are plain
  numbers.
- **Unknown sections and keys are errors**, and so are a missing section or key, a unit of the
  wrong kind and a value out of range: one line
  `error: FILE:LINE: key 'damage.nucleation_rate' = '-1 1/(Pa*s)': must be >= 0`, exit status 2.
- `source`, `notes` (every section) and `description` (`[material]`) are free text; every
  constant's `source` should say where it came from or how it was calibrated.
- A key whose default is `not read` is another model's key, accepted so that one file runs
  either model (every `metal_damage` file also runs as `elastic_plastic`, with the case's
  `solver.material_model`).
- *none* in the default column: the key has no default (required, or required only with the
  setting its description names).

)md";

struct ModelPage {
  const char* heading;
  const char* text;
  const core::KeyTable& (*keys)();
};

}  // namespace

std::string material_reference_markdown() {
  std::string out(introduction);
  core::ReferenceLayout common;
  common.sections_heading = "Sections of every model";
  out += core::section_tables(material_common_keys(), common);
  const ModelPage models[] = {
      {"model = \"hydro\" and \"elastic_plastic\"",
       "`hydro` reads only `[material]` and `[eos]` (no strength); `elastic_plastic` is an "
       "elastic-perfectly-plastic solid with a tension cutoff "
       "(`solver/materials/elastic_plastic.hpp`).",
       &elastic_plastic_keys},
      {"model = \"metal_damage\"",
       "The seed's damageable thermo-elasto-viscoplastic metal, section 2.1, eqs (1)-(8) "
       "(`solver/materials/metal_damage.hpp`).",
       &metal_damage_keys},
      {"model = \"composite_damage\"",
       "The seed's orthotropic damaging composite, section 2.2, eqs (9)-(16), a stacking "
       "homogenised into one equivalent medium (`solver/materials/composite_damage.hpp`).",
       &composite_damage_keys},
  };
  for (const ModelPage& model : models) {
    core::ReferenceLayout layout;
    layout.heading_level = 3;
    layout.sections_table = false;
    out += "\n## " + std::string(model.heading) + "\n\n" + model.text + "\n\n";
    out += core::section_tables(model.keys(), layout);
  }
  return out;
}

}  // namespace sphield::solver
