// The report being built and the text helpers of its sections.
#include "reports/report_context.hpp"

#include <fmt/format.h>

#include <cctype>

#include "reports/display.hpp"
#include "reports/png_info.hpp"
#include "reports/run_inputs.hpp"
#include "reports/text_format.hpp"

namespace sphield::reports::detail {

using nlohmann::json;

void Context::notice(const std::string& text) {
  doc.notice(text);
  notices.push_back(text);
}

void Context::input_problem(const std::string& text) {
  notice(text);
  input_problems.push_back(text);
}

void Context::add_figure(const Figure& f) {
  const auto size = png_size(f.png);
  if (!size) {
    notice(fmt::format("Figure '{}' was not written ({} is missing or not a PNG).", f.id,
                       f.png.filename().string()));
    return;
  }
  if (size->width != f.width || size->height != f.height) {
    notice(fmt::format("Figure '{}' has {}x{} pixels instead of {}x{}; it is shown as it is.", f.id,
                       size->width, size->height, f.width, f.height));
  }
  doc.figure(f);
  figures.push_back(f);
  if (options.progress)
    options.progress(fmt::format("figure {} ({}x{})", f.png.string(), f.width, f.height));
}

bool Context::can_render() const { return options.render_particles && display_available(); }

std::string Context::no_render_reason() const {
  if (!options.render_particles)
    return options.no_render_reason.empty() ? "rendering was switched off (--no-render)"
                                            : options.no_render_reason;
  return options.no_render_reason.empty() ? "no X display (DISPLAY is unset)"
                                          : options.no_render_reason;
}

std::string safe_id(const std::string& text) {
  std::string out;
  for (char c : text) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return out;
}

std::string verdict_text(const std::optional<studies::Verdict>& verdict, std::string_view none) {
  if (!verdict) return std::string(none);
  switch (*verdict) {
    case studies::Verdict::perforated:
      return "perforated";
    case studies::Verdict::not_perforated:
      return "not perforated";
    case studies::Verdict::failed:
      return "run failed";
  }
  return std::string(none);
}

std::string mode_text(const std::string& mode) {
  if (mode == "detached_spall") return "detached spall";
  return mode.empty() ? "-" : mode;
}

std::string mm(double m) { return fmt::format("{:.4g} mm", m * 1e3); }
std::string km_s(double v) { return fmt::format("{:.4g} km/s", v * 1e-3); }

std::string format_time_us(double t) { return fmt::format("t = {:.3g} µs", t * 1e6); }

double damage_threshold_of(const ReportOptions& options, const std::optional<json>& post) {
  if (options.damage_threshold) return *options.damage_threshold;
  if (post) {
    if (auto t = json_number(*post, {"thresholds", "damage_threshold"})) return *t;
  }
  return default_damage_threshold;
}

}  // namespace sphield::reports::detail
