#pragma once
// Particle figures drawn with VTK off-screen (vtkRenderWindow::SetOffScreenRendering): a grid
// of panels, each a vtkRenderer with a parallel camera fitted to its view box, the particles as
// point sprites sized to the particle spacing (at least 2 pixels), the layers' original
// outlines, a title and a scale bar; colour bars (continuous or categorical) in a strip on the
// right; the figure's title on top. Written to PNG with vtkPNGWriter.
//
// VTK's X11 render window needs an X server even off-screen: render_panel_figure() throws when
// DISPLAY is unset rather than letting VTK abort (display.hpp runs the binary under xvfb-run).
#include <array>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "reports/particle_scene.hpp"

namespace sphield::reports {

/// turbo: Google's rainbow, from blue (t = 0) through green and yellow to dark red (t = 1), for
/// speeds; viridis: perceptually uniform dark purple to yellow, for damage in [0, 1].
enum class ColourMap { turbo, viridis };

struct ContinuousScale {
  std::string title;  // with its unit: "|v| (km/s)"
  double min = 0;
  double max = 1;
  ColourMap map = ColourMap::turbo;
};

struct CategoricalScale {
  std::string title;
  std::vector<std::string> labels;             // value k is labels[k]
  std::vector<std::array<double, 3>> colours;  // RGB in [0, 1]
};

using ColourScale = std::variant<ContinuousScale, CategoricalScale>;

struct Panel {
  std::string title;
  ScenePoints points;
  double particle_size_m = 0;  // drawn diameter of a particle (the spacing)
  ViewBox view;
  std::vector<Rect> outlines;
  std::size_t scale = 0;                       // index into PanelFigure::scales
  std::array<double, 4> viewport{0, 0, 1, 1};  // x0, y0, x1, y1 within the panel area (0..1)
  std::string axis_note;                       // e.g. "impact →", drawn at the bottom right
};

struct PanelFigure {
  std::string title;
  int width = 1800;
  int height = 1000;
  std::vector<Panel> panels;
  std::vector<ColourScale> scales;
};

/// Viewports of `count` panels in a rows x columns grid, row by row from the top.
[[nodiscard]] std::vector<std::array<double, 4>> grid_viewports(int rows, int columns, int count);

/// The colour of value t in [0, 1] (clamped) of a map.
[[nodiscard]] std::array<double, 3> colour_of(ColourMap map, double t);

/// Renders and writes the PNG (width x height). Throws std::runtime_error when DISPLAY is unset
/// or writing fails.
void render_panel_figure(const PanelFigure& figure, const std::filesystem::path& png);

/// A round length for a scale bar near a fifth of `span` (1, 2 or 5 x 10^k m).
[[nodiscard]] double scale_bar_length(double span_m);

}  // namespace sphield::reports
