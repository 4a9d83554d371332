// Error messages stay one line whatever the user wrote: a TOML multi-line string, a tab or a
// control character in a value is escaped where the message quotes it (found by bench/soak).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <string>

#include "core/case.hpp"
#include "core/input_error.hpp"

using namespace sphield::core;

TEST_CASE("one_line escapes control characters and keeps everything else", "[unit]") {
  CHECK(one_line("plain text, 2.5 mm") == "plain text, 2.5 mm");
  CHECK(one_line("multi\nline") == "multi\\nline");
  CHECK(one_line("a\tb\rc") == "a\\tb\\rc");
  CHECK(one_line(std::string("nul\0x", 5)) == "nul\\x00x");
  CHECK(one_line("\x7f") == "\\x7f");
  CHECK(one_line("µs é") == "µs é");  // UTF-8 passes unchanged
  CHECK(input_error_text("a\nb.toml", 3, "case.name", "x\ny", "bad\nreason") ==
        "a\\nb.toml:3: key 'case.name' = 'x\\ny': bad\\nreason");
}

TEST_CASE("a multi-line string value gives a one-line error", "[unit]") {
  const std::string toml = R"([case]
name = "multi"
dimension = """planar
axisymmetric"""
spacing = "0.5 mm"
end_time = "1 us"

[projectile]
material = "Al2017-T4"
diameter = """2
mm"""
velocity = "5 km/s"

[[layer]]
name = "rear_wall"
material = "Al6061-T6"
thickness = "2 mm"
width = "20 mm"
)";
  const char* materials = std::getenv("SPHIELD_MATERIALS");
  REQUIRE(materials != nullptr);
  try {
    (void)read_case_text(toml, "multi.toml", {}, materials);
    FAIL("the case was accepted");
  } catch (const InputError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find('\n') == std::string::npos);
    CHECK(what.find("planar\\naxisymmetric") != std::string::npos);
  }
  // The same through --set.
  try {
    (void)read_case_text(toml, "multi.toml", {"case.dimension=\"\"\"a\nb\"\"\""}, materials);
    FAIL("the override was accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find('\n') == std::string::npos);
  }
}
