#include "reports/markdown_writer.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "reports/text_format.hpp"

namespace sphield::reports {

namespace {

std::string table_markdown(const Table& t) {
  std::string out;
  if (!t.caption.empty()) out += "**" + markdown_escape(t.caption) + "**\n\n";
  out += "|";
  for (const auto& h : t.header) out.append(" ").append(markdown_escape(h)).append(" |");
  out += "\n|";
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const bool numeric = c < t.numeric.size() && t.numeric[c];
    out += numeric ? " ---: |" : " --- |";
  }
  out += "\n";
  for (const auto& row : t.rows) {
    out += "|";
    for (const auto& cell : row) out.append(" ").append(markdown_escape(cell)).append(" |");
    out += "\n";
  }
  return out + "\n";
}

}  // namespace

std::string to_markdown(const Document& document, const std::filesystem::path& markdown_directory) {
  std::string out = "# " + markdown_escape(document.title) + "\n\n";
  int figure_number = 0;
  for (const auto& block : document.blocks) {
    if (const auto* h = std::get_if<Heading>(&block)) {
      out += std::string(static_cast<std::size_t>(std::clamp(h->level, 1, 6)), '#') + " " +
             markdown_escape(h->text) + "\n\n";
    } else if (const auto* p = std::get_if<Paragraph>(&block)) {
      out += markdown_escape(p->text) + "\n\n";
    } else if (const auto* n = std::get_if<Notice>(&block)) {
      out += "> **Note:** " + markdown_escape(n->text) + "\n\n";
    } else if (const auto* l = std::get_if<BulletList>(&block)) {
      for (const auto& item : l->items) out += "- " + markdown_escape(item) + "\n";
      out += "\n";
    } else if (const auto* t = std::get_if<Table>(&block)) {
      out += table_markdown(*t);
    } else if (const auto* f = std::get_if<Figure>(&block)) {
      ++figure_number;
      const std::string path = f->png.lexically_proximate(markdown_directory).generic_string();
      out += fmt::format("![Figure {}]({})\n\n*Figure {}.* {}\n\n", figure_number, path,
                         figure_number, markdown_escape(f->caption));
    } else if (const auto* pre = std::get_if<Preformatted>(&block)) {
      out += "```\n" + pre->text + (pre->text.ends_with('\n') ? "" : "\n") + "```\n\n";
    }
  }
  return out;
}

}  // namespace sphield::reports
