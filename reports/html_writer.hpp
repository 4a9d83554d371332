#pragma once
// report.html: one self-contained file. PNG figures are embedded as base64 data URIs; a figure
// with an SVG version (the gnuplot plots) is inlined as SVG, its element ids prefixed with the
// figure's id so that several plots in one page do not share gnuplot's marker definitions.
#include <string>

#include "reports/document.hpp"

namespace sphield::reports {

/// The HTML text of the document. Reads the figure files; a figure whose file cannot be read
/// is shown as a notice naming the file (never an exception).
[[nodiscard]] std::string to_html(const Document& document);

/// An SVG document made fit to inline in HTML: the XML declaration and DOCTYPE dropped, every
/// id (and every reference to it: href='#id', url(#id)) prefixed with `prefix` + "-", and the
/// root element scaled to the page width.
[[nodiscard]] std::string inline_svg(const std::string& svg_text, const std::string& prefix);

}  // namespace sphield::reports
