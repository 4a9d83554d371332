#pragma once
// The report of a validation directory (sphield-validate's VAL/): how often the simulation's
// verdict was right on real test shots, beside the BLE's on the same shots.
//   summary        shots planned / finished / skipped, share right of simulation and BLE
//   confusion      the two confusion matrices (positive = rear wall failed)
//   by series, by velocity regime   share right of each
//   figure         validation.png/.svg: d / d_c(BLE) vs velocity, each shot marked by test
//                  result and by right / wrong (plots.hpp, plot_validation)
//   shots          one row per shot; skipped shots with the reason; provenance
// Input: VAL/validation.json (studies/validation.hpp). Nothing else is read.
#include <filesystem>
#include <string>
#include <vector>

#include "reports/document.hpp"

namespace sphield::reports {

/// A directory holding validation.json and shots/.
[[nodiscard]] bool is_validation_directory(const std::filesystem::path& dir);

struct ValidationReport {
  std::vector<std::string> notices;         // what the reader must know (pending shots, ...)
  std::vector<std::string> input_problems;  // those about missing or unreadable inputs
  std::string missing_headline;             // why no share right can be given, if it cannot
};

/// Appends the validation's sections to doc and writes its figure into figures_dir (listed in
/// figures). An unreadable validation.json is an input problem with no headline, not a throw.
ValidationReport validation_report(const std::filesystem::path& dir,
                                   const std::filesystem::path& figures_dir, Document& doc,
                                   std::vector<Figure>& figures);

}  // namespace sphield::reports
