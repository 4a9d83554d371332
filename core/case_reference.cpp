// docs/case-reference.md from case_keys() (see case_reference.hpp). The text around the tables
// is written here; everything in the tables comes from the declarations.
#include "core/case_reference.hpp"

#include <fmt/format.h>

#include <string_view>
#include <vector>

#include "core/case.hpp"
#include "core/units.hpp"

namespace sphield::core {
namespace {

// A Markdown table cell: '|' would end the cell.
std::string cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string code(std::string_view text) {
  if (text.empty()) return "";
  std::string out = "`";
  out += cell(text);
  out += '`';
  return out;
}

bool is_section(const KeyDeclaration& key) {
  return key.type == "table" || key.type == "array of tables";
}

// "layer" holds the keys "layer[].…"; the other sections hold "name.…".
std::string key_prefix(const KeyDeclaration& section) {
  std::string out = section.path;
  out.append(section.type == "array of tables" ? "[]." : ".");
  return out;
}

std::string heading(const KeyDeclaration& section) {
  const bool array = section.type == "array of tables";
  std::string out = array ? "[[" : "[";
  out.append(section.path).append(array ? "]]" : "]");
  return out;
}

std::string unit_text(const KeyDeclaration& key) {
  if (key.type != "quantity") return "";
  return fmt::format("{} ({})", to_string(key.kind), si_unit(key.kind));
}

std::string default_text(const KeyDeclaration& key) {
  if (is_section(key)) return key.default_value.empty() ? "required" : "optional";
  return key.default_value.empty() ? "*none*" : code(key.default_value);
}

// Choices of a string key as `a`, `b`; a numeric range as written in the declaration.
std::string range_text(const KeyDeclaration& key) {
  if (key.type != "string") return code(key.range);
  std::string out;
  std::string_view rest = key.range;
  while (!rest.empty()) {
    const auto bar = rest.find('|');
    out += (out.empty() ? "" : ", ") + code(rest.substr(0, bar));
    rest = bar == std::string_view::npos ? std::string_view{} : rest.substr(bar + 1);
  }
  return out;
}

std::string key_table(const std::vector<const KeyDeclaration*>& keys) {
  std::string out =
      "| key | type | unit | default | range | description |\n"
      "| --- | --- | --- | --- | --- | --- |\n";
  for (const KeyDeclaration* key : keys) {
    out +=
        fmt::format("| {} | {} | {} | {} | {} | {} |\n", code(key->path), key->type,
                    unit_text(*key), default_text(*key), range_text(*key), cell(key->description));
  }
  return out;
}

// Every kind of quantity (case, study and material files share the one parser).
std::string units_table() {
  constexpr QuantityKind kinds[] = {QuantityKind::length,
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
                                    QuantityKind::inverse_temperature};
  std::string out = "| kind | SI unit | spellings accepted |\n| --- | --- | --- |\n";
  for (const QuantityKind kind : kinds) {
    std::string spellings;
    for (const auto unit : allowed_units(kind))
      spellings += (spellings.empty() ? "" : ", ") + code(unit);
    out += fmt::format("| {} | {} | {} |\n", to_string(kind), code(si_unit(kind)), spellings);
  }
  return out;
}

constexpr std::string_view introduction = R"(# Case-file reference

<!-- Generated from sphield::core::case_keys() (core/case_reader.cpp) by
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
  std::vector<const KeyDeclaration*> sections;
  for (const auto& key : case_keys()) {
    if (is_section(key)) sections.push_back(&key);
  }
  std::string out(introduction);
  out += "## Sections\n\n" + key_table(sections);
  for (const KeyDeclaration* section : sections) {
    std::vector<const KeyDeclaration*> keys;
    for (const auto& key : case_keys()) {
      if (!is_section(key) && key.path.starts_with(key_prefix(*section))) keys.push_back(&key);
    }
    out += fmt::format(
        "\n## {}\n\n{} {}\n\n", heading(*section), section->description,
        section->default_value.empty() ? "The table is required." : "The table may be left out.");
    out += key_table(keys);
  }
  out +=
      "\n## Units\n\nQuantity strings are `\"<number> <unit>\"`, e.g. `\"1.5 km/s\"`, `\"6.5e3 "
      "m/s\"`. Case, study "
      "and material files share this parser; the kinds and their spellings:\n\n";
  out += units_table();
  return out;
}

}  // namespace sphield::core
