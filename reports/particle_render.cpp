#include "reports/particle_render.hpp"

#include <fmt/format.h>
#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCoordinate.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVariant.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace sphield::reports {

namespace fs = std::filesystem;

namespace {

constexpr int strip_width_px = 250;  // colour bars
constexpr int title_height_px = 56;
constexpr int gap_px = 6;            // between panels
constexpr double panel_grey = 0.86;  // window background between panels

double clamp01(double t) { return std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0); }

vtkSmartPointer<vtkLookupTable> lookup_table(const ColourScale& scale) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  if (const auto* c = std::get_if<ContinuousScale>(&scale)) {
    constexpr int n = 256;
    lut->SetNumberOfTableValues(n);
    for (int k = 0; k < n; ++k) {
      const auto rgb = colour_of(c->map, static_cast<double>(k) / (n - 1));
      lut->SetTableValue(k, rgb[0], rgb[1], rgb[2], 1.0);
    }
    lut->SetTableRange(c->min, c->max > c->min ? c->max : c->min + 1.0);
    lut->SetRampToLinear();
  } else {
    const auto& cat = std::get<CategoricalScale>(scale);
    const auto n = static_cast<vtkIdType>(cat.labels.size());
    lut->SetNumberOfTableValues(n);
    for (vtkIdType k = 0; k < n; ++k) {
      const auto& rgb = cat.colours.at(static_cast<std::size_t>(k));
      lut->SetTableValue(k, rgb[0], rgb[1], rgb[2], 1.0);
      lut->SetAnnotation(vtkVariant(static_cast<double>(k)),
                         cat.labels[static_cast<std::size_t>(k)]);
    }
    lut->SetTableRange(0, static_cast<double>(std::max<vtkIdType>(n - 1, 1)));
    lut->IndexedLookupOn();
  }
  lut->Build();
  // Build() recomputes the table from the hue ramp for continuous tables: set the values again.
  if (const auto* c = std::get_if<ContinuousScale>(&scale)) {
    for (int k = 0; k < 256; ++k) {
      const auto rgb = colour_of(c->map, k / 255.0);
      lut->SetTableValue(k, rgb[0], rgb[1], rgb[2], 1.0);
    }
  } else {
    const auto& cat = std::get<CategoricalScale>(scale);
    for (std::size_t k = 0; k < cat.labels.size(); ++k) {
      lut->SetTableValue(static_cast<vtkIdType>(k), cat.colours[k][0], cat.colours[k][1],
                         cat.colours[k][2], 1.0);
    }
  }
  return lut;
}

/// DejaVu Sans when installed (it has the Greek letters and arrows VTK's built-in Arial lacks).
void style_text(vtkTextProperty* p, int size, bool bold) {
  static const fs::path regular = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  static const fs::path heavy = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
  std::error_code ec;
  const fs::path& file = bold ? heavy : regular;
  if (fs::is_regular_file(file, ec)) {
    p->SetFontFamily(VTK_FONT_FILE);
    p->SetFontFile(file.c_str());
    bold = false;  // the file is the bold face
  } else {
    p->SetFontFamilyToArial();
  }
  p->SetFontSize(size);
  p->SetColor(0.08, 0.08, 0.08);
  p->SetBold(bold);
  p->SetItalic(false);
  p->SetShadow(false);
}

vtkSmartPointer<vtkActor> lines_actor(const std::vector<std::array<double, 6>>& segments, double z,
                                      const std::array<double, 3>& colour, double width) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  for (const auto& s : segments) {
    const vtkIdType a = points->InsertNextPoint(s[0], s[1], z);
    const vtkIdType b = points->InsertNextPoint(s[3], s[4], z);
    const vtkIdType ids[2] = {a, b};
    lines->InsertNextCell(2, ids);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetLines(lines);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(colour[0], colour[1], colour[2]);
  actor->GetProperty()->SetLineWidth(static_cast<float>(width));
  actor->GetProperty()->LightingOff();
  return actor;
}

/// The particles as point sprites coloured through the panel's lookup table, at least 2 pixels
/// and one particle size across.
void add_particles(vtkRenderer* renderer, const Panel& panel, vtkLookupTable* lut,
                   double metres_per_px) {
  if (panel.points.xyz.empty()) return;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(panel.points.xyz.size()));
  vtkNew<vtkDoubleArray> values;
  values->SetName("value");
  values->SetNumberOfValues(static_cast<vtkIdType>(panel.points.values.size()));
  vtkNew<vtkCellArray> verts;
  for (std::size_t i = 0; i < panel.points.xyz.size(); ++i) {
    const auto& p = panel.points.xyz[i];
    points->SetPoint(static_cast<vtkIdType>(i), p[0], p[1], p[2]);
    values->SetValue(static_cast<vtkIdType>(i), panel.points.values[i]);
    const vtkIdType id = static_cast<vtkIdType>(i);
    verts->InsertNextCell(1, &id);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);
  poly->GetPointData()->SetScalars(values);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  mapper->SetLookupTable(lut);
  mapper->UseLookupTableScalarRangeOn();
  mapper->SetColorModeToMapScalars();
  mapper->SetScalarModeToUsePointData();
  mapper->ScalarVisibilityOn();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  const double size_px = std::max(2.0, std::ceil(1.05 * panel.particle_size_m / metres_per_px));
  actor->GetProperty()->SetPointSize(static_cast<float>(size_px));
  actor->GetProperty()->LightingOff();
  renderer->AddActor(actor);
}

/// The scale bar, bottom left of the visible box (centre cx, cy; half sizes half_w, half_h).
void add_scale_bar(vtkRenderer* renderer, double cx, double cy, double half_w, double half_h,
                   double metres_per_px) {
  const double bar = scale_bar_length(2 * half_w);
  const double bx = cx - half_w + 24 * metres_per_px, by = cy - half_h + 22 * metres_per_px;
  renderer->AddActor(
      lines_actor({{bx, by, 0, bx + bar, by, 0},
                   {bx, by - 5 * metres_per_px, 0, bx, by + 5 * metres_per_px, 0},
                   {bx + bar, by - 5 * metres_per_px, 0, bx + bar, by + 5 * metres_per_px, 0}},
                  0.02, {0, 0, 0}, 2.5));
  vtkNew<vtkTextActor> bar_label;
  bar_label->SetInput(bar >= 1e-3 ? fmt::format("{:g} mm", bar * 1e3).c_str()
                                  : fmt::format("{:g} µm", bar * 1e6).c_str());
  style_text(bar_label->GetTextProperty(), 16, false);
  bar_label->GetPositionCoordinate()->SetCoordinateSystemToWorld();
  bar_label->SetPosition(bx, by + 8 * metres_per_px);
  renderer->AddActor2D(bar_label);
}

void add_panel(vtkRenderWindow* window, const PanelFigure& figure, const Panel& panel,
               const std::vector<vtkSmartPointer<vtkLookupTable>>& tables) {
  // The panel's place in the window: the panel area is the window less the title and the strip.
  const double area_w = 1.0 - static_cast<double>(strip_width_px) / figure.width;
  const double area_h = 1.0 - static_cast<double>(title_height_px) / figure.height;
  const double gx = 0.5 * gap_px / figure.width, gy = 0.5 * gap_px / figure.height;
  const double vx0 = panel.viewport[0] * area_w + gx, vx1 = panel.viewport[2] * area_w - gx;
  const double vy0 = panel.viewport[1] * area_h + gy, vy1 = panel.viewport[3] * area_h - gy;
  vtkNew<vtkRenderer> renderer;
  renderer->SetLayer(1);
  renderer->PreserveColorBufferOff();
  renderer->SetViewport(vx0, vy0, vx1, vy1);
  renderer->SetBackground(1, 1, 1);
  window->AddRenderer(renderer);

  const double px_w = (vx1 - vx0) * figure.width, px_h = (vy1 - vy0) * figure.height;
  const ViewBox& v = panel.view;
  // Fit the view box: parallel scale is half the visible height.
  const double half_h = std::max(0.5 * v.height(), 0.5 * v.width() * px_h / std::max(px_w, 1.0));
  const double metres_per_px = 2 * half_h / std::max(px_h, 1.0);
  const double cx = 0.5 * (v.x0 + v.x1), cy = 0.5 * (v.y0 + v.y1);
  const double half_w = half_h * px_w / std::max(px_h, 1.0);

  const auto& lut = tables.at(panel.scale);
  add_particles(renderer, panel, lut, metres_per_px);

  // Layer outlines, above the particles.
  std::vector<std::array<double, 6>> segments;
  for (const auto& r : panel.outlines) {
    segments.push_back({r.x0, r.y0, 0, r.x1, r.y0, 0});
    segments.push_back({r.x1, r.y0, 0, r.x1, r.y1, 0});
    segments.push_back({r.x1, r.y1, 0, r.x0, r.y1, 0});
    segments.push_back({r.x0, r.y1, 0, r.x0, r.y0, 0});
  }
  if (!segments.empty()) renderer->AddActor(lines_actor(segments, 0.01, {0.35, 0.35, 0.35}, 1.2));

  add_scale_bar(renderer, cx, cy, half_w, half_h, metres_per_px);

  vtkNew<vtkTextActor> title;
  title->SetInput(panel.title.c_str());
  style_text(title->GetTextProperty(), 19, true);
  title->GetTextProperty()->SetVerticalJustificationToTop();
  title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  title->SetPosition(0.015, 0.975);
  renderer->AddActor2D(title);

  if (!panel.axis_note.empty()) {
    vtkNew<vtkTextActor> note;
    note->SetInput(panel.axis_note.c_str());
    style_text(note->GetTextProperty(), 15, false);
    note->GetTextProperty()->SetJustificationToRight();
    note->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    note->SetPosition(0.985, 0.02);
    renderer->AddActor2D(note);
  }

  vtkCamera* camera = renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  camera->SetFocalPoint(cx, cy, 0);
  camera->SetPosition(cx, cy, 1.0);
  camera->SetViewUp(0, 1, 0);
  camera->SetParallelScale(half_h);
  camera->SetClippingRange(0.5, 1.5);
}

void add_legend(vtkRenderer* strip, const CategoricalScale& scale, double top, double slot) {
  // Title, then one swatch and label per category, in the strip's normalised coordinates.
  vtkNew<vtkTextActor> title;
  title->SetInput(scale.title.c_str());
  style_text(title->GetTextProperty(), 18, true);
  title->GetTextProperty()->SetVerticalJustificationToTop();
  title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  title->SetPosition(0.08, top - 0.02 * slot);
  strip->AddActor2D(title);
  const double step = std::min(0.075, 0.8 * slot / std::max<std::size_t>(scale.labels.size(), 1));
  for (std::size_t k = 0; k < scale.labels.size(); ++k) {
    const double y1 = top - 0.06 - static_cast<double>(k) * step, y0 = y1 - 0.7 * step;
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(0.08, y0, 0);
    points->InsertNextPoint(0.26, y0, 0);
    points->InsertNextPoint(0.26, y1, 0);
    points->InsertNextPoint(0.08, y1, 0);
    vtkNew<vtkCellArray> polys;
    const vtkIdType ids[4] = {0, 1, 2, 3};
    polys->InsertNextCell(4, ids);
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetPolys(polys);
    vtkNew<vtkCoordinate> coordinate;
    coordinate->SetCoordinateSystemToNormalizedViewport();
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(poly);
    mapper->SetTransformCoordinate(coordinate);
    vtkNew<vtkActor2D> swatch;
    swatch->SetMapper(mapper);
    const auto& rgb = scale.colours.at(k);
    swatch->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
    strip->AddActor2D(swatch);
    vtkNew<vtkTextActor> label;
    label->SetInput(scale.labels[k].c_str());
    style_text(label->GetTextProperty(), 16, false);
    label->GetTextProperty()->SetVerticalJustificationToCentered();
    label->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    label->SetPosition(0.31, 0.5 * (y0 + y1));
    strip->AddActor2D(label);
  }
}

void add_strip(vtkRenderWindow* window, const PanelFigure& figure,
               const std::vector<vtkSmartPointer<vtkLookupTable>>& tables) {
  vtkNew<vtkRenderer> strip;
  strip->SetLayer(1);
  strip->PreserveColorBufferOff();
  const double x0 = 1.0 - static_cast<double>(strip_width_px) / figure.width;
  const double y1 = 1.0 - static_cast<double>(title_height_px) / figure.height;
  strip->SetViewport(x0, 0, 1, y1);
  strip->SetBackground(1, 1, 1);
  window->AddRenderer(strip);
  const double slot = 1.0 / static_cast<double>(figure.scales.size());
  for (std::size_t k = 0; k < figure.scales.size(); ++k) {
    const double top = 1.0 - static_cast<double>(k) * slot;
    if (const auto* cat = std::get_if<CategoricalScale>(&figure.scales[k])) {
      add_legend(strip, *cat, top, slot);
      continue;
    }
    const auto& scale = std::get<ContinuousScale>(figure.scales[k]);
    vtkNew<vtkTextActor> title;  // above the bar, clear of its top label
    title->SetInput(scale.title.c_str());
    style_text(title->GetTextProperty(), 18, true);
    title->GetTextProperty()->SetVerticalJustificationToTop();
    title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    title->SetPosition(0.08, top - 0.02 * slot);
    strip->AddActor2D(title);
    vtkNew<vtkScalarBarActor> bar;
    bar->SetLookupTable(tables[k]);
    bar->SetTitle(" ");
    bar->SetUnconstrainedFontSize(true);
    style_text(bar->GetTitleTextProperty(), 18, true);
    style_text(bar->GetLabelTextProperty(), 16, false);
    bar->SetNumberOfLabels(6);
    bar->SetLabelFormat("%.3g");
    bar->SetBarRatio(0.22);
    bar->SetTextPositionToSucceedScalarBar();
    bar->SetDrawAnnotations(false);
    bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    const double height = std::min(0.80 * slot, 0.7);
    bar->SetPosition(0.06, top - 0.07 * slot - height);
    bar->SetWidth(0.9);
    bar->SetHeight(height);
    bar->SetMaximumWidthInPixels(strip_width_px - 10);
    strip->AddActor2D(bar);
  }
}

}  // namespace

std::vector<std::array<double, 4>> grid_viewports(int rows, int columns, int count) {
  std::vector<std::array<double, 4>> out;
  for (int k = 0; k < count; ++k) {
    const int row = k / columns, column = k % columns;
    const double x0 = static_cast<double>(column) / columns,
                 x1 = static_cast<double>(column + 1) / columns;
    const double y1 = 1.0 - static_cast<double>(row) / rows,
                 y0 = 1.0 - static_cast<double>(row + 1) / rows;
    out.push_back({x0, y0, x1, y1});
  }
  return out;
}

std::array<double, 3> colour_of(ColourMap map, double t) {
  t = clamp01(t);
  if (map == ColourMap::viridis) {
    // Polynomial fit of matplotlib's viridis (Matt Zucker's, public domain).
    const double c[7][3] = {{0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
                            {0.1050930431085774, 1.404613529898575, 1.384590162594685},
                            {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
                            {-4.634230498983486, -5.799100973351585, -19.33244095627987},
                            {6.228269936347081, 14.17993336680509, 56.69055260068105},
                            {4.776384997670288, -13.74514537774601, -65.35303263337234},
                            {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
    std::array<double, 3> rgb{};
    for (int ch = 0; ch < 3; ++ch) {
      double v = c[6][ch];
      for (int k = 5; k >= 0; --k) v = c[k][ch] + t * v;
      rgb[static_cast<std::size_t>(ch)] = clamp01(v);
    }
    return rgb;
  }
  // Turbo (Mikhailov 2019, Google), its published polynomial approximation, from t = 0.1 so that
  // material at rest is blue rather than near-black.
  t = 0.1 + 0.9 * t;
  const double t2 = t * t, t3 = t2 * t, t4 = t2 * t2, t5 = t4 * t;
  const double r = 0.13572138 + 4.61539260 * t - 42.66032258 * t2 + 132.13108234 * t3 -
                   152.94239396 * t4 + 59.28637943 * t5;
  const double g = 0.09140261 + 2.19418839 * t + 4.84296658 * t2 - 14.18503333 * t3 +
                   4.27729857 * t4 + 2.82956604 * t5;
  const double b = 0.10667330 + 12.64194608 * t - 60.58204836 * t2 + 110.36276771 * t3 -
                   89.90310912 * t4 + 27.34824973 * t5;
  return {clamp01(r), clamp01(g), clamp01(b)};
}

double scale_bar_length(double span_m) {
  const double target = std::max(span_m / 5.0, 1e-9);
  const double decade = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * decade <= target) return m * decade;
  }
  return decade;
}

void render_panel_figure(const PanelFigure& figure, const fs::path& png) {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    throw std::runtime_error(
        "no X display for VTK rendering (DISPLAY is unset; run under xvfb-run -a)");
  }
  if (figure.scales.empty()) throw std::runtime_error("a particle figure needs a colour scale");
  std::vector<vtkSmartPointer<vtkLookupTable>> tables;
  for (const auto& s : figure.scales) tables.push_back(lookup_table(s));

  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetNumberOfLayers(2);
  window->SetSize(figure.width, figure.height);
  window->SetAlphaBitPlanes(0);

  vtkNew<vtkRenderer> base;
  base->SetLayer(0);
  base->SetViewport(0, 0, 1, 1);
  base->SetBackground(panel_grey, panel_grey, panel_grey);
  window->AddRenderer(base);
  vtkNew<vtkRenderer> title_strip;
  title_strip->SetLayer(1);
  title_strip->PreserveColorBufferOff();
  title_strip->SetViewport(0, 1.0 - static_cast<double>(title_height_px) / figure.height, 1, 1);
  title_strip->SetBackground(1, 1, 1);
  window->AddRenderer(title_strip);
  vtkNew<vtkTextActor> title;
  title->SetInput(figure.title.c_str());
  style_text(title->GetTextProperty(), 24, true);
  title->GetTextProperty()->SetJustificationToCentered();
  title->GetTextProperty()->SetVerticalJustificationToCentered();
  title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  title->SetPosition(0.5, 0.5);
  title_strip->AddActor2D(title);

  for (const auto& panel : figure.panels) add_panel(window, figure, panel, tables);
  add_strip(window, figure, tables);

  window->Render();
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(window);
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  capture->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(png.c_str());
  writer->SetInputConnection(capture->GetOutputPort());
  writer->Write();
  if (writer->GetErrorCode() != 0) throw std::runtime_error("cannot write " + png.string());
}

}  // namespace sphield::reports
