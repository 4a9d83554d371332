// docs/equations.md, the map from the seed paper's equations (1)-(22) to the code, kept true:
//  - every equation of the seed has at least one row;
//  - each row's file exists and holds the marker "// eq (N)" of its equation and the name of
//    the function it lists;
//  - every "// eq (N)" marker in the sources is listed for its file (a marker the map does not
//    know is as misleading as a listed one that is gone).
// The checker runs once on the real map and once on made-up maps in a scratch folder, to show
// that it finds a missing marker, a missing function, a missing file, an unlisted marker and a
// missing equation.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path source_dir = SPHIELD_SOURCE_DIR;

/// The folders whose sources may carry markers (tests/ does not implement equations).
const std::vector<std::string> source_folders = {"core",    "geometry", "solver", "postproc",
                                                 "studies", "reports",  "tools",  "bench"};

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One row of the map: | (N) | what | `file` | `function` |.
struct MapRow {
  int equation = 0;
  std::string file;
  std::string function;
  int line = 0;  // in the map
};

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::string current;
  for (std::size_t i = 1; i < line.size(); ++i) {  // line[0] is the leading '|'
    if (line[i] == '|' && line[i - 1] != '\\') {
      const auto b = current.find_first_not_of(' ');
      const auto e = current.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : current.substr(b, e - b + 1));
      current.clear();
    } else {
      current += line[i];
    }
  }
  return cells;
}

/// The text between the first pair of backquotes of a cell ("" when there is none).
std::string quoted(const std::string& cell) {
  const auto b = cell.find('`');
  const auto e = b == std::string::npos ? b : cell.find('`', b + 1);
  return e == std::string::npos ? "" : cell.substr(b + 1, e - b - 1);
}

/// The rows of the map's tables whose first cell is an equation number "(N)".
std::vector<MapRow> map_rows(const std::string& doc) {
  std::vector<MapRow> rows;
  std::istringstream in(doc);
  std::string line;
  const std::regex number(R"(^\((\d+)\)$)");
  for (int k = 1; std::getline(in, line); ++k) {
    if (line.empty() || line[0] != '|') continue;
    const auto cells = cells_of(line);
    std::smatch m;
    if (cells.size() < 4 || !std::regex_match(cells[0], m, number)) continue;
    rows.push_back({std::stoi(m[1].str()), quoted(cells[2]), quoted(cells[3]), k});
  }
  return rows;
}

/// The equations marked "// eq (N)" in a source text; one comment may mark several,
/// "// eq (17), eq (18), eq (19)".
std::set<int> markers_in(const std::string& text) {
  std::set<int> found;
  const std::regex marker(R"(// eq \(\d+\)(, eq \(\d+\))*)");
  const std::regex number(R"(\((\d+)\))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), marker);
       it != std::sregex_iterator(); ++it) {
    const std::string m = it->str();
    for (auto n = std::sregex_iterator(m.begin(), m.end(), number); n != std::sregex_iterator();
         ++n) {
      found.insert(std::stoi((*n)[1].str()));
    }
  }
  return found;
}

/// What is wrong with the map `doc` of the sources under `root` (empty: nothing), one sentence
/// each. `equations`: how many equations the seed numbers (each needs a row).
std::vector<std::string> map_problems(const std::string& doc, const fs::path& root,
                                      const std::vector<std::string>& folders, int equations) {
  std::vector<std::string> problems;
  const auto rows = map_rows(doc);
  std::map<std::string, std::set<int>> listed;  // file -> its equations in the map
  for (const auto& r : rows) {
    const std::string where =
        "docs/equations.md:" + std::to_string(r.line) + ": eq (" + std::to_string(r.equation) + ")";
    if (r.file.empty() || r.function.empty()) {
      problems.push_back(where + ": the file and the function must be in `backquotes`");
      continue;
    }
    listed[r.file].insert(r.equation);
    const fs::path file = root / r.file;
    if (!fs::is_regular_file(file)) {
      problems.push_back(where + ": no file " + r.file);
      continue;
    }
    const std::string text = read_text(file);
    if (markers_in(text).count(r.equation) == 0) {
      problems.push_back(where + ": " + r.file + " has no marker \"// eq (" +
                         std::to_string(r.equation) + ")\"");
    }
    const std::string name = r.function.substr(
        r.function.rfind(':') == std::string::npos ? 0 : r.function.rfind(':') + 1);
    if (text.find(name) == std::string::npos) {
      problems.push_back(where + ": " + r.file + " does not name the function " + r.function);
    }
  }
  for (int n = 1; n <= equations; ++n) {
    const bool has_row =
        std::any_of(rows.begin(), rows.end(), [n](const MapRow& r) { return r.equation == n; });
    if (!has_row)
      problems.push_back("docs/equations.md: no row for eq (" + std::to_string(n) + ")");
  }
  for (const auto& folder : folders) {
    if (!fs::is_directory(root / folder)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / folder)) {
      const auto ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".inc")) continue;
      const std::string relative = entry.path().lexically_relative(root).generic_string();
      const auto known = listed.find(relative);
      for (const int n : markers_in(read_text(entry.path()))) {
        if (known == listed.end() || known->second.count(n) == 0) {
          problems.push_back(relative + ": marker \"// eq (" + std::to_string(n) +
                             ")\" is not in docs/equations.md");
        }
      }
    }
  }
  return problems;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

/// A scratch folder, removed at the end of the test.
struct Scratch {
  fs::path dir = fs::temp_directory_path() /
                 ("sphield-equation-map-" + std::to_string(static_cast<long>(::getpid())));
  Scratch() {
    fs::remove_all(dir);
    fs::create_directories(dir / "solver");
  }
  ~Scratch() { fs::remove_all(dir); }
  void write(const std::string& relative, const std::string& text) const {
    std::ofstream(dir / relative) << text;
  }
};

}  // namespace

TEST_CASE("docs/equations.md lists every seed equation at a marker in the code", "[unit]") {
  const std::string doc = read_text(source_dir / "docs" / "equations.md");
  REQUIRE_FALSE(doc.empty());
  REQUIRE(map_rows(doc).size() >= 22);
  const auto problems = map_problems(doc, source_dir, source_folders, 22);
  INFO(joined(problems));
  CHECK(problems.empty());
}

TEST_CASE("the equation-map check finds what is wrong with a map", "[unit]") {
  const Scratch s;
  s.write("solver/kernel.cpp",
          "double kernel(double q) {\n  return q;  // eq (1)\n}\n"
          "double gradient(double q) {\n  return q;  // eq (2)\n}\n");
  const std::string head = "| eq | what | file | function |\n| --- | --- | --- | --- |\n";
  const std::string good = head +
                           "| (1) | the kernel | `solver/kernel.cpp` | `kernel` |\n"
                           "| (2) | its gradient | `solver/kernel.cpp` | `sph::gradient` |\n";
  CHECK(map_problems(good, s.dir, {"solver"}, 2).empty());
  CHECK(markers_in("x;  // eq (17), eq (18), eq (19): the kernel; eq (20) is elsewhere") ==
        std::set<int>{17, 18, 19});

  SECTION("a listed marker that is missing") {
    s.write("solver/kernel.cpp",
            "double kernel(double q) {\n  return q;  // eq (1)\n}\n"
            "double gradient(double q) { return q; }\n");
    const auto p = map_problems(good, s.dir, {"solver"}, 2);
    REQUIRE(p.size() == 1);
    CHECK_THAT(p[0], Catch::Contains("eq (2)") && Catch::Contains("has no marker"));
  }
  SECTION("a function the file does not name") {
    const auto p = map_problems(head +
                                    "| (1) | k | `solver/kernel.cpp` | `kernel` |\n"
                                    "| (2) | g | `solver/kernel.cpp` | `grad_w` |\n",
                                s.dir, {"solver"}, 2);
    REQUIRE(p.size() == 1);
    CHECK_THAT(p[0], Catch::Contains("does not name the function grad_w"));
  }
  SECTION("a file that does not exist") {
    const auto p =
        map_problems(good + "| (2) | g | `solver/gone.cpp` | `gradient` |\n", s.dir, {"solver"}, 2);
    REQUIRE(p.size() == 1);
    CHECK_THAT(p[0], Catch::Contains("no file solver/gone.cpp"));
  }
  SECTION("a marker that the map does not list, and an equation without a row") {
    const auto p =
        map_problems(head + "| (1) | k | `solver/kernel.cpp` | `kernel` |\n", s.dir, {"solver"}, 2);
    REQUIRE(p.size() == 2);
    CHECK_THAT(p[0], Catch::Contains("no row for eq (2)"));
    CHECK_THAT(p[1], Catch::Contains("solver/kernel.cpp: marker \"// eq (2)\" is not in"));
  }
}
