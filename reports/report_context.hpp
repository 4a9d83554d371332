#pragma once
// The report being built (report_builder.cpp assembles it, one report_*.cpp per section):
// the document, the figures folder, what was left out, and the small text helpers every section
// uses. Internal to sphield::reports.
#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "reports/document.hpp"
#include "reports/report_builder.hpp"
#include "studies/ballistic_search.hpp"

namespace sphield::reports::detail {

inline constexpr double rad_to_deg = 180.0 / std::numbers::pi;
inline constexpr double default_damage_threshold = 0.9;

/// The report being built: the document, the figures folder and what was left out.
struct Context {
  const ReportOptions& options;
  std::filesystem::path figures_dir;
  Document doc;
  std::vector<std::string> notices;
  std::vector<Figure> figures;
  std::vector<std::string> input_problems;  // the notices about missing or unreadable inputs
  std::string missing_headline;             // why the verdict / curve could not be given

  void notice(const std::string& text);
  /// A notice about an input that is missing or cannot be read (also said on stderr).
  void input_problem(const std::string& text);
  /// Adds a figure after checking its PNG is there with the size it was drawn at.
  void add_figure(const Figure& f);
  [[nodiscard]] bool can_render() const;
  [[nodiscard]] std::string no_render_reason() const;
};

/// The text with every character other than a letter, a digit or '-' replaced by '_'.
[[nodiscard]] std::string safe_id(const std::string& text);
/// A run's verdict as the report writes it ("perforated", "not perforated", "run failed");
/// `none` for a run without one (unfinished, or a single run without post.json).
[[nodiscard]] std::string verdict_text(const std::optional<studies::Verdict>& verdict,
                                       std::string_view none);
/// A failure mode as the report writes it ("detached spall"; "-" for none given).
[[nodiscard]] std::string mode_text(const std::string& mode);
[[nodiscard]] std::string mm(double m);
[[nodiscard]] std::string km_s(double v);
[[nodiscard]] std::string format_time_us(double t);
/// The damage threshold of the figures: the option, else post.json's, else 0.9.
[[nodiscard]] double damage_threshold_of(const ReportOptions& options,
                                         const std::optional<nlohmann::json>& post);

}  // namespace sphield::reports::detail
