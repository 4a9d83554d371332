#pragma once
// The solids a layout is made of, each in its own local frame (u, v, w): w is the body's axis
// (a plate's thickness direction, the projectile's velocity direction), u and v the lateral
// axes. The layout places a body by a translation and a tilt about v (see layout.cpp).
//
// Every shape is a 3-D solid; what a layout samples of it depends on the run's dimension:
//   planar        its section by the plane v = 0 (a sphere becomes a disc of the same diameter,
//                 a disc plate a rectangle of its width); measures are per metre of depth.
//   axisymmetric  the half section v = 0, u >= 0 (u is the radius r), revolved about w.
//   3d            the solid, cut by the symmetry planes u = 0 (half) and v = 0 (quarter).
// exact_volume() is the exact measure of that modelled part: analytic for plates, spheres and
// cylinders; for a triangle mesh, surface integrals over the mesh's triangles clipped by the
// cutting planes (divergence theorem), exact for the polyhedron up to round-off.
//
// Meshes are read through CGAL (STL, OFF, OBJ, PLY), must be closed triangle meshes, and are
// scaled by mesh_scale (file units -> m) and translated so that their bounding box is centred
// on the local origin. Point membership is CGAL::Side_of_triangle_mesh. The mesh's own +z axis
// is the local w axis (it points along the velocity).
#include <filesystem>
#include <memory>
#include <string>

#include "core/case.hpp"
#include "core/particle_set.hpp"

namespace sphield::geometry {

using core::Dimension;
using core::Symmetry;
using core::Vec3d;

class Shape {
 public:
  Shape() = default;
  Shape(const Shape&) = delete;
  Shape& operator=(const Shape&) = delete;
  virtual ~Shape() = default;

  /// Whether a local point lies inside the solid (points on the surface count as inside).
  [[nodiscard]] virtual bool contains(const Vec3d& local) const = 0;
  /// Local bounding box of the whole solid.
  [[nodiscard]] virtual Vec3d lower() const = 0;
  [[nodiscard]] virtual Vec3d upper() const = 0;
  /// Exact measure of the modelled part (see above): m^3, or m^2 x 1 m for planar sections.
  [[nodiscard]] virtual double exact_volume(Dimension dimension, Symmetry symmetry) const = 0;
  /// max over the modelled part of (w cos(tilt) - u sin(tilt)): how far the solid reaches
  /// ahead of its local origin along the stacking axis once tilted by `tilt` about v.
  [[nodiscard]] virtual double leading_extent(double tilt_rad, Dimension dimension) const = 0;
  /// Lateral size used for resolution warnings (diameter, or the mesh's bounding size).
  [[nodiscard]] virtual double lateral_size() const = 0;
  [[nodiscard]] virtual std::string description() const = 0;
};

/// A plate: the disc u^2 + v^2 <= (diameter/2)^2, 0 <= w <= thickness (a rectangle of width
/// `diameter` in planar sections).
[[nodiscard]] std::unique_ptr<Shape> make_plate(double diameter, double thickness);
/// A sphere centred on the local origin.
[[nodiscard]] std::unique_ptr<Shape> make_sphere(double diameter);
/// A right circular cylinder with its axis along w, centred on the local origin.
[[nodiscard]] std::unique_ptr<Shape> make_cylinder(double diameter, double length);
/// A closed triangle mesh from a file (see above). Throws InputError naming the file when it
/// cannot be read, is empty, is not a closed triangle mesh, or encloses no volume.
[[nodiscard]] std::unique_ptr<Shape> make_mesh_shape(const std::filesystem::path& file,
                                                     double scale);

}  // namespace sphield::geometry
