// The generated references of the user guide against their declarations:
//  - docs/study-reference.md and docs/material-reference.md are exactly what sphield-gen-docs
//    prints from study_keys() and the material key tables;
//  - the material reader accepts, in every section of every model, exactly the declared keys
//    (observed as in test_user_guide.cpp: a probe key put into each section draws the reader's
//    "unknown key ... (known here: a, b, c)" error, which names every key it accepts there).
#include <toml++/toml.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "core/parameters.hpp"
#include "solver/materials/material_keys.hpp"
#include "solver/materials/material_library.hpp"
#include "studies/study_keys.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path source_dir = SPHIELD_SOURCE_DIR;
constexpr const char* probe_key = "zz_probe_key";

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  REQUIRE(in.good());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A scratch materials folder holding one probe file.
class MaterialFolder {
 public:
  MaterialFolder()
      : root_(fs::temp_directory_path() / ("sphield-material-keys-" + std::to_string(getpid()))) {
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  ~MaterialFolder() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  MaterialFolder(const MaterialFolder&) = delete;
  MaterialFolder& operator=(const MaterialFolder&) = delete;

  // "" when the material loads, else the reader's message.
  std::string error(const toml::table& material, const std::string& model_override = "") const {
    std::ofstream(root_ / "Probe.toml") << material << '\n';
    sphield::solver::MaterialOptions options;
    options.metal_model_override = model_override;
    try {
      (void)sphield::solver::load_material(root_, "Probe", options);
    } catch (const sphield::core::InputError& e) {
      return e.what();
    }
    return "";
  }

 private:
  fs::path root_;
};

// The key names in "(known here: a, b, c)" of an unknown-key error about the probe key.
std::set<std::string> known_keys(const std::string& message, const std::string& section) {
  INFO("reader's message: " << message);
  REQUIRE(message.find("key '" + section + "." + probe_key + "'") != std::string::npos);
  const std::string marker = "(known here: ";
  const auto start = message.find(marker);
  REQUIRE(start != std::string::npos);
  const auto end = message.rfind(')');
  std::set<std::string> keys;
  std::istringstream list(message.substr(start + marker.size(), end - start - marker.size()));
  std::string name;
  while (std::getline(list, name, ',')) keys.insert(name.substr(name.find_first_not_of(' ')));
  return keys;
}

std::set<std::string> declared_leaves(const sphield::core::KeyTable& keys,
                                      const std::string& section) {
  std::set<std::string> leaves;
  for (const auto* key : keys.in_section(section)) leaves.insert(sphield::core::leaf_of(key->path));
  return leaves;
}

// Probes every section the model reads in a shipped material file.
void check_model_keys(const std::string& material, const std::string& model_override,
                      const sphield::core::KeyTable& model_keys,
                      const std::vector<std::string>& read_sections) {
  const MaterialFolder folder;
  const toml::table shipped =
      toml::parse_file((source_dir / "materials" / (material + ".toml")).string());
  REQUIRE(folder.error(shipped, model_override).empty());
  for (const std::string& section : read_sections) {
    INFO(material << " as " << (model_override.empty() ? "its own model" : model_override)
                  << ", section [" << section << "]");
    toml::table probed = shipped;
    probed[section].as_table()->insert(probe_key, 1);
    const bool common = section == "material" || section == "eos";
    const auto& keys = common ? sphield::solver::material_common_keys() : model_keys;
    CHECK(known_keys(folder.error(probed, model_override), section) ==
          declared_leaves(keys, section));
  }
}

}  // namespace

TEST_CASE("docs/study-reference.md is the one generated from study_keys()", "[unit][docs]") {
  const std::string committed = read_text(source_dir / "docs" / "study-reference.md");
  INFO(
      "docs/study-reference.md is out of date: run "
      "build/bin/sphield-gen-docs study-reference > docs/study-reference.md");
  CHECK(committed == sphield::studies::study_reference_markdown());
}

TEST_CASE("docs/material-reference.md is the one generated from the material keys",
          "[unit][docs]") {
  const std::string committed = read_text(source_dir / "docs" / "material-reference.md");
  INFO(
      "docs/material-reference.md is out of date: run "
      "build/bin/sphield-gen-docs material-reference > docs/material-reference.md");
  CHECK(committed == sphield::solver::material_reference_markdown());
}

TEST_CASE("the material reader accepts exactly the declared keys of each model", "[unit][docs]") {
  using namespace sphield::solver;
  check_model_keys(
      "Al6061-T6", "", metal_damage_keys(),
      {"material", "eos", "elastic", "plastic", "viscoplastic", "damage", "thermal", "failure"});
  check_model_keys("Al6061-T6", "elastic_plastic", elastic_plastic_keys(),
                   {"material", "eos", "elastic", "plastic", "failure"});
  check_model_keys("CFRP-AS4-3501-6", "", composite_damage_keys(),
                   {"material", "eos", "elastic", "laminate", "strength", "damage", "dissipation",
                    "failure", "thermal"});
}

TEST_CASE("a material file's sections are the declared sections of its model", "[unit][docs]") {
  using namespace sphield::solver;
  const MaterialFolder folder;
  toml::table cfrp = toml::parse_file((source_dir / "materials" / "CFRP-AS4-3501-6.toml").string());
  cfrp.insert("viscoplastic", toml::table{{"viscosity", "30 Pa*s"}});
  const std::string e = folder.error(cfrp);
  CHECK(e.find("unknown section for model \"composite_damage\"") != std::string::npos);
  CHECK(e.find("laminate") != std::string::npos);
  CHECK(model_sections("metal_damage") == std::vector<std::string>{"material", "eos", "elastic",
                                                                   "plastic", "viscoplastic",
                                                                   "damage", "thermal", "failure"});
  // A missing section names the keys the model requires there, from the declarations.
  toml::table metal = toml::parse_file((source_dir / "materials" / "Al6061-T6.toml").string());
  metal.erase("thermal");
  CHECK(folder.error(metal).find("missing section [thermal] (specific_heat, thermal_conductivity, "
                                 "volume_expansion)") != std::string::npos);
}

TEST_CASE("[eos] keys of one equation of state are refused with the other", "[unit][docs]") {
  const MaterialFolder folder;
  toml::table metal = toml::parse_file((source_dir / "materials" / "Al6061-T6.toml").string());
  metal["eos"].as_table()->insert("gamma", 1.4);
  CHECK(folder.error(metal).find("key 'eos.gamma' = '1.4': only used with type = \"ideal_gas\"") !=
        std::string::npos);
  toml::table gas;
  gas.insert("material", toml::table{{"model", "hydro"}, {"density", "1 kg/m^3"}});
  gas.insert("eos", toml::table{{"type", "ideal_gas"}, {"gamma", 1.4}});
  CHECK(folder.error(gas).empty());
  gas["eos"].as_table()->insert("sound_speed", "1 km/s");
  CHECK(folder.error(gas).find("key 'eos.sound_speed' = '1 km/s': only used with type = "
                               "\"mie_gruneisen\"") != std::string::npos);
}

TEST_CASE("every declared material default parses for its kind", "[unit][docs]") {
  using namespace sphield::solver;
  for (const auto* keys : {&material_common_keys(), &elastic_plastic_keys(), &metal_damage_keys(),
                           &composite_damage_keys()}) {
    for (const auto& key : keys->keys()) {
      INFO(key.path << " = " << key.default_value);
      CHECK_FALSE(key.description.empty());
      if (key.type != "quantity" || key.default_value.empty() || key.default_value == "not read") {
        continue;
      }
      const double value = sphield::core::parse_quantity(key.default_value, key.kind);
      CHECK(sphield::core::parse_range(key).contains(value));
    }
  }
}
