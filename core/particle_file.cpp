// HDF5 particle files through the HDF5 C API, with RAII handles (schema in particle_file.hpp and
// geometry/README.md). HDF5's automatic error printing is switched off: failures become one-line
// exceptions that name the file and carry HDF5's innermost message.
// Writing builds the file in memory (HDF5's core driver, no backing store) and hands the image to
// write_file_atomically(): HDF5 never writes to the disk itself, so a full disk is one IoError
// and never a half-closed HDF5 file (which crashed the library at exit). Reading validates every
// dataset and attribute it takes (types, shapes, finite and positive values, ids in range).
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

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"

namespace sphield::core {

namespace {

// ---- RAII -------------------------------------------------------------------------------------

/// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  ~Handle() { reset(); }
  void reset() {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = H5I_INVALID_HID;
  }
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

/// Switches HDF5's error printing off once per process.
void silence_hdf5() {
  static const bool silenced = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)silenced;
}

/// HDF5's innermost error description on the current stack ("" if none).
std::string hdf5_error_text() {
  std::string text;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* err, void* data) -> herr_t {
        if (n == 0 && err != nullptr && err->desc != nullptr) {
          *static_cast<std::string*>(data) = err->desc;
        }
        return 0;
      },
      &text);
  H5Eclear2(H5E_DEFAULT);
  return text;
}

/// Reader-side failures: InputError "FILE: what".
[[noreturn]] void fail_read(const std::filesystem::path& file, const std::string& what) {
  const std::string detail = hdf5_error_text();
  throw InputError(input_error_text(file.string(), 0, "", "",
                                    detail.empty() ? what : what + " (" + detail + ")"));
}

/// Writer-side failures: std::runtime_error "FILE: what".
[[noreturn]] void fail_write(const std::filesystem::path& file, const std::string& what) {
  const std::string detail = hdf5_error_text();
  throw std::runtime_error(file.string() + ": " + what +
                           (detail.empty() ? "" : " (" + detail + ")"));
}

Handle checked(hid_t id, Handle::Closer close, const std::filesystem::path& file,
               const std::string& what, bool reading) {
  if (id < 0) {
    if (reading) fail_read(file, what);
    fail_write(file, what);
  }
  return {id, close};
}

Handle vlen_string_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!t.valid() || H5Tset_size(t.get(), H5T_VARIABLE) < 0 ||
      H5Tset_cset(t.get(), H5T_CSET_UTF8) < 0) {
    throw std::runtime_error("HDF5: cannot make a string type (" + hdf5_error_text() + ")");
  }
  return t;
}

// ---- writing ----------------------------------------------------------------------------------

class Writer {
 public:
  Writer(const std::filesystem::path& target, hid_t file, int deflate_level)
      : target_(target), file_(file), deflate_level_(deflate_level) {}

  template <class T>
  void attribute(hid_t owner, const char* name, hid_t mem_type, hid_t file_type, const T& value) {
    Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, target_, "dataspace", false);
    Handle attr = checked(H5Acreate2(owner, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                          H5Aclose, target_, std::string("cannot create attribute ") + name, false);
    if (H5Awrite(attr.get(), mem_type, &value) < 0) {
      fail_write(target_, std::string("cannot write attribute ") + name);
    }
  }

  void string_attribute(hid_t owner, const char* name, const std::string& value) {
    const char* p = value.c_str();
    Handle type = vlen_string_type();
    attribute(owner, name, type.get(), type.get(), p);
  }

  void string_array_attribute(hid_t owner, const char* name, const std::vector<std::string>& v) {
    std::vector<const char*> ptrs;
    ptrs.reserve(v.size());
    for (const auto& s : v) ptrs.push_back(s.c_str());
    const hsize_t dims[1] = {static_cast<hsize_t>(v.size())};
    Handle space =
        checked(H5Screate_simple(1, dims, nullptr), H5Sclose, target_, "dataspace", false);
    Handle type = vlen_string_type();
    Handle attr =
        checked(H5Acreate2(owner, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose, target_, std::string("cannot create attribute ") + name, false);
    if (!ptrs.empty() && H5Awrite(attr.get(), type.get(), ptrs.data()) < 0) {
      fail_write(target_, std::string("cannot write attribute ") + name);
    }
  }

  /// One dataset of rows x columns (columns 0: a 1-D dataset), chunked and deflated when large.
  void dataset(hid_t group, const std::string& name, hid_t mem_type, hid_t file_type,
               const void* data, std::size_t rows, std::size_t columns, const char* unit) {
    const int rank = columns == 0 ? 1 : 2;
    const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(columns)};
    Handle space =
        checked(H5Screate_simple(rank, dims, nullptr), H5Sclose, target_, "dataspace", false);
    Handle plist =
        checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, target_, "property list", false);
    constexpr std::size_t chunk_rows = 65536;
    if (rows >= 1024 && deflate_level_ > 0) {
      const hsize_t chunk[2] = {static_cast<hsize_t>(std::min(rows, chunk_rows)),
                                static_cast<hsize_t>(columns)};
      bool ok = H5Pset_chunk(plist.get(), rank, chunk) >= 0;
      if (ok && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
        if (H5Zfilter_avail(H5Z_FILTER_SHUFFLE) > 0) ok = H5Pset_shuffle(plist.get()) >= 0;
        ok = ok && H5Pset_deflate(plist.get(), static_cast<unsigned>(deflate_level_)) >= 0;
      }
      if (!ok) fail_write(target_, "cannot set up compression of /particles/" + name);
    }
    Handle set = checked(H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                    plist.get(), H5P_DEFAULT),
                         H5Dclose, target_, "cannot create dataset /particles/" + name, false);
    if (rows > 0 && H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
      fail_write(target_, "cannot write dataset /particles/" + name);
    }
    if (unit != nullptr) string_attribute(set.get(), "unit", unit);
  }

  [[nodiscard]] hid_t file() const { return file_; }

 private:
  const std::filesystem::path& target_;
  hid_t file_;
  int deflate_level_;
};

void write_contents(const std::filesystem::path& target, hid_t file, const ParticleSet& p,
                    const ParticleFileOptions& options) {
  Writer w(target, file, options.deflate_level);
  const std::size_t n = p.size();
  const std::int32_t version = options.schema_version;
  w.attribute(file, "schema_version", H5T_NATIVE_INT32, H5T_STD_I32LE, version);
  w.attribute(file, "time_s", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, p.time_s);
  w.string_attribute(file, "dimension", to_string(p.dimension));
  w.attribute(file, "spacing_m", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, p.spacing_m);
  w.string_attribute(file, "case_toml", p.case_toml);
  w.string_array_attribute(file, "body_names", p.body_names);
  w.string_array_attribute(file, "material_names", p.material_names);
  const std::uint64_t count = n;
  w.attribute(file, "particle_count", H5T_NATIVE_UINT64, H5T_STD_U64LE, count);
  for (const auto& [name, text] : options.root_text) w.string_attribute(file, name.c_str(), text);

  Handle group = checked(H5Gcreate2(file, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                         H5Gclose, target, "cannot create group /particles", false);
  const hid_t g = group.get();
  const auto dbl = [&](const std::string& name, const std::vector<double>& v, const char* unit) {
    w.dataset(g, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, v.data(), n, 0, unit);
  };
  w.dataset(g, "position", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, p.position.data(), n, 3, "m");
  w.dataset(g, "velocity", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, p.velocity.data(), n, 3, "m/s");
  dbl("mass", p.mass, "kg");
  dbl("volume", p.volume, "m^3");
  dbl("smoothing_length", p.smoothing_length, "m");
  dbl("density", p.density, "kg/m^3");
  dbl("pressure", p.pressure, "Pa");
  w.dataset(g, "material", H5T_NATIVE_INT32, H5T_STD_I32LE, p.material.data(), n, 0, nullptr);
  w.dataset(g, "body", H5T_NATIVE_INT32, H5T_STD_I32LE, p.body.data(), n, 0, nullptr);
  for (const auto& [name, values] : p.scalars) dbl(name, values, nullptr);
  for (const auto& [name, values] : p.tensors) {
    w.dataset(g, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, values.data(), n, 6, nullptr);
  }
}

// ---- reading ----------------------------------------------------------------------------------

/// The root attributes of the base schema; any other root string attribute is optional text.
bool is_schema_attribute(const std::string& name) {
  static const char* const schema[] = {"schema_version", "time_s",        "dimension",
                                       "spacing_m",      "case_toml",     "body_names",
                                       "material_names", "particle_count"};
  for (const char* s : schema) {
    if (name == s) return true;
  }
  return false;
}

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

void write_particle_file(const std::filesystem::path& file, const ParticleSet& particles) {
  write_particle_file(file, particles, ParticleFileOptions{});
}

void write_particle_file(const std::filesystem::path& file, const ParticleSet& particles,
                         const ParticleFileOptions& options) {
  silence_hdf5();
  if (options.deflate_level < 0 || options.deflate_level > 9) {
    throw std::invalid_argument("write_particle_file: deflate_level must be in 0..9");
  }
  for (const auto& [name, text] : options.root_text) {
    if (is_schema_attribute(name) || name.empty()) {
      throw std::invalid_argument("write_particle_file: root_text may not use the name '" + name +
                                  "'");
    }
  }
  particles.check_consistent();
  std::string image;
  {
    Handle access = checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, file, "property list", false);
    // The in-memory file grows in steps of this size: about the uncompressed data, so that a
    // large file is allocated once rather than copied at every step.
    const std::size_t doubles_per_particle =
        3 + 3 + 5 + 1 + particles.scalars.size() + 6 * particles.tensors.size();
    const std::size_t grow_bytes = (std::size_t{1} << 20) +
                                   8 * doubles_per_particle * particles.size() +
                                   particles.case_toml.size();
    if (H5Pset_fapl_core(access.get(), grow_bytes, 0) < 0) fail_write(file, "no in-memory driver");
    Handle f = checked(H5Fcreate(file.string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get()),
                       H5Fclose, file, "cannot create the file in memory", false);
    write_contents(file, f.get(), particles, options);
    if (H5Fflush(f.get(), H5F_SCOPE_GLOBAL) < 0) fail_write(file, "cannot flush");
    const ssize_t size = H5Fget_file_image(f.get(), nullptr, 0);
    if (size <= 0) fail_write(file, "cannot take the file image");
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(f.get(), image.data(), image.size()) != size) {
      fail_write(file, "cannot take the file image");
    }
  }
  write_file_atomically(file, image);
}

ParticleSet read_particle_file(const std::filesystem::path& file) {
  return read_particle_file(file, nullptr);
}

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
  Reader r(file, f.get());

  ParticleSet p;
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

  if (H5Lexists(f.get(), "particles", H5P_DEFAULT) <= 0)
    fail_read(file, "missing group /particles");
  Handle group = checked(H5Gopen2(f.get(), "particles", H5P_DEFAULT), H5Gclose, file,
                         "cannot open group /particles", true);
  const hid_t g = group.get();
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
  p.resize(n);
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

  check_ids(file, "material", "material_names", p.material, p.material_names.size());
  check_ids(file, "body", "body_names", p.body, p.body_names.size());
  return p;
}

}  // namespace sphield::core
