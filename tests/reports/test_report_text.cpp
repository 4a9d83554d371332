// The report's text pieces: escaping, base64, PNG headers, inline SVG, the document writers.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "reports/document.hpp"
#include "reports/html_writer.hpp"
#include "reports/markdown_writer.hpp"
#include "reports/png_info.hpp"
#include "reports/text_format.hpp"

namespace fs = std::filesystem;
using namespace sphield::reports;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("sphield-report-text-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A minimal 1x1 PNG header with the given size in the IHDR chunk (the CRC is not checked here).
std::string png_header(std::uint32_t w, std::uint32_t h, const char* type = "IHDR") {
  std::string s = "\x89PNG\r\n\x1a\n";
  auto be = [&](std::uint32_t v) {
    for (int k = 3; k >= 0; --k) s += static_cast<char>((v >> (8 * k)) & 0xff);
  };
  be(13);
  s += type;
  be(w);
  be(h);
  s += std::string("\x08\x02\x00\x00\x00", 5);
  be(0);
  return s;
}

}  // namespace

TEST_CASE("base64 follows RFC 4648's test vectors", "[unit]") {
  CHECK(base64_encode("") == "");
  CHECK(base64_encode("f") == "Zg==");
  CHECK(base64_encode("fo") == "Zm8=");
  CHECK(base64_encode("foo") == "Zm9v");
  CHECK(base64_encode("foob") == "Zm9vYg==");
  CHECK(base64_encode("fooba") == "Zm9vYmE=");
  CHECK(base64_encode("foobar") == "Zm9vYmFy");
  CHECK(base64_encode(std::string("\xff\x00\x10", 3)) == "/wAQ");
}

TEST_CASE("HTML and Markdown escaping", "[unit]") {
  CHECK(html_escape("a<b & \"c\" 'd'>") == "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  CHECK(markdown_escape("rear_wall | x*y") == "rear\\_wall \\| x\\*y");
  CHECK(format_number(std::nullopt) == "-");
  CHECK(format_number(0.0031, 1e3, 3) == "3.1");
  CHECK(format_number(std::numeric_limits<double>::quiet_NaN()) == "-");
  CHECK(format_fixed(1.23456, 100, 1) == "123.5");
}

TEST_CASE("png_size reads the IHDR chunk and rejects what is not a PNG", "[unit]") {
  const fs::path dir = temp_dir("png");
  std::ofstream(dir / "a.png", std::ios::binary) << png_header(1800, 1000);
  std::ofstream(dir / "b.png", std::ios::binary) << "GIF89a not a png at all, not at all";
  std::ofstream(dir / "c.png", std::ios::binary) << png_header(10, 10, "IDAT");
  std::ofstream(dir / "d.png", std::ios::binary) << png_header(10, 10).substr(0, 20);
  const auto a = png_size(dir / "a.png");
  REQUIRE(a);
  CHECK(a->width == 1800);
  CHECK(a->height == 1000);
  CHECK_FALSE(png_size(dir / "b.png"));
  CHECK_FALSE(png_size(dir / "c.png"));
  CHECK_FALSE(png_size(dir / "d.png"));
  CHECK_FALSE(png_size(dir / "missing.png"));
  fs::remove_all(dir);
}

TEST_CASE("inline_svg prefixes ids and their references, not colours", "[unit]") {
  const std::string svg =
      "<?xml version=\"1.0\"?>\n<svg width=\"10\" height=\"10\">\n<defs><path id='gpPt0' d='M0,0'/>"
      "<use xlink:href='#gpPt0' id='gpPt1'/><filter id='textbox'/></defs>\n"
      "<g id=\"gnuplot_canvas\"><use xlink:href='#gpPt1' color='#ff0000'/><text "
      "filter='url(#textbox)'>x</text></g></svg>\n";
  const std::string out = inline_svg(svg, "fig1");
  CHECK(out.rfind("<svg", 0) == 0);
  CHECK(out.find("<?xml") == std::string::npos);
  CHECK(out.find("id='fig1-gpPt0'") != std::string::npos);
  CHECK(out.find("xlink:href='#fig1-gpPt0'") != std::string::npos);
  CHECK(out.find("xlink:href='#fig1-gpPt1'") != std::string::npos);
  CHECK(out.find("url(#fig1-textbox)") != std::string::npos);
  CHECK(out.find("id=\"fig1-gnuplot_canvas\"") != std::string::npos);
  CHECK(out.find("color='#ff0000'") != std::string::npos);
  CHECK(out.find("id='gpPt0'") == std::string::npos);
}

TEST_CASE("the HTML embeds figures and the Markdown links them", "[unit]") {
  const fs::path dir = temp_dir("doc");
  fs::create_directories(dir / "report_files");
  std::ofstream(dir / "report_files" / "a.png", std::ios::binary) << png_header(4, 3);
  std::ofstream(dir / "report_files" / "b.svg")
      << "<?xml version=\"1.0\"?><svg viewBox=\"0 0 1 1\"><g id='p'/></svg>";
  Document doc;
  doc.title = "T <1>";
  doc.heading(2, "Runs", "runs");
  doc.paragraph("run v3000_a0_d2mm & more");
  doc.notice("curve.csv is missing");
  Table t;
  t.caption = "Runs";
  t.header = {"run", "d (mm)"};
  t.numeric = {false, true};
  t.rows = {{"v3000_a0_d2mm", "2"}, {"a|b", "3"}};
  doc.table(t);
  doc.figure({"a", "Figure A", dir / "report_files" / "a.png", {}, 4, 3});
  doc.figure(
      {"b", "Figure B", dir / "report_files" / "a.png", dir / "report_files" / "b.svg", 4, 3});
  doc.figure({"c", "Figure C", dir / "report_files" / "missing.png", {}, 4, 3});
  const std::string html = to_html(doc);
  CHECK(html.find("<title>T &lt;1&gt;</title>") != std::string::npos);
  CHECK(html.find("data:image/png;base64," + base64_encode(png_header(4, 3))) != std::string::npos);
  CHECK(html.find("<svg role=\"img\"") != std::string::npos);
  CHECK(html.find("id='b-p'") != std::string::npos);
  CHECK(html.find("Figure 3 (Figure C) is missing") != std::string::npos);
  CHECK(html.find("<td class=\"n\">2</td>") != std::string::npos);
  CHECK(html.find("href=\"#runs\"") != std::string::npos);
  CHECK(html.find("run v3000_a0_d2mm &amp; more") != std::string::npos);
  const std::string md = to_markdown(doc, dir);
  CHECK(md.find("![Figure 1](report_files/a.png)") != std::string::npos);
  CHECK(md.find("| a\\|b | 3 |") != std::string::npos);
  CHECK(md.find("| --- | ---: |") != std::string::npos);
  CHECK(md.find("> **Note:** curve.csv is missing") != std::string::npos);
  fs::remove_all(dir);
}
