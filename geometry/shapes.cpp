// Plates, spheres, cylinders and closed triangle meshes (see shapes.hpp). This is the only
// translation unit of the geometry library that includes CGAL.
#include "geometry/shapes.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "core/input_error.hpp"

namespace sphield::geometry {
using core::input_error_text;
using core::InputError;

namespace {

constexpr double pi = std::numbers::pi;

/// Fraction of a solid centred on the lateral axes that the symmetry planes keep.
double symmetry_fraction(Dimension dimension, Symmetry symmetry) {
  if (dimension != Dimension::three_d) return 1.0;
  switch (symmetry) {
    case Symmetry::none:
      return 1.0;
    case Symmetry::half:
      return 0.5;
    case Symmetry::quarter:
      return 0.25;
  }
  return 1.0;
}

/// Max of (w cos(t) - u sin(t)) over the rectangle |u| <= half_width, w in [w0, w1].
double rectangle_leading_extent(double tilt, double half_width, double w0, double w1) {
  const double c = std::cos(tilt);
  return std::max(w0 * c, w1 * c) + half_width * std::abs(std::sin(tilt));
}

class PlateShape final : public Shape {
 public:
  PlateShape(double diameter, double thickness) : radius_(0.5 * diameter), thickness_(thickness) {}
  bool contains(const Vec3d& p) const override {
    return p[0] * p[0] + p[1] * p[1] <= radius_ * radius_ && p[2] >= 0.0 && p[2] <= thickness_;
  }
  Vec3d lower() const override { return {-radius_, -radius_, 0.0}; }
  Vec3d upper() const override { return {radius_, radius_, thickness_}; }
  double exact_volume(Dimension d, Symmetry s) const override {
    if (d == Dimension::planar) return 2.0 * radius_ * thickness_;  // x 1 m depth
    return pi * radius_ * radius_ * thickness_ * symmetry_fraction(d, s);
  }
  double leading_extent(double tilt, Dimension) const override {
    return rectangle_leading_extent(tilt, radius_, 0.0, thickness_);
  }
  double lateral_size() const override { return 2.0 * radius_; }
  std::string description() const override {
    return fmt::format("plate (disc) of diameter {:g} m, thickness {:g} m", 2 * radius_,
                       thickness_);
  }

 private:
  double radius_;
  double thickness_;
};

class SphereShape final : public Shape {
 public:
  explicit SphereShape(double diameter) : radius_(0.5 * diameter) {}
  bool contains(const Vec3d& p) const override {
    return p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= radius_ * radius_;
  }
  Vec3d lower() const override { return {-radius_, -radius_, -radius_}; }
  Vec3d upper() const override { return {radius_, radius_, radius_}; }
  double exact_volume(Dimension d, Symmetry s) const override {
    if (d == Dimension::planar) return pi * radius_ * radius_;  // the disc, x 1 m depth
    return 4.0 / 3.0 * pi * radius_ * radius_ * radius_ * symmetry_fraction(d, s);
  }
  double leading_extent(double, Dimension) const override { return radius_; }
  double lateral_size() const override { return 2.0 * radius_; }
  std::string description() const override {
    return fmt::format("sphere of diameter {:g} m", 2 * radius_);
  }

 private:
  double radius_;
};

class CylinderShape final : public Shape {
 public:
  CylinderShape(double diameter, double length) : radius_(0.5 * diameter), length_(length) {}
  bool contains(const Vec3d& p) const override {
    return p[0] * p[0] + p[1] * p[1] <= radius_ * radius_ && std::abs(p[2]) <= 0.5 * length_;
  }
  Vec3d lower() const override { return {-radius_, -radius_, -0.5 * length_}; }
  Vec3d upper() const override { return {radius_, radius_, 0.5 * length_}; }
  double exact_volume(Dimension d, Symmetry s) const override {
    if (d == Dimension::planar) return 2.0 * radius_ * length_;  // x 1 m depth
    return pi * radius_ * radius_ * length_ * symmetry_fraction(d, s);
  }
  double leading_extent(double tilt, Dimension) const override {
    return rectangle_leading_extent(tilt, radius_, -0.5 * length_, 0.5 * length_);
  }
  double lateral_size() const override { return 2.0 * radius_; }
  std::string description() const override {
    return fmt::format("cylinder of diameter {:g} m, length {:g} m", 2 * radius_, length_);
  }

 private:
  double radius_;
  double length_;
};

// ---- triangle meshes --------------------------------------------------------------------------

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Polygon = std::vector<Vec3d>;

/// Sutherland-Hodgman: the part of a convex polygon with coordinate `axis` >= 0. Points created
/// on the plane get exactly 0 there.
Polygon clip_non_negative(const Polygon& poly, int axis) {
  const auto a = static_cast<std::size_t>(axis);
  Polygon out;
  out.reserve(poly.size() + 2);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec3d& p = poly[i];
    const Vec3d& q = poly[(i + 1) % poly.size()];
    const bool p_in = p[a] >= 0.0;
    const bool q_in = q[a] >= 0.0;
    if (p_in) out.push_back(p);
    if (p_in != q_in) {
      const double t = p[a] / (p[a] - q[a]);
      Vec3d x{p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])};
      x[a] = 0.0;
      out.push_back(x);
    }
  }
  return out;
}

/// Sum over the fan triangles of a planar polygon of (area vector)[normal_axis] * centroid[axis],
/// i.e. the surface integral of x_axis n_normal_axis dA (axis < 0: of n_normal_axis dA).
double polygon_moment(const Polygon& poly, int normal_axis, int axis) {
  if (poly.size() < 3) return 0.0;
  const auto n = static_cast<std::size_t>(normal_axis);
  double sum = 0.0;
  const Vec3d& p0 = poly[0];
  for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
    const Vec3d& p1 = poly[i];
    const Vec3d& p2 = poly[i + 1];
    const Vec3d e1{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const Vec3d e2{p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    const Vec3d cross{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                      e1[0] * e2[1] - e1[1] * e2[0]};
    const double area_n = 0.5 * cross[n];
    if (axis < 0) {
      sum += area_n;
    } else {
      const auto a = static_cast<std::size_t>(axis);
      sum += area_n * (p0[a] + p1[a] + p2[a]) / 3.0;
    }
  }
  return sum;
}

class MeshShape final : public Shape {
 public:
  MeshShape(const std::filesystem::path& file, double scale) : file_(file) {
    const std::string name = file.string();
    auto fail = [&](const std::string& reason) -> InputError {
      return InputError(input_error_text(name, 0, "", "", reason));
    };
    if (!(scale > 0)) throw fail(fmt::format("mesh scale must be > 0 (got {:g})", scale));
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) throw fail("no such mesh file");
    namespace PMP = CGAL::Polygon_mesh_processing;
    if (!PMP::IO::read_polygon_mesh(name, mesh_, CGAL::parameters::verbose(false)) ||
        mesh_.is_empty()) {
      throw fail("cannot read a polygon mesh (expected STL, OFF, OBJ or PLY)");
    }
    if (!CGAL::is_triangle_mesh(mesh_)) PMP::triangulate_faces(mesh_);
    if (!CGAL::is_closed(mesh_)) {
      std::size_t border = 0;
      for (auto h : mesh_.halfedges()) border += mesh_.is_border(h) ? 1 : 0;
      throw fail(
          fmt::format("mesh is not closed ({} border edges); a projectile mesh must be a "
                      "closed surface",
                      border));
    }
    // Scale to metres, then centre the bounding box on the local origin.
    Vec3d lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
             std::numeric_limits<double>::max()};
    Vec3d hi{-lo[0], -lo[1], -lo[2]};
    for (auto v : mesh_.vertices()) {
      const Point& p = mesh_.point(v);
      for (std::size_t a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], scale * p[static_cast<int>(a)]);
        hi[a] = std::max(hi[a], scale * p[static_cast<int>(a)]);
      }
    }
    const Vec3d centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    for (auto v : mesh_.vertices()) {
      const Point& p = mesh_.point(v);
      mesh_.point(v) =
          Point(scale * p.x() - centre[0], scale * p.y() - centre[1], scale * p.z() - centre[2]);
    }
    for (std::size_t a = 0; a < 3; ++a) {
      upper_[a] = hi[a] - centre[a];
      lower_[a] = -upper_[a];
    }
    if (!PMP::is_outward_oriented(mesh_)) PMP::reverse_face_orientations(mesh_);
    triangles_.reserve(mesh_.number_of_faces());
    for (auto f : mesh_.faces()) {
      Polygon tri;
      for (auto v : CGAL::vertices_around_face(mesh_.halfedge(f), mesh_)) {
        const Point& p = mesh_.point(v);
        tri.push_back({p.x(), p.y(), p.z()});
      }
      triangles_.push_back(std::move(tri));
    }
    const double volume = exact_volume(Dimension::three_d, Symmetry::none);
    if (!(volume > 0)) throw fail("mesh encloses no volume (degenerate or inside-out)");
    inside_.emplace(mesh_);
  }

  bool contains(const Vec3d& p) const override {
    return (*inside_)(Point(p[0], p[1], p[2])) != CGAL::ON_UNBOUNDED_SIDE;
  }
  Vec3d lower() const override { return lower_; }
  Vec3d upper() const override { return upper_; }

  double exact_volume(Dimension d, Symmetry s) const override {
    double sum = 0.0;
    for (const Polygon& tri : triangles_) {
      switch (d) {
        case Dimension::planar:  // section area at v = 0: integral of n_v over the part v >= 0
          sum += polygon_moment(clip_non_negative(tri, 1), 1, -1);
          break;
        case Dimension::axisymmetric:  // integral of u over the half section u >= 0, v = 0
          sum += polygon_moment(clip_non_negative(clip_non_negative(tri, 1), 0), 1, 0);
          break;
        case Dimension::three_d: {  // volume of the kept part: integral of u n_u (div (u,0,0) = 1)
          Polygon part = tri;
          if (s != Symmetry::none) part = clip_non_negative(part, 0);
          if (s == Symmetry::quarter) part = clip_non_negative(part, 1);
          sum += polygon_moment(part, 0, 0);
          break;
        }
      }
    }
    return d == Dimension::axisymmetric ? 2.0 * pi * sum : sum;
  }

  double leading_extent(double tilt, Dimension d) const override {
    const double c = std::cos(tilt);
    const double s = std::sin(tilt);
    double best = -std::numeric_limits<double>::max();
    for (const Polygon& tri : triangles_) {
      if (d == Dimension::three_d) {
        for (const Vec3d& p : tri) best = std::max(best, p[2] * c - p[0] * s);
      } else {
        // The section's outline: points of the triangle on the plane v = 0.
        Polygon part = clip_non_negative(tri, 1);
        if (d == Dimension::axisymmetric) part = clip_non_negative(part, 0);
        for (const Vec3d& p : part) {
          if (p[1] == 0.0) best = std::max(best, p[2] * c - p[0] * s);
        }
      }
    }
    if (best == -std::numeric_limits<double>::max()) {
      throw InputError(input_error_text(file_.string(), 0, "", "",
                                        "mesh does not cross the section plane y = 0"));
    }
    return best;
  }
  double lateral_size() const override {
    return std::max(upper_[0] - lower_[0], upper_[1] - lower_[1]);
  }
  std::string description() const override {
    return fmt::format("mesh {} ({} triangles, bounding box {:g} x {:g} x {:g} m)", file_.string(),
                       triangles_.size(), upper_[0] - lower_[0], upper_[1] - lower_[1],
                       upper_[2] - lower_[2]);
  }

 private:
  std::filesystem::path file_;
  SurfaceMesh mesh_;
  std::vector<Polygon> triangles_;  // outward oriented, local coordinates
  Vec3d lower_{};
  Vec3d upper_{};
  std::optional<CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel>> inside_;
};

}  // namespace

std::unique_ptr<Shape> make_plate(double diameter, double thickness) {
  return std::make_unique<PlateShape>(diameter, thickness);
}
std::unique_ptr<Shape> make_sphere(double diameter) {
  return std::make_unique<SphereShape>(diameter);
}
std::unique_ptr<Shape> make_cylinder(double diameter, double length) {
  return std::make_unique<CylinderShape>(diameter, length);
}
std::unique_ptr<Shape> make_mesh_shape(const std::filesystem::path& file, double scale) {
  return std::make_unique<MeshShape>(file, scale);
}

}  // namespace sphield::geometry
