// The one declaration mechanism of case, study and material files (core/parameters.hpp): a key
// table, and a reader that takes each key's kind, default and range from its declaration.
#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>

#include "core/input_error.hpp"
#include "core/parameters.hpp"
#include "core/toml_reader.hpp"

namespace core = sphield::core;
using Catch::Matchers::Contains;

namespace {

using Kind = core::QuantityKind;

const core::KeyTable& keys() {
  static const core::KeyTable table(
      "test", {{"run", Kind::dimensionless, "table", "", "", "The run."},
               {"extra", Kind::dimensionless, "table", "{}", "", "Optional."},
               {"run.size", Kind::length, "quantity", "2 mm", "> 0", "A length."},
               {"run.angle", Kind::angle, "quantity", "0 deg", "[0 deg, 90 deg)", "An angle."},
               {"run.factor", Kind::dimensionless, "number", "1.5", "[1, 2]", "A factor."},
               {"run.count", Kind::dimensionless, "integer", "3", "[1, 4096]", "A count."},
               {"run.flag", Kind::dimensionless, "bool", "true", "", "A flag."},
               {"run.shape", Kind::dimensionless, "string", "sphere", "sphere|cube", "A shape."},
               {"run.length", Kind::length, "quantity", "", "> 0", "Cubes only."}});
  return table;
}

toml::table parse(const std::string& text) { return core::parse_toml_text(text, "t.toml"); }

}  // namespace

TEST_CASE("a declared key is read with its declared default, kind and range", "[unit]") {
  const toml::table root = parse("[run]\nangle = \"30 deg\"\n");
  core::DeclaredReader top(keys(), root, "t.toml", "", "");
  REQUIRE(top.table("run") != nullptr);
  CHECK(top.table("extra") == nullptr);  // default "{}": optional
  core::DeclaredReader r(keys(), *root["run"].as_table(), "t.toml", "run", "run");
  CHECK(r.quantity("size") == Approx(2e-3));
  CHECK(r.quantity("angle") == Approx(30.0 * 3.14159265358979 / 180.0));
  CHECK(r.number("factor") == 1.5);
  CHECK(r.integer("count") == 3);
  CHECK(r.boolean("flag"));
  CHECK(r.string("shape") == "sphere");
  CHECK_THROWS_WITH(r.quantity("length"),
                    Contains("t.toml:1: key 'run.length': missing required key"));
}

TEST_CASE("a value outside its declared range or choices names file, line, key and value",
          "[unit]") {
  const auto error = [](const std::string& text, const auto& read) {
    const toml::table root = parse("[run]\n" + text + "\n");
    core::DeclaredReader r(keys(), *root["run"].as_table(), "t.toml", "run", "run");
    try {
      read(r);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error("size = \"-1 mm\"", [](auto& r) { (void)r.quantity("size"); }) ==
        "t.toml:2: key 'run.size' = '-1 mm': must be > 0");
  CHECK(error("angle = \"90 deg\"", [](auto& r) { (void)r.quantity("angle"); }) ==
        "t.toml:2: key 'run.angle' = '90 deg': must be in [0 deg, 90 deg)");
  CHECK(error("count = 0", [](auto& r) { (void)r.integer("count"); }) ==
        "t.toml:2: key 'run.count' = '0': must be in [1, 4096]");
  CHECK(error("shape = \"cone\"", [](auto& r) { (void)r.string("shape"); }) ==
        "t.toml:2: key 'run.shape' = 'cone': must be one of sphere, cube");
  CHECK(error("size = \"2 s\"", [](auto& r) {
          (void)r.quantity("size");
        }).find("key 'run.size' = '2 s'") != std::string::npos);
  // A range the caller checks itself (a rule between keys) is skipped on request.
  CHECK(error("factor = 3.0", [](auto& r) { (void)r.number("factor", false); }).empty());
  CHECK(error("length = \"1 mm\"", [](auto& r) { r.reject_unless("length", false, "cubes"); }) ==
        "t.toml:2: key 'run.length' = '1 mm': only used with cubes");
}

TEST_CASE("keys a section does not declare are refused at once, with the closest one", "[unit]") {
  const toml::table root = parse("[run]\nsize = \"1 mm\"\nsiez = \"2 mm\"\n");
  CHECK_THROWS_WITH(
      core::DeclaredReader(keys(), *root["run"].as_table(), "t.toml", "run", "run"),
      Contains("t.toml:3: key 'run.siez' = '2 mm': unknown key; did you mean 'size'?") &&
          Contains("(known here: angle, count, factor, flag, length, shape, size)"));
}

TEST_CASE("a misdeclared or undeclared key is a programming error, not an input error", "[unit]") {
  CHECK_THROWS_AS(core::KeyTable("twice", {{"a", Kind::dimensionless, "bool", "", "", "A."},
                                           {"a", Kind::dimensionless, "bool", "", "", "A."}}),
                  std::logic_error);
  const toml::table root = parse("[run]\n");
  core::DeclaredReader r(keys(), *root["run"].as_table(), "t.toml", "run", "run");
  CHECK_THROWS_AS(r.number("size"), std::logic_error);     // declared as a quantity
  CHECK_THROWS_AS(r.number("missing"), std::logic_error);  // not declared
  CHECK(core::section_of("study.bisection.max_runs") == "study.bisection");
  CHECK(core::leaf_of("study.bisection.max_runs") == "max_runs");
  CHECK(core::range_reason(keys().at("run.size")) == "must be > 0");
}
