// Builds the report: picks the kind (validation, study, single run), lets the sections fill the
// document (report_sections.hpp) and writes report.html and report.md.
#include "reports/report_builder.hpp"

#include <fstream>
#include <stdexcept>

#include "core/input_error.hpp"
#include "reports/html_writer.hpp"
#include "reports/markdown_writer.hpp"
#include "reports/report_context.hpp"
#include "reports/report_sections.hpp"
#include "reports/run_inputs.hpp"
#include "reports/study_inputs.hpp"
#include "reports/validation_report.hpp"

namespace sphield::reports {

namespace fs = std::filesystem;

namespace {

void write_text(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + file.string() + ": " +
                             ec.message());
}

}  // namespace

fs::path figures_directory_for(const fs::path& output_html) {
  const fs::path parent = output_html.parent_path();
  return parent / (output_html.stem().string() + "_files");
}

ReportResult build_report(const ReportOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(options.input, ec)) {
    throw core::InputError(options.input.string() +
                           ": no such directory (expected a study or run directory)");
  }
  const bool is_run = is_run_directory(options.input);
  const bool is_study = is_study_directory(options.input);
  const bool is_validation = is_validation_directory(options.input);
  if (!is_run && !is_study && !is_validation) {
    throw core::InputError(
        options.input.string() +
        ": neither a study directory (study.json, curve.csv, cases/), a run directory "
        "(summary.json, post.json, snapshots/) nor a validation directory (validation.json, "
        "shots/)");
  }
  detail::Context ctx{options, figures_directory_for(options.output_html), {}, {}, {}, {}, {}};
  fs::create_directories(ctx.figures_dir, ec);
  if (ec)
    throw std::runtime_error("cannot create " + ctx.figures_dir.string() + ": " + ec.message());
  if (is_validation && !is_run) {
    const ValidationReport v =
        validation_report(options.input, ctx.figures_dir, ctx.doc, ctx.figures);
    ctx.notices.insert(ctx.notices.end(), v.notices.begin(), v.notices.end());
    ctx.input_problems.insert(ctx.input_problems.end(), v.input_problems.begin(),
                              v.input_problems.end());
    ctx.missing_headline = v.missing_headline;
  } else if (is_study && !is_run) {
    detail::study_report(ctx, load_study(options.input, options.materials_dir));
  } else {
    detail::single_run_report(ctx, load_run(options.input));
  }
  ReportResult result;
  result.html = options.output_html;
  result.markdown =
      options.output_html.parent_path() / (options.output_html.stem().string() + ".md");
  result.figures_directory = ctx.figures_dir;
  write_text(result.html, to_html(ctx.doc));
  const fs::path md_dir =
      result.markdown.parent_path().empty() ? fs::path(".") : result.markdown.parent_path();
  write_text(result.markdown, to_markdown(ctx.doc, md_dir));
  result.figures = ctx.figures;
  result.notices = ctx.notices;
  result.input_problems = ctx.input_problems;
  result.missing_headline = ctx.missing_headline;
  return result;
}

}  // namespace sphield::reports
