#pragma once
// The soak's mutations of a case file's text (bench/sphield_soak.cpp): hostile values, numbers
// scaled and units swapped, misspelt keys, deleted, duplicated or moved lines, renamed tables,
// copied or dropped layers, deep nesting, junk bytes, truncation. A Mutator draws from its own
// random stream, so a run's mutations depend only on its seed.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

namespace sphield::soak {

const std::vector<std::string> hostile_values = {"\"0 mm\"",
                                                 "\"-1 mm\"",
                                                 "\"1e-300 mm\"",
                                                 "\"1e300 mm\"",
                                                 "\"nan mm\"",
                                                 "\"inf mm\"",
                                                 "\"-inf km/s\"",
                                                 "\"1 km/s\"",
                                                 "\"6.5 km/s\"",
                                                 "\"100 km/s\"",
                                                 "\"1 ms\"",
                                                 "\"1e-30 s\"",
                                                 "\"\"",
                                                 "\"mm\"",
                                                 "\"1\"",
                                                 "\"1 furlong\"",
                                                 "\"2.5 mm mm\"",
                                                 "\"1e999 mm\"",
                                                 "1",
                                                 "-1",
                                                 "0",
                                                 "1e308",
                                                 "nan",
                                                 "inf",
                                                 "-0.0",
                                                 "true",
                                                 "false",
                                                 "\"3d\"",
                                                 "\"planar\"",
                                                 "\"axisymmetric\"",
                                                 "\"quarter\"",
                                                 "\"half\"",
                                                 "\"hexagonal\"",
                                                 "\"close_packed\"",
                                                 "\"cylinder\"",
                                                 "\"mesh\"",
                                                 "\"Al7075-T6\"",
                                                 "\"CFRP-AS4-3501-6\"",
                                                 "\"Cu-OFHC\"",
                                                 "\"nonexistent\"",
                                                 "\"../../etc/passwd\"",
                                                 "\"/etc/passwd\"",
                                                 "[1, 2]",
                                                 "[]",
                                                 "{ a = 1 }",
                                                 "{}",
                                                 "\"\\u00e9\"",
                                                 "\"\\u0000\"",
                                                 "9223372036854775807",
                                                 "-9223372036854775808",
                                                 "1979-05-27T07:32:00Z",
                                                 "'literal'",
                                                 "\"\"\"multi\nline\"\"\"",
                                                 "\"0.01 mm\"",
                                                 "\"5 mm\"",
                                                 "\"500 us\"",
                                                 "\"89 deg\"",
                                                 "\"90 deg\"",
                                                 "\"-45 deg\"",
                                                 "\"3 rad\"",
                                                 "\"0 K\"",
                                                 "\"1e9 K\"",
                                                 "\"1 Pa\"",
                                                 "\"1 kg\""};
const std::vector<std::string> units = {"mm",  "m",  "um",      "nm", "km",   "km/s", "m/s", "s",
                                        "us",  "ns", "kg",      "g",  "deg",  "rad",  "K",   "Pa",
                                        "GPa", "",   "furlong", "MM", "mm/s", "1/s"};
const std::vector<std::string> headers = {"[case]",      "[projectile]",   "[[layer]]", "[layer]",
                                          "[solver]",    "[output]",       "[[case]]",  "[bogus]",
                                          "[layer.sub]", "[[projectile]]", "[",         "[[layer]"};

struct Mutator {
  std::mt19937_64 rng;
  std::vector<std::string> applied;

  std::size_t pick(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  }
  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; }

  static bool is_assignment(const std::string& l) {
    const auto eq = l.find('=');
    return eq != std::string::npos && !l.empty() && l[0] != '#' && l[0] != '[';
  }
  std::vector<std::size_t> assignments(const std::vector<std::string>& lines) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (is_assignment(lines[i])) idx.push_back(i);
    return idx;
  }

  // A quoted quantity "2.5 mm": scale, negate, zero or change its unit.
  bool mutate_quantity(std::string& line) {
    const auto q1 = line.find('"', line.find('='));
    if (q1 == std::string::npos) return false;
    const auto q2 = line.find('"', q1 + 1);
    if (q2 == std::string::npos) return false;
    const std::string inner = line.substr(q1 + 1, q2 - q1 - 1);
    std::istringstream in(inner);
    double value = 0;
    std::string unit;
    if (!(in >> value)) return false;
    std::getline(in, unit);
    std::string number;
    switch (pick(5)) {
      case 0:
        number = fmt::format("{:g}", value * std::pow(10.0, static_cast<int>(pick(13)) - 6));
        break;
      case 1:
        number = fmt::format("{:g}", -value);
        break;
      case 2:
        number = "0";
        break;
      case 3:
        number =
            fmt::format("{:g}", value * (0.5 + std::uniform_real_distribution<double>(0, 2)(rng)));
        break;
      default:
        number = fmt::format("{:g}", value);
        unit = " " + units[pick(units.size())];
        break;
    }
    line = line.substr(0, q1 + 1) + number + unit + line.substr(q2);
    applied.push_back("quantity:" + number + unit);
    return true;
  }

  // Replace a value by a hostile one.
  void replace_value(std::vector<std::string>& lines, const std::vector<std::size_t>& assign) {
    if (assign.empty()) return;
    auto& l = lines[assign[pick(assign.size())]];
    const std::string v = hostile_values[pick(hostile_values.size())];
    l = l.substr(0, l.find('=') + 1) + " " + v;
    applied.push_back("value:" + v);
  }

  // Change a quantity's number or unit.
  void mutate_a_quantity(std::vector<std::string>& lines, const std::vector<std::size_t>& assign) {
    if (assign.empty()) return;
    for (int tries = 0; tries < 8; ++tries)
      if (mutate_quantity(lines[assign[pick(assign.size())]])) return;
  }

  // Misspell a key.
  void misspell_key(std::vector<std::string>& lines, const std::vector<std::size_t>& assign) {
    if (assign.empty()) return;
    auto& l = lines[assign[pick(assign.size())]];
    const auto eq = l.find('=');
    if (eq > 1) l[pick(eq - 1)] = static_cast<char>('a' + pick(26));
    applied.push_back("key-typo");
  }

  // Delete a line.
  void delete_line(std::vector<std::string>& lines) {
    if (lines.empty()) return;
    lines.erase(lines.begin() + static_cast<long>(pick(lines.size())));
    applied.push_back("delete-line");
  }

  // Duplicate or move a line.
  void move_line(std::vector<std::string>& lines) {
    if (lines.size() < 2) return;
    const auto from = pick(lines.size()), to = pick(lines.size());
    const std::string l = lines[from];
    if (chance(0.5)) lines.erase(lines.begin() + static_cast<long>(from));
    lines.insert(lines.begin() + static_cast<long>(std::min(to, lines.size())), l);
    applied.push_back("move-line");
  }

  // Rename, drop or add a table header.
  void change_header(std::vector<std::string>& lines) {
    std::vector<std::size_t> h;
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (!lines[i].empty() && lines[i][0] == '[') h.push_back(i);
    const std::string nh = headers[pick(headers.size())];
    if (!h.empty() && chance(0.7))
      lines[h[pick(h.size())]] = nh;
    else
      lines.insert(lines.begin() + static_cast<long>(pick(lines.size() + 1)), nh);
    applied.push_back("header:" + nh);
  }

  // Copy or drop a [[layer]] block.
  void copy_or_drop_layer(std::vector<std::string>& lines) {
    std::vector<std::size_t> starts;
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (lines[i].rfind("[[layer]]", 0) == 0) starts.push_back(i);
    if (starts.empty()) return;
    const auto s = starts[pick(starts.size())];
    auto e = s + 1;
    while (e < lines.size() && (lines[e].empty() || lines[e][0] != '[')) ++e;
    std::vector<std::string> block(lines.begin() + static_cast<long>(s),
                                   lines.begin() + static_cast<long>(e));
    if (chance(0.5)) {
      lines.erase(lines.begin() + static_cast<long>(s), lines.begin() + static_cast<long>(e));
      applied.push_back("drop-layer");
    } else {
      lines.insert(lines.begin() + static_cast<long>(e), block.begin(), block.end());
      applied.push_back("copy-layer");
    }
  }

  // Deep nesting.
  void deep_nesting(std::vector<std::string>& lines) {
    const std::size_t depth = std::vector<std::size_t>{10, 100, 1000, 40000}[pick(4)];
    const bool table = chance(0.5);
    std::string v = table ? std::string() : std::string(depth, '[') + std::string(depth, ']');
    if (table) {
      for (std::size_t i = 0; i < depth; ++i) v += "{a=";
      v += "1";
      for (std::size_t i = 0; i < depth; ++i) v += "}";
    }
    lines.insert(lines.begin() + static_cast<long>(pick(lines.size() + 1)), "deep = " + v);
    applied.push_back(fmt::format("nesting:{}", depth));
  }

  // Junk bytes or a very long line.
  void junk_line(std::vector<std::string>& lines) {
    std::string junk;
    const std::size_t n = chance(0.2) ? 200000 : 1 + pick(40);
    for (std::size_t i = 0; i < n; ++i) junk += static_cast<char>(pick(256));
    lines.insert(lines.begin() + static_cast<long>(pick(lines.size() + 1)), junk);
    applied.push_back(fmt::format("junk:{}", n));
  }

  // Truncate.
  void truncate(std::vector<std::string>& lines) {
    if (lines.empty()) return;
    const auto keep = pick(lines.size());
    std::string& l = lines[keep];
    l = l.substr(0, pick(l.size() + 1));
    lines.resize(keep + 1);
    applied.push_back("truncate");
  }

  void mutate(std::vector<std::string>& lines) {
    const auto assign = assignments(lines);
    switch (pick(14)) {
      case 0:
      case 1:
      case 2:
        return replace_value(lines, assign);
      case 3:
      case 4:
      case 5:
        return mutate_a_quantity(lines, assign);
      case 6:
        return misspell_key(lines, assign);
      case 7:
        return delete_line(lines);
      case 8:
        return move_line(lines);
      case 9:
        return change_header(lines);
      case 10:
        return copy_or_drop_layer(lines);
      case 11:
        return deep_nesting(lines);
      case 12:
        return junk_line(lines);
      default:
        return truncate(lines);
    }
  }
};

}  // namespace sphield::soak
