// sphield-gen-docs case-reference > docs/case-reference.md
// sphield-gen-docs study-reference > docs/study-reference.md
// sphield-gen-docs material-reference > docs/material-reference.md
// Prints a generated page of the user guide (docs/) on stdout, written from the key declarations
// of the readers (core/parameters.hpp). The test sphield-tests-docs compares the committed files
// with this output. Exit status: 0 done, 2 a bad command line, 1 the output could not be written.
#include <iostream>
#include <map>
#include <string>

#include "core/case_reference.hpp"
#include "core/cli_main.hpp"
#include "solver/materials/material_keys.hpp"
#include "studies/study_keys.hpp"

int main(int argc, char** argv) {
  const std::map<std::string, std::string (*)()> pages = {
      {"case-reference", &sphield::core::case_reference_markdown},
      {"study-reference", &sphield::studies::study_reference_markdown},
      {"material-reference", &sphield::solver::material_reference_markdown},
  };
  CLI::App app{
      "sphield-gen-docs: prints a generated page of the user guide (docs/PAGE.md), written "
      "from the key declarations of the case, study and material readers.",
      "sphield-gen-docs"};
  sphield::core::add_version_flag(app);
  std::string page;
  app.add_option("PAGE", page, "case-reference | study-reference | material-reference")
      ->required()
      ->check(CLI::IsMember({"case-reference", "study-reference", "material-reference"}));
  return sphield::core::run_main(app, argc, argv, [&] {
    std::cout << pages.at(page)();
    std::cout.flush();
    return std::cout ? 0 : 1;
  });
}
