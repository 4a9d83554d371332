#include "reports/html_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "reports/text_format.hpp"

namespace sphield::reports {

namespace {

std::optional<std::string> read_binary(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr const char* style =
    R"(body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;max-width:1250px;margin:1.5em auto;padding:0 1em;color:#1d1d1d;line-height:1.45}
h1{border-bottom:2px solid #335;padding-bottom:.2em}h2{border-bottom:1px solid #bbb;margin-top:2em}
table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.9em}
th,td{border:1px solid #c8c8c8;padding:.25em .55em;vertical-align:top}th{background:#eef1f6}
td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
caption{caption-side:top;text-align:left;font-weight:bold;padding:.3em 0}
figure{margin:1.2em 0}figure img,figure svg{max-width:100%;height:auto;border:1px solid #ddd}
figcaption{font-size:.92em;color:#333;margin-top:.3em}
.notice{background:#fff4d6;border-left:4px solid #e0a000;padding:.45em .8em;margin:.7em 0}
pre{background:#f5f5f5;padding:.6em;overflow-x:auto;font-size:.85em}
nav ul{columns:2}
)";

std::string figure_html(const Figure& f, int number) {
  std::string media;
  if (!f.svg.empty()) {
    if (auto svg = read_binary(f.svg)) media = inline_svg(*svg, f.id);
  }
  if (media.empty()) {
    auto png = read_binary(f.png);
    if (!png) {
      return fmt::format(
          "<div class=\"notice\">Figure {} ({}) is missing: {} could not be read.</div>\n", number,
          html_escape(f.caption), html_escape(f.png.string()));
    }
    media =
        fmt::format("<img src=\"data:image/png;base64,{}\" width=\"{}\" height=\"{}\" alt=\"{}\">",
                    base64_encode(*png), f.width, f.height, html_escape(f.caption));
  }
  return fmt::format(
      "<figure id=\"{}\">\n{}\n<figcaption><b>Figure {}.</b> {}</figcaption>\n</figure>\n",
      html_escape(f.id), media, number, html_escape(f.caption));
}

std::string table_html(const Table& t) {
  std::string out = "<table>\n";
  if (!t.caption.empty()) out += "<caption>" + html_escape(t.caption) + "</caption>\n";
  out += "<thead><tr>";
  for (const auto& h : t.header) out += "<th>" + html_escape(h) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& row : t.rows) {
    out += "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) {
      const bool numeric = c < t.numeric.size() && t.numeric[c];
      out += numeric ? "<td class=\"n\">" : "<td>";
      out += html_escape(row[c]) + "</td>";
    }
    out += "</tr>\n";
  }
  out += "</tbody>\n</table>\n";
  return out;
}

}  // namespace

std::string inline_svg(const std::string& svg_text, const std::string& prefix) {
  std::string text = svg_text;
  // Drop everything before the root element (XML declaration, DOCTYPE, comments).
  if (const auto root = text.find("<svg"); root != std::string::npos) text.erase(0, root);
  // Collect the ids.
  std::set<std::string> ids;
  for (std::size_t pos = text.find("id="); pos != std::string::npos;
       pos = text.find("id=", pos + 3)) {
    if (pos > 0 && text[pos - 1] != ' ' && text[pos - 1] != '\t' && text[pos - 1] != '\n') continue;
    if (pos + 3 >= text.size()) break;
    const char quote = text[pos + 3];
    if (quote != '\'' && quote != '"') continue;
    const auto end = text.find(quote, pos + 4);
    if (end == std::string::npos) break;
    ids.insert(text.substr(pos + 4, end - pos - 4));
  }
  std::string out;
  out.reserve(text.size() + 64 * ids.size());
  for (std::size_t i = 0; i < text.size();) {
    // id='X' / id="X"
    if (text.compare(i, 3, "id=") == 0 && i + 3 < text.size() &&
        (text[i + 3] == '\'' || text[i + 3] == '"') &&
        (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' || text[i - 1] == '\n')) {
      const char quote = text[i + 3];
      const auto end = text.find(quote, i + 4);
      if (end != std::string::npos && ids.count(text.substr(i + 4, end - i - 4)) != 0) {
        out += "id=";
        out += quote;
        out += prefix + "-" + text.substr(i + 4, end - i - 4);
        out += quote;
        i = end + 1;
        continue;
      }
    }
    // #X followed by a quote or ')'
    if (text[i] == '#') {
      std::size_t end = i + 1;
      while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) ||
                                   text[end] == '_' || text[end] == '-'))
        ++end;
      if (end < text.size() && (text[end] == '\'' || text[end] == '"' || text[end] == ')') &&
          ids.count(text.substr(i + 1, end - i - 1)) != 0) {
        out += "#" + prefix + "-" + text.substr(i + 1, end - i - 1);
        i = end;
        continue;
      }
    }
    out += text[i];
    ++i;
  }
  if (const auto root = out.find("<svg"); root != std::string::npos) {
    out.insert(root + 4, " role=\"img\" style=\"max-width:100%;height:auto\"");
  }
  return out;
}

std::string to_html(const Document& document) {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<title>" + html_escape(document.title) + "</title>\n<style>\n" + style +
         "</style>\n</head>\n<body>\n";
  out += "<h1>" + html_escape(document.title) + "</h1>\n";
  // Contents: the level-2 headings with anchors.
  std::string contents;
  for (const auto& block : document.blocks) {
    if (const auto* h = std::get_if<Heading>(&block);
        h != nullptr && h->level == 2 && !h->anchor.empty()) {
      contents += fmt::format("<li><a href=\"#{}\">{}</a></li>", html_escape(h->anchor),
                              html_escape(h->text));
    }
  }
  if (!contents.empty()) out += "<nav><b>Contents</b><ul>" + contents + "</ul></nav>\n";
  int figure_number = 0;
  for (const auto& block : document.blocks) {
    if (const auto* h = std::get_if<Heading>(&block)) {
      const int level = std::clamp(h->level, 1, 6);
      const std::string id = h->anchor.empty() ? "" : " id=\"" + html_escape(h->anchor) + "\"";
      out += fmt::format("<h{0}{1}>{2}</h{0}>\n", level, id, html_escape(h->text));
    } else if (const auto* p = std::get_if<Paragraph>(&block)) {
      out += "<p>" + html_escape(p->text) + "</p>\n";
    } else if (const auto* n = std::get_if<Notice>(&block)) {
      out += "<div class=\"notice\">" + html_escape(n->text) + "</div>\n";
    } else if (const auto* l = std::get_if<BulletList>(&block)) {
      out += "<ul>\n";
      for (const auto& item : l->items) out += "<li>" + html_escape(item) + "</li>\n";
      out += "</ul>\n";
    } else if (const auto* t = std::get_if<Table>(&block)) {
      out += table_html(*t);
    } else if (const auto* f = std::get_if<Figure>(&block)) {
      out += figure_html(*f, ++figure_number);
    } else if (const auto* pre = std::get_if<Preformatted>(&block)) {
      out += "<pre>" + html_escape(pre->text) + "</pre>\n";
    }
  }
  out += "</body>\n</html>\n";
  return out;
}

}  // namespace sphield::reports
