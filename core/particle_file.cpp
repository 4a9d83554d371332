// Reading the HDF5 particle files (schema in particle_file.hpp and geometry/README.md). Reading
// validates every dataset and attribute it takes (types, shapes, finite and positive values, ids
// in range); failures are one-line InputErrors naming the file (core/detail/hdf5_support.hpp).
#include "core/particle_file.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "core/detail/hdf5_support.hpp"
#include "core/input_error.hpp"

namespace sphield::core {

using namespace detail;

namespace {

/// What a dataset's values must satisfy.
enum class Rule { finite, positive };

class Reader {
 public:
  Reader(const std::filesystem::path& source, hid_t file) : source_(source), file_(file) {}

  [[nodiscard]] bool has_attribute(const char* name) const { return H5Aexists(file_, name) > 0; }

  Handle open_attribute(const char* name) const {
    if (!has_attribute(name))
      fail_read(source_, std::string("missing root attribute '") + name + "'");
    return checked(H5Aopen(file_, name, H5P_DEFAULT), H5Aclose, source_,
                   std::string("cannot open attribute '") + name + "'", true);
  }

  /// A scalar attribute of the given class (H5T_INTEGER or H5T_FLOAT), converted to mem_type.
  template <class T>
  T scalar_attribute(const char* name, hid_t mem_type, H5T_class_t expected) const {
    Handle attr = open_attribute(name);
    Handle type = checked(H5Aget_type(attr.get()), H5Tclose, source_, "attribute type", true);
    Handle space = checked(H5Aget_space(attr.get()), H5Sclose, source_, "attribute space", true);
    if (H5Tget_class(type.get()) != expected || H5Sget_simple_extent_npoints(space.get()) != 1) {
      fail_read(source_,
                fmt::format("root attribute '{}' is not a single {}", name,
                            expected == H5T_INTEGER ? "integer" : "floating-point number"));
    }
    T value{};
    if (H5Aread(attr.get(), mem_type, &value) < 0) {
      fail_read(source_, std::string("cannot read attribute '") + name + "'");
    }
    return value;
  }

  /// A finite double attribute >= 0.
  double non_negative_attribute(const char* name) const {
    const auto v = scalar_attribute<double>(name, H5T_NATIVE_DOUBLE, H5T_FLOAT);
    if (!std::isfinite(v) || v < 0) {
      throw InputError(input_error_text(source_.string(), 0, name, fmt::format("{}", v),
                                        "must be finite and >= 0"));
    }
    return v;
  }

  /// A string or string-array attribute, variable- or fixed-length.
  std::vector<std::string> strings_attribute(const char* name) const {
    Handle attr = open_attribute(name);
    Handle type = checked(H5Aget_type(attr.get()), H5Tclose, source_, "attribute type", true);
    if (H5Tget_class(type.get()) != H5T_STRING) {
      fail_read(source_, std::string("attribute '") + name + "' is not a string");
    }
    Handle space = checked(H5Aget_space(attr.get()), H5Sclose, source_, "attribute space", true);
    const hssize_t count = H5Sget_simple_extent_npoints(space.get());
    if (count < 0) fail_read(source_, std::string("attribute '") + name + "' has no extent");
    std::vector<std::string> out;
    if (count == 0) return out;
    const auto n = static_cast<std::size_t>(count);
    const htri_t variable = H5Tis_variable_str(type.get());
    if (variable < 0) fail_read(source_, std::string("attribute '") + name + "': bad string type");
    if (variable > 0) {
      Handle mem = vlen_string_type();
      std::vector<char*> ptrs(n, nullptr);
      if (H5Aread(attr.get(), mem.get(), ptrs.data()) < 0) {
        fail_read(source_, std::string("cannot read attribute '") + name + "'");
      }
      for (char* s : ptrs) out.emplace_back(s != nullptr ? s : "");
      H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, ptrs.data());
    } else {
      const std::size_t size = H5Tget_size(type.get());
      if (size == 0) fail_read(source_, std::string("attribute '") + name + "': bad string size");
      std::vector<char> buffer(n * size + 1, '\0');
      if (H5Aread(attr.get(), type.get(), buffer.data()) < 0) {
        fail_read(source_, std::string("cannot read attribute '") + name + "'");
      }
      for (std::size_t i = 0; i < n; ++i) {
        const char* s = buffer.data() + i * size;
        std::size_t len = 0;
        while (len < size && s[len] != '\0') ++len;
        out.emplace_back(s, len);
      }
    }
    return out;
  }

  std::string string_attribute(const char* name) const {
    auto v = strings_attribute(name);
    if (v.size() > 1) fail_read(source_, std::string("attribute '") + name + "' is not one string");
    return v.empty() ? std::string() : v.front();
  }

  /// Every root attribute outside the base schema that holds one string.
  std::map<std::string, std::string> optional_text() const {
    std::vector<std::string> names;
    hsize_t index = 0;
    const herr_t rc = H5Aiterate2(
        file_, H5_INDEX_NAME, H5_ITER_INC, &index,
        [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
          static_cast<std::vector<std::string>*>(data)->emplace_back(name);
          return 0;
        },
        &names);
    if (rc < 0) fail_read(source_, "cannot list the root attributes");
    std::map<std::string, std::string> text;
    for (const auto& name : names) {
      if (is_schema_attribute(name)) continue;
      Handle attr = open_attribute(name.c_str());
      Handle type = checked(H5Aget_type(attr.get()), H5Tclose, source_, "attribute type", true);
      if (H5Tget_class(type.get()) != H5T_STRING) continue;
      text[name] = string_attribute(name.c_str());
    }
    return text;
  }

  /// Shape of /particles/<name> (empty if it is not a dataset).
  std::vector<hsize_t> shape(hid_t group, const std::string& name) const {
    H5O_info_t info;
    if (H5Oget_info_by_name(group, name.c_str(), &info, H5P_DEFAULT) < 0) return {};
    if (info.type != H5O_TYPE_DATASET) return {};
    Handle set(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!set.valid()) return {};
    Handle space(H5Dget_space(set.get()), H5Sclose);
    if (!space.valid()) return {};
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank <= 0 || rank > 2) return std::vector<hsize_t>(rank > 2 ? 3 : 0, 0);
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0) return {};
    return dims;
  }

  /// Reads /particles/<name> of exactly rows x columns (columns 0: 1-D) into data; the stored
  /// type must be of the class of mem_type (floating point or integer).
  void dataset(hid_t group, const std::string& name, hid_t mem_type, void* data, std::size_t rows,
               std::size_t columns) const {
    if (H5Lexists(group, name.c_str(), H5P_DEFAULT) <= 0) {
      fail_read(source_, "missing dataset /particles/" + name);
    }
    const auto dims = shape(group, name);
    const bool ok = columns == 0 ? (dims.size() == 1 && dims[0] == rows)
                                 : (dims.size() == 2 && dims[0] == rows && dims[1] == columns);
    if (!ok) {
      std::string got;
      for (auto d : dims) got += (got.empty() ? "" : " x ") + std::to_string(d);
      fail_read(source_, fmt::format("dataset /particles/{} has shape [{}], expected [{}{}]", name,
                                     got, rows, columns == 0 ? "" : fmt::format(" x {}", columns)));
    }
    Handle set = checked(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose, source_,
                         "cannot open dataset /particles/" + name, true);
    Handle type = checked(H5Dget_type(set.get()), H5Tclose, source_,
                          "cannot read the type of /particles/" + name, true);
    const H5T_class_t want = H5Tget_class(mem_type);
    if (H5Tget_class(type.get()) != want) {
      fail_read(source_, fmt::format("dataset /particles/{} is not of {} type", name,
                                     want == H5T_INTEGER ? "integer" : "floating-point"));
    }
    if (rows > 0 && H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
      fail_read(source_, "cannot read dataset /particles/" + name);
    }
  }

  /// Throws InputError at the first value of /particles/<name> that breaks rule; values holds
  /// components per particle.
  void check(const std::string& name, const double* values, std::size_t count,
             std::size_t components, Rule rule) const {
    for (std::size_t k = 0; k < count; ++k) {
      const double v = values[k];
      const bool ok = rule == Rule::positive ? (std::isfinite(v) && v > 0) : std::isfinite(v);
      if (ok) continue;
      const std::size_t particle = k / components;
      const std::string where =
          components == 1 ? fmt::format("/particles/{}[{}]", name, particle)
                          : fmt::format("/particles/{}[{}][{}]", name, particle, k % components);
      throw InputError(
          input_error_text(source_.string(), 0, where, fmt::format("{}", v),
                           rule == Rule::positive ? "must be finite and > 0" : "must be finite"));
    }
  }

 private:
  const std::filesystem::path& source_;
  hid_t file_;
};

bool is_base_field(const std::string& name) {
  static const char* const base[] = {"position", "velocity",         "mass",
                                     "volume",   "smoothing_length", "density",
                                     "pressure", "material",         "body"};
  for (const char* b : base) {
    if (name == b) return true;
  }
  return false;
}

std::vector<std::string> group_members(const std::filesystem::path& file, hid_t group) {
  std::vector<std::string> names;
  const herr_t rc = H5Literate(
      group, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(name);
        return 0;
      },
      &names);
  if (rc < 0) fail_read(file, "cannot list /particles");
  return names;
}

/// The doubles of rows of N components, row after row (nullptr when there are none).
template <std::size_t N>
const double* flat(const std::vector<std::array<double, N>>& rows) {
  return rows.empty() ? nullptr : rows.front().data();
}

/// Ids must index their name list.
void check_ids(const std::filesystem::path& file, const char* field, const char* list,
               const std::vector<std::int32_t>& ids, std::size_t names) {
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] < 0 || static_cast<std::size_t>(ids[i]) >= names) {
      throw InputError(input_error_text(
          file.string(), 0, fmt::format("/particles/{}[{}]", field, i), std::to_string(ids[i]),
          fmt::format("has no entry in {} ({} names)", list, names)));
    }
  }
}

}  // namespace

ParticleSet read_particle_file(const std::filesystem::path& file) {
  return read_particle_file(file, nullptr);
}

namespace {

/// The root attributes: schema version, time, dimension, spacing, case text, names.
void read_root_attributes(const std::filesystem::path& file, const Reader& r, ParticleSet& p,
                          std::map<std::string, std::string>* root_text) {
  const auto version =
      r.scalar_attribute<std::int32_t>("schema_version", H5T_NATIVE_INT32, H5T_INTEGER);
  if (version != particle_schema_version) {
    throw InputError(
        input_error_text(file.string(), 0, "", "",
                         fmt::format("particle schema_version {}, this build reads version {}",
                                     version, particle_schema_version)));
  }
  p.time_s = r.non_negative_attribute("time_s");
  const std::string dimension = r.string_attribute("dimension");
  try {
    p.dimension = dimension_from_string(dimension);
  } catch (const std::invalid_argument& e) {
    throw InputError(input_error_text(file.string(), 0, "dimension", dimension, e.what()));
  }
  p.spacing_m = r.non_negative_attribute("spacing_m");
  p.case_toml = r.string_attribute("case_toml");
  p.body_names = r.strings_attribute("body_names");
  p.material_names = r.strings_attribute("material_names");
  if (root_text != nullptr) *root_text = r.optional_text();
}

/// The particle count: the length of /particles/mass, which must agree with the root's
/// particle_count and fit in a file of file_bytes.
std::size_t particle_count(const std::filesystem::path& file, const Reader& r, hid_t g,
                           std::uintmax_t file_bytes) {
  if (H5Lexists(g, "mass", H5P_DEFAULT) <= 0) fail_read(file, "missing dataset /particles/mass");
  const auto mass_shape = r.shape(g, "mass");
  if (mass_shape.size() != 1) fail_read(file, "dataset /particles/mass is not one-dimensional");
  const auto n = static_cast<std::size_t>(mass_shape[0]);
  // Stored data cannot be compressed beyond deflate's 1032:1, so a particle count whose mass
  // column alone could not fit in the file is a damaged file (and not worth the allocation).
  if (static_cast<double>(n) * 8.0 > 1032.0 * static_cast<double>(file_bytes) + 1e6) {
    fail_read(file, fmt::format("dataset /particles/mass claims {} particles, more than a "
                                "{}-byte file can hold",
                                n, file_bytes));
  }
  if (r.has_attribute("particle_count")) {
    const auto count =
        r.scalar_attribute<std::uint64_t>("particle_count", H5T_NATIVE_UINT64, H5T_INTEGER);
    if (count != n) {
      throw InputError(
          input_error_text(file.string(), 0, "particle_count", std::to_string(count),
                           fmt::format("differs from /particles/mass's {} entries", n)));
    }
  }
  return n;
}

/// The base datasets of /particles, checked (finite; mass, volume, h, density positive).
void read_base_fields(const Reader& r, hid_t g, std::size_t n, ParticleSet& p) {
  r.dataset(g, "position", H5T_NATIVE_DOUBLE, p.position.data(), n, 3);
  r.check("position", flat(p.position), 3 * n, 3, Rule::finite);
  r.dataset(g, "velocity", H5T_NATIVE_DOUBLE, p.velocity.data(), n, 3);
  r.check("velocity", flat(p.velocity), 3 * n, 3, Rule::finite);
  const auto scalar = [&](const char* name, std::vector<double>& v, Rule rule) {
    r.dataset(g, name, H5T_NATIVE_DOUBLE, v.data(), n, 0);
    r.check(name, v.data(), n, 1, rule);
  };
  scalar("mass", p.mass, Rule::positive);
  scalar("volume", p.volume, Rule::positive);
  scalar("smoothing_length", p.smoothing_length, Rule::positive);
  scalar("density", p.density, Rule::positive);
  scalar("pressure", p.pressure, Rule::finite);
  r.dataset(g, "material", H5T_NATIVE_INT32, p.material.data(), n, 0);
  r.dataset(g, "body", H5T_NATIVE_INT32, p.body.data(), n, 0);
}

/// Every other dataset of /particles: a per-particle scalar [N] or tensor [N x 6], finite.
void read_extra_fields(const std::filesystem::path& file, const Reader& r, hid_t g, std::size_t n,
                       ParticleSet& p) {
  for (const std::string& name : group_members(file, g)) {
    if (is_base_field(name)) continue;
    const auto dims = r.shape(g, name);
    if (dims.size() == 1 && dims[0] == n) {
      auto& values = p.scalars[name];
      values.resize(n);
      r.dataset(g, name, H5T_NATIVE_DOUBLE, values.data(), n, 0);
      r.check(name, values.data(), n, 1, Rule::finite);
    } else if (dims.size() == 2 && dims[0] == n && dims[1] == 6) {
      auto& values = p.tensors[name];
      values.resize(n);
      r.dataset(g, name, H5T_NATIVE_DOUBLE, values.data(), n, 6);
      r.check(name, flat(values), 6 * n, 6, Rule::finite);
    } else if (!dims.empty()) {
      fail_read(file, fmt::format("dataset /particles/{} is neither a per-particle scalar [{}] "
                                  "nor a tensor [{} x 6]",
                                  name, n, n));
    }
  }
}

}  // namespace

ParticleSet read_particle_file(const std::filesystem::path& file,
                               std::map<std::string, std::string>* root_text) {
  silence_hdf5();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) fail_read(file, "no such particle file");
  if (!std::filesystem::is_regular_file(file, ec)) fail_read(file, "not a regular file");
  const auto file_bytes = std::filesystem::file_size(file, ec);
  if (ec) fail_read(file, "cannot read the file size");
  if (H5Fis_hdf5(file.string().c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(input_error_text(file.string(), 0, "", "", "not an HDF5 file"));
  }
  Handle f = checked(H5Fopen(file.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, file,
                     "cannot open HDF5 file", true);
  const Reader r(file, f.get());
  ParticleSet p;
  read_root_attributes(file, r, p, root_text);
  if (H5Lexists(f.get(), "particles", H5P_DEFAULT) <= 0)
    fail_read(file, "missing group /particles");
  Handle group = checked(H5Gopen2(f.get(), "particles", H5P_DEFAULT), H5Gclose, file,
                         "cannot open group /particles", true);
  const std::size_t n = particle_count(file, r, group.get(), file_bytes);
  p.resize(n);
  read_base_fields(r, group.get(), n, p);
  read_extra_fields(file, r, group.get(), n, p);
  check_ids(file, "material", "material_names", p.material, p.material_names.size());
  check_ids(file, "body", "body_names", p.body, p.body_names.size());
  return p;
}

}  // namespace sphield::core
