// "Provenance": the sphield builds that made the report's inputs, the inputs, date and command.
#include <fmt/format.h>

#include "core/build_info.hpp"
#include "reports/report_sections.hpp"
#include "reports/text_format.hpp"

namespace sphield::reports::detail {

namespace fs = std::filesystem;

namespace {

std::string joined(const std::set<std::string>& items) {
  std::string out;
  for (const auto& v : items) out += (out.empty() ? "" : ", ") + v;
  return out;
}

}  // namespace

std::optional<std::string> build_of(const nlohmann::json& j) {
  const auto version = json_string(j, {"sphield_version"});
  if (!version || version->empty()) return std::nullopt;
  const auto revision = json_string(j, {"git_revision"});
  return revision && !revision->empty() ? fmt::format("{} (git {})", *version, *revision)
                                        : *version;
}

void run_versions(const RunInputs& run, BuildVersions& versions) {
  if (run.summary) {
    if (auto v = build_of(*run.summary)) versions.solve.insert(*v);
  }
  if (run.post) {
    if (auto v = build_of(*run.post)) versions.post.insert(*v);
  }
}

void provenance_table(Context& ctx, const std::vector<std::pair<std::string, std::string>>& extra,
                      const BuildVersions& versions, bool study) {
  Table t;
  t.caption = "Provenance";
  t.header = {"item", "value"};
  t.rows.push_back({"report made by", fmt::format("sphield-report {} (git {})",
                                                  core::sphield_version(), core::git_revision())});
  if (study) {
    t.rows.push_back({"study run by", versions.study.empty()
                                          ? "- (study.json records no version)"
                                          : "sphield-study " + joined(versions.study)});
  }
  t.rows.push_back({"runs solved by", versions.solve.empty()
                                          ? "- (summary.json records no version)"
                                          : "sphield-solve " + joined(versions.solve)});
  t.rows.push_back({"runs post-processed by", versions.post.empty()
                                                  ? "- (post.json records no version)"
                                                  : "sphield-post " + joined(versions.post)});
  for (const auto& e : extra) t.rows.push_back({e.first, e.second});
  t.rows.push_back({"input", fs::absolute(ctx.options.input).lexically_normal().string()});
  t.rows.push_back({"date", utc_now()});
  if (!ctx.options.command_line.empty()) t.rows.push_back({"command", ctx.options.command_line});
  ctx.doc.table(t);
}

}  // namespace sphield::reports::detail
