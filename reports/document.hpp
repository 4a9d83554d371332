#pragma once
// The report as a document model: headings, paragraphs, notices (what is missing), tables and
// figures, in order. The HTML writer (html_writer.hpp) and the Markdown writer
// (markdown_writer.hpp) turn the same document into report.html and report.md, so the two
// always say the same thing.
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace sphield::reports {

struct Heading {
  int level = 2;  // 1 = the title, 2 = section, 3 = subsection
  std::string text;
  std::string anchor;  // id for links; "" for none
};

struct Paragraph {
  std::string text;
};

/// Something the reader must know: missing inputs, failed runs, fallbacks taken.
struct Notice {
  std::string text;
};

struct BulletList {
  std::vector<std::string> items;
};

struct Table {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> numeric;  // per column: right-aligned; empty: all left
};

/// A figure file written into the figures folder.
struct Figure {
  std::string id;  // unique in the document, also the file stem
  std::string caption;
  std::filesystem::path png;  // always present
  std::filesystem::path svg;  // optional vector version (gnuplot plots)
  int width = 0;              // pixel size of the PNG
  int height = 0;
};

struct Preformatted {
  std::string text;
};

using Block = std::variant<Heading, Paragraph, Notice, BulletList, Table, Figure, Preformatted>;

struct Document {
  std::string title;
  std::vector<Block> blocks;

  void heading(int level, std::string text, std::string anchor = "");
  void paragraph(std::string text);
  void notice(std::string text);
  void bullets(std::vector<std::string> items);
  void table(Table t);
  void figure(Figure f);
  void preformatted(std::string text);
};

/// Every figure of the document, in order.
[[nodiscard]] std::vector<Figure> figures_of(const Document& document);

}  // namespace sphield::reports
