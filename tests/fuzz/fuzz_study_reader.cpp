// Fuzz target: the study reader (study file -> StudyDefinition, with its base case read for
// every velocity and angle). The input is written as studies/examples/fuzz.toml in a scratch
// folder whose cases/ and materials/ are the source tree's, so a shipped study's
// case = "../../cases/whipple-c93.toml" resolves.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/input_error.hpp"
#include "fuzz_support.hpp"
#include "studies/study_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = sphield::fuzz::scratch() / "studies" / "examples" / "fuzz.toml";
  sphield::fuzz::write_file(file, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const sphield::studies::StudyDefinition s = sphield::studies::read_study(file);
    // What a resumed study compares must be computable for any study that reads.
    (void)s.case_definition();
    (void)s.sweep_definition();
  } catch (const sphield::core::InputError&) {
  }
  return 0;
}
