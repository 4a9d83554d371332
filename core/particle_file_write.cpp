// Writing the HDF5 particle files (schema in particle_file.hpp and geometry/README.md): the file
// is built in memory (HDF5's core driver, no backing store) and its image handed to
// write_file_atomically(): HDF5 never writes to the disk itself, so a full disk is one IoError
// and never a half-closed HDF5 file (which crashed the library at exit).
#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/detail/hdf5_support.hpp"
#include "core/particle_file.hpp"

namespace sphield::core {

using namespace detail;

namespace {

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

}  // namespace sphield::core
