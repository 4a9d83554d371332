// Fuzz target: the material library's reader (materials/<NAME>.toml -> a material model, each
// model reading its own sections) and the layout's density lookup. The input is written as
// fuzz-materials/Fuzz.toml in a scratch folder; a material that reads is read again with each
// model override and a layup angle, as a case can ask.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/input_error.hpp"
#include "core/material_density.hpp"
#include "fuzz_support.hpp"
#include "solver/materials/material_library.hpp"

namespace core = sphield::core;
namespace sol = sphield::solver;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto dir = sphield::fuzz::scratch() / "fuzz-materials";
  sphield::fuzz::write_file(dir / "Fuzz.toml",
                            std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    (void)core::material_density(dir, "Fuzz");
  } catch (const core::InputError&) {
  }
  try {
    (void)sol::load_material(dir, "Fuzz");
  } catch (const core::InputError&) {
    return 0;
  }
  for (const char* model : {"elastic_plastic", "hydro"}) {
    sol::MaterialOptions options;
    options.layup_angle_rad = 0.5;
    options.metal_model_override = model;
    try {
      (void)sol::load_material(dir, "Fuzz", options);
    } catch (const core::InputError&) {
    }
  }
  return 0;
}
