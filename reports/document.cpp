#include "reports/document.hpp"

#include <utility>

namespace sphield::reports {

void Document::heading(int level, std::string text, std::string anchor) {
  blocks.emplace_back(Heading{level, std::move(text), std::move(anchor)});
}
void Document::paragraph(std::string text) { blocks.emplace_back(Paragraph{std::move(text)}); }
void Document::notice(std::string text) { blocks.emplace_back(Notice{std::move(text)}); }
void Document::bullets(std::vector<std::string> items) {
  blocks.emplace_back(BulletList{std::move(items)});
}
void Document::table(Table t) { blocks.emplace_back(std::move(t)); }
void Document::figure(Figure f) { blocks.emplace_back(std::move(f)); }
void Document::preformatted(std::string text) {
  blocks.emplace_back(Preformatted{std::move(text)});
}

std::vector<Figure> figures_of(const Document& document) {
  std::vector<Figure> out;
  for (const auto& block : document.blocks) {
    if (const auto* f = std::get_if<Figure>(&block)) out.push_back(*f);
  }
  return out;
}

}  // namespace sphield::reports
