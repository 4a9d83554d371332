// Fuzz target: the case reader (TOML -> Case), from text in memory. Lines "#set KEY=VALUE"
// (TOML comments, so the text stays a case file) are also applied as --set overrides.
// Promise checked besides "InputError or success": the resolved case text a layout stores
// (Case::resolved_toml) reads back to a case, as sphield-post and sphield-report read it.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "core/input_error.hpp"
#include "fuzz_support.hpp"

namespace core = sphield::core;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("#set ", 0) == 0) overrides.push_back(line.substr(5));
  }
  const auto materials = sphield::fuzz::source_dir / "materials";
  core::Case c;
  try {
    c = core::read_case_text(text, "fuzz.toml", overrides, materials);
  } catch (const core::InputError&) {
    return 0;
  }
  try {
    (void)core::read_case_text(c.resolved_toml, "fuzz.toml (resolved)", {}, materials);
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    sphield::fuzz::broken("the resolved case text does not read back");
  }
  return 0;
}
