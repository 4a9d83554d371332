#include "reports/plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "reports/gnuplot.hpp"

namespace sphield::reports {

namespace fs = std::filesystem;

namespace {

constexpr const char* font = "DejaVu Sans,15";
constexpr const char* series_colours[] = {"#1f5fbf", "#2a9d3a", "#7b3fb0", "#c0392b", "#b8860b"};

/// The preamble and the two outputs: the plot commands are given once and drawn to PNG, then
/// replotted to SVG.
std::string two_outputs(const std::string& id, FigureSize size, const std::string& setup,
                        const std::string& plot) {
  std::string s;
  s += fmt::format("set terminal pngcairo size {},{} enhanced font \"{}\" linewidth 1.2\n",
                   size.width, size.height, font);
  s += fmt::format("set output \"{}.png\"\n", id);
  s += "set encoding utf8\n";
  s += setup;
  s += plot;
  s += "unset output\n";
  s += fmt::format(
      "set terminal svg size {},{} dynamic enhanced font \"{}\" linewidth 1.2 background "
      "\"white\"\n",
      size.width, size.height, font);
  s += fmt::format("set output \"{}.svg\"\n", id);
  s += "replot\nunset output\n";
  return s;
}

Figure figure_files(const fs::path& directory, const std::string& id, const std::string& caption,
                    FigureSize size) {
  Figure f;
  f.id = id;
  f.caption = caption;
  f.png = directory / (id + ".png");
  f.svg = directory / (id + ".svg");
  f.width = size.width;
  f.height = size.height;
  return f;
}

/// The plot commands of a figure and the data range they cover.
struct PlotItems {
  const fs::path& directory;
  const std::string& id;
  std::vector<std::string> items;
  double v_min = 1e300, v_max = -1e300, d_max = 0;

  void extend(double v) {
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  /// Writes `rows` to <id>_<stem>.dat and plots them with `how` (after `using ...`).
  void add(const std::string& stem, const std::vector<std::vector<double>>& rows,
           const std::string& how) {
    const std::string file = fmt::format("{}_{}.dat", id, stem);
    write_data_file(directory / file, rows);
    items.push_back(fmt::format("\"{}\" using {}", file, how));
  }
};

/// Series k of the curve: its BLE, its bracketed points with error bars, and its points with
/// one bound only (the critical diameter lies above the largest diameter that held, no failure
/// found yet, or below the smallest that failed).
void curve_series_items(const BallisticLimitPlot& plot, std::size_t k, PlotItems& out) {
  const auto& series = plot.series[k];
  const std::string colour = series_colours[k % std::size(series_colours)];
  const std::string angle =
      plot.series.size() > 1 ? fmt::format(", {:g}°", series.angle_deg) : std::string();
  std::vector<std::vector<double>> bracketed, above, below;
  for (const auto& p : series.points) {
    out.extend(p.velocity_m_s * 1e-3);  // every point of the study, with a result or not
    if (p.critical_diameter_m) {
      const double d = *p.critical_diameter_m * 1e3;
      bracketed.push_back({p.velocity_m_s * 1e-3, d,
                           p.lower_m.value_or(*p.critical_diameter_m) * 1e3,
                           p.upper_m.value_or(*p.critical_diameter_m) * 1e3});
      out.d_max = std::max(out.d_max, bracketed.back()[3]);
    } else if (p.lower_m || p.upper_m) {
      auto& list = p.lower_m ? above : below;
      list.push_back({p.velocity_m_s * 1e-3, (p.lower_m ? *p.lower_m : *p.upper_m) * 1e3});
      out.d_max = std::max(out.d_max, list.back()[1]);
    }
  }
  if (!series.ble.empty()) {
    std::vector<std::vector<double>> ble;
    for (const auto& [v, d] : series.ble) ble.push_back({v * 1e-3, d * 1e3});
    out.add(fmt::format("ble_{}", k), ble,
            fmt::format("1:2 with {} lw 2.5 dt (10,6) lc rgb \"#d62728\" title {}",
                        series.ble_dense ? "lines" : "linespoints pt 4 ps 1.3",
                        gnuplot_string(plot.ble_label + angle +
                                       (series.ble_dense ? "" : " (study points)"))));
    if (!series.ble_dense) {
      for (const auto& [v, d] : series.ble) out.extend(v * 1e-3);
    }
  }
  if (!bracketed.empty()) {
    out.add(
        fmt::format("curve_{}", k), bracketed,
        fmt::format("1:2:3:4 with yerrorlines lw 2.5 pt 7 ps 1.6 lc rgb \"{}\" title {}", colour,
                    gnuplot_string("sphield critical diameter (bisection bracket)" + angle)));
  }
  auto bound_items = [&](const std::vector<std::vector<double>>& rows, const char* stem,
                         int point_type, const std::string& title) {
    if (rows.empty()) return;
    out.add(fmt::format("{}_{}", stem, k), rows,
            fmt::format("1:2 with points pt {} ps 2.0 lc rgb \"{}\" title {}", point_type, colour,
                        gnuplot_string(title + angle)));
  };
  bound_items(above, "above", 9, "critical diameter above (largest held, no failure yet)");
  bound_items(below, "below", 11, "critical diameter below (smallest failed, no hold yet)");
}

/// The runs or shots of one verdict as markers.
void marker_items(const std::vector<ShotMarker>& list, bool perforated, const std::string& stem,
                  const std::string& style, const std::string& title, PlotItems& out) {
  std::vector<std::vector<double>> rows;
  for (const auto& m : list) {
    if (m.perforated == perforated) rows.push_back({m.velocity_m_s * 1e-3, m.diameter_m * 1e3});
  }
  if (rows.empty()) return;
  for (const auto& r : rows) {
    out.extend(r[0]);
    out.d_max = std::max(out.d_max, r[1]);
  }
  out.add(stem, rows, fmt::format("1:2 with points {} title {}", style, gnuplot_string(title)));
}

/// The runs without a verdict, as stars.
void failed_run_items(const BallisticLimitPlot& plot, PlotItems& out) {
  if (plot.failed_runs.empty()) return;
  std::vector<std::vector<double>> rows;
  for (const auto& [v, d] : plot.failed_runs) {
    rows.push_back({v * 1e-3, d * 1e3});
    out.extend(v * 1e-3);
    out.d_max = std::max(out.d_max, d * 1e3);
  }
  out.add("runs_failed", rows,
          "1:2 with points pt 3 ps 1.6 lw 1.5 lc rgb \"#e08080\" title "
          "\"runs without a verdict (run failed or inconclusive)\"");
}

/// Title, axes, grid, legend and ranges of the ballistic-limit figure. The legend sits in the
/// top left corner, over headroom kept free of data: the y range is 1.6x the largest diameter
/// shown (the BLE's largest within the velocity range included).
std::string ballistic_limit_setup(const BallisticLimitPlot& plot, PlotItems& items) {
  std::string setup;
  setup += "set title " + gnuplot_string(plot.title) + "\n";
  setup += "set xlabel \"projectile velocity (km/s)\"\n";
  setup += "set ylabel \"projectile diameter (mm)\"\n";
  const double span = std::max(items.v_max - items.v_min, 1.0);
  const double x0 = std::max(0.0, items.v_min - 0.08 * span), x1 = items.v_max + 0.08 * span;
  for (const auto& series : plot.series) {
    for (const auto& [v, d] : series.ble) {
      if (v * 1e-3 >= x0 && v * 1e-3 <= x1) items.d_max = std::max(items.d_max, d * 1e3);
    }
  }
  setup += "set grid lc rgb \"#d0d0d0\"\nset key top left opaque box samplen 3 spacing 1.1\n";
  const bool any_point =
      std::any_of(plot.series.begin(), plot.series.end(), [](const CurveSeries& s) {
        return std::any_of(s.points.begin(), s.points.end(), [](const CurvePointPlot& p) {
          return p.critical_diameter_m.has_value();
        });
      });
  if (!any_point) {
    setup +=
        "set label 10 \"no simulated critical diameter yet\" at graph 0.5, graph 0.5 center "
        "font \",20\" tc rgb \"#a0a0a0\"\n";
  }
  setup += fmt::format("set xrange [{:g}:{:g}]\nset yrange [0:{:g}]\n", x0, x1,
                       items.d_max > 0 ? 1.6 * items.d_max : 1.0);
  return setup;
}

}  // namespace

Figure plot_ballistic_limit(const BallisticLimitPlot& plot, const fs::path& directory,
                            const std::string& id, const std::string& caption) {
  PlotItems items{directory, id, {}};
  for (std::size_t k = 0; k < plot.series.size(); ++k) curve_series_items(plot, k, items);
  marker_items(plot.runs, true, "runs_perforated", "pt 2 ps 1.2 lw 1.5 lc rgb \"#555555\"",
               "runs: rear wall failed", items);
  marker_items(plot.runs, false, "runs_held", "pt 6 ps 1.2 lw 1.5 lc rgb \"#555555\"",
               "runs: rear wall held", items);
  failed_run_items(plot, items);
  marker_items(plot.shots, true, "shots_perforated", "pt 13 ps 2.2 lc rgb \"#000000\"",
               "tests: perforated", items);
  marker_items(plot.shots, false, "shots_held", "pt 12 ps 2.2 lw 1.5 lc rgb \"#000000\"",
               "tests: not perforated", items);
  if (items.items.empty()) {
    throw std::runtime_error("nothing to draw: no curve point, BLE point, run or shot");
  }
  const std::string setup = ballistic_limit_setup(plot, items);
  std::string command = "plot ";
  for (std::size_t i = 0; i < items.items.size(); ++i) {
    command += (i ? ", \\\n     " : "") + items.items[i];
  }
  command += "\n";
  run_gnuplot(directory, id, two_outputs(id, ballistic_limit_size, setup, command));
  return figure_files(directory, id, caption, ballistic_limit_size);
}

Figure plot_damage_map(const DamageMapPlot& plot, const fs::path& directory, const std::string& id,
                       const std::string& caption) {
  if (plot.rows.empty()) throw std::runtime_error("the damage map has no bins");
  std::vector<std::vector<double>> rows;
  for (const auto& r : plot.rows) {
    rows.push_back({0.5 * (r.lateral_min_m + r.lateral_max_m) * 1e3, r.failed_fraction,
                    r.damaged_fraction, r.mean_damage, r.max_damage});
  }
  write_data_file(directory / (id + ".dat"), rows);
  std::string setup;
  setup += "set title " + gnuplot_string(plot.title) + "\n";
  setup += "set xlabel " + gnuplot_string(plot.lateral_label) + "\n";
  setup += "set ylabel \"fraction of bin mass / damage (-)\"\n";
  setup += "set yrange [0:1.05]\nset grid lc rgb \"#d0d0d0\"\nset key top right box opaque\n";
  setup += "set style fill transparent solid 0.35 noborder\n";
  const std::string data = "\"" + id + ".dat\"";
  // Failed mass filled, broken mass (failed or damaged) as its outline above it, so the two
  // never blend into a colour the key does not show.
  std::string command = "plot " + data +
                        " using 1:2 with fillsteps lc rgb \"#1f4fd1\" title \"failed (limiting "
                        "dissipation, eq. 8)\", \\\n";
  command +=
      "     " + data + " using 1:3 with steps lw 2.5 lc rgb \"#ff8c00\" title " +
      gnuplot_string(fmt::format("broken (failed or damage ≥ {:g})", plot.damage_threshold)) +
      ", \\\n";
  command += "     " + data +
             " using 1:4 with lines lw 2.5 lc rgb \"#222222\" title \"mean damage\", \\\n";
  command += "     " + data +
             " using 1:5 with lines lw 1.5 dt 2 lc rgb \"#c0392b\" title \"max damage\"\n";
  run_gnuplot(directory, id, two_outputs(id, damage_map_size, setup, command));
  return figure_files(directory, id, caption, damage_map_size);
}

Figure plot_history(const HistoryPlot& plot, const fs::path& directory, const std::string& id,
                    const std::string& caption) {
  if (plot.points.empty()) throw std::runtime_error("the history has no points");
  std::vector<std::vector<double>> rows;
  for (const auto& p : plot.points)
    rows.push_back({p.time_s * 1e6, p.deflection_m * 1e3, p.failed_fraction * 100});
  write_data_file(directory / (id + ".dat"), rows);
  std::string setup;
  setup += "set title " + gnuplot_string(plot.title) + "\n";
  setup += "set xlabel \"time (µs)\"\nset ylabel \"rear-face deflection (mm)\"\n";
  setup += "set y2label \"rear wall failed (% of mass)\"\nset ytics nomirror\nset y2tics\n";
  setup +=
      "set yrange [0:*]\nset y2range [0:*]\nset grid lc rgb \"#d0d0d0\"\nset key top left box "
      "opaque\n";
  if (plot.failure_time_s) {
    setup += fmt::format(
        "set arrow 1 from {0:g}, graph 0 to {0:g}, graph 1 nohead lw 2 dt 3 lc rgb \"#c0392b\"\n",
        *plot.failure_time_s * 1e6);
    setup += fmt::format(
        "set label 1 \"first failure\" at {:g}, graph 0.93 offset 0.5,0 tc rgb \"#c0392b\"\n",
        *plot.failure_time_s * 1e6);
  }
  const std::string data = "\"" + id + ".dat\"";
  std::string command = "plot " + data +
                        " using 1:2 axes x1y1 with linespoints lw 2.5 pt 7 ps 0.8 lc rgb "
                        "\"#1f5fbf\" title \"max rear-face deflection\", \\\n";
  command += "     " + data +
             " using 1:3 axes x1y2 with linespoints lw 2.5 pt 5 ps 0.8 lc rgb \"#ff7f0e\" title "
             "\"rear wall failed fraction\"\n";
  run_gnuplot(directory, id, two_outputs(id, history_size, setup, command));
  return figure_files(directory, id, caption, history_size);
}

Figure plot_validation(const ValidationPlot& plot, const fs::path& directory, const std::string& id,
                       const std::string& caption) {
  if (plot.shots.empty()) throw std::runtime_error("no shot to draw");
  double v_min = 1e300, v_max = -1e300, r_max = 1.0;
  for (const auto& m : plot.shots) {
    v_min = std::min(v_min, m.velocity_m_s * 1e-3);
    v_max = std::max(v_max, m.velocity_m_s * 1e-3);
    r_max = std::max(r_max, m.d_over_dc);
  }
  struct Class {
    const char* stem;
    bool perforated;
    std::optional<bool> right;
    const char* style;
    const char* title;
  };
  const Class classes[] = {
      {"p_right", true, true, "pt 9 ps 2.0 lc rgb \"#2a9d3a\"",
       "test perforated, simulation right"},
      {"p_wrong", true, false, "pt 9 ps 2.0 lc rgb \"#c0392b\"",
       "test perforated, simulation wrong"},
      {"np_right", false, true, "pt 11 ps 2.0 lc rgb \"#2a9d3a\"", "test held, simulation right"},
      {"np_wrong", false, false, "pt 11 ps 2.0 lc rgb \"#c0392b\"", "test held, simulation wrong"},
      {"p_none", true, std::nullopt, "pt 8 ps 2.0 lw 1.5 lc rgb \"#888888\"",
       "test perforated, no simulated verdict"},
      {"np_none", false, std::nullopt, "pt 10 ps 2.0 lw 1.5 lc rgb \"#888888\"",
       "test held, no simulated verdict"},
  };
  std::vector<std::string> items;
  items.push_back("1 with lines lw 2.5 dt (10,6) lc rgb \"#d62728\" title \"BLE limit (d = d_c)\"");
  for (const auto& c : classes) {
    std::vector<std::vector<double>> rows;
    for (const auto& m : plot.shots) {
      if (m.test_perforated == c.perforated && m.right == c.right)
        rows.push_back({m.velocity_m_s * 1e-3, m.d_over_dc});
    }
    if (rows.empty()) continue;
    const std::string file = fmt::format("{}_{}.dat", id, c.stem);
    write_data_file(directory / file, rows);
    items.push_back(fmt::format("\"{}\" using 1:2 with points {} title {}", file, c.style,
                                gnuplot_string(fmt::format("{} ({})", c.title, rows.size()))));
  }
  const double span = std::max(v_max - v_min, 1.0);
  std::string setup;
  setup += "set title " + gnuplot_string(plot.title) + "\n";
  setup += "set xlabel \"projectile velocity (km/s)\"\n";
  setup += "set ylabel \"projectile diameter / BLE critical diameter (-)\"\n";
  setup += "set grid lc rgb \"#d0d0d0\"\nset key top left opaque box samplen 3 spacing 1.1\n";
  setup += fmt::format("set xrange [{:g}:{:g}]\nset yrange [0:{:g}]\n",
                       std::max(0.0, v_min - 0.08 * span), v_max + 0.08 * span, 1.7 * r_max);
  std::string command = "plot ";
  for (std::size_t i = 0; i < items.size(); ++i) command += (i ? ", \\\n     " : "") + items[i];
  command += "\n";
  run_gnuplot(directory, id, two_outputs(id, validation_size, setup, command));
  return figure_files(directory, id, caption, validation_size);
}

}  // namespace sphield::reports
