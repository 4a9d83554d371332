// Fuzz target: the HDF5 particle-file reader (layouts and snapshots), structure-aware. libhdf5's
// own parser is not ours and crashes on corrupt bytes, so the input does not become the file:
// it drives the writer and then edits the written file through the HDF5 API: datasets dropped,
// resized, retyped or reshaped, values set to NaN, infinities, negatives, huge numbers and bad
// ids, root attributes dropped or replaced by other types and texts, /particles replaced.
// read_particle_file must throw InputError or return particles that keep the reader's promises
// (particle_file.hpp): consistent lengths, finite values, mass, volume, smoothing_length and
// density > 0, material and body ids within their name lists.
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "core/particle_file.hpp"
#include "fuzz_support.hpp"

namespace core = sphield::core;

namespace {

const std::vector<std::string> base_fields{"position", "velocity",         "mass",
                                           "volume",   "smoothing_length", "density",
                                           "pressure", "material",         "body"};
const std::vector<std::string> snapshot_fields{"volume_damage", "failed", "deviatoric_stress"};
const std::vector<std::string> root_attributes{
    "schema_version", "time_s",         "dimension",      "spacing_m", "case_toml",
    "body_names",     "material_names", "particle_count", "run_id",    "layout_fingerprint"};

double special_double(FuzzedDataProvider& in) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double specials[] = {
      std::nan(""), inf,   -inf,   -1.0,   0.0,
      -0.0,         1e300, -1e300, 1e-320, std::numeric_limits<double>::max(),
      2.5};
  if (in.ConsumeBool()) return in.PickValueInArray(specials);
  return in.ConsumeFloatingPoint<double>();
}

std::int64_t special_integer(FuzzedDataProvider& in) {
  const std::int64_t specials[] = {-1,
                                   0,
                                   1,
                                   2,
                                   3,
                                   1000,
                                   std::numeric_limits<std::int32_t>::max(),
                                   std::numeric_limits<std::int32_t>::min(),
                                   std::numeric_limits<std::int64_t>::max(),
                                   -4294967296LL};
  if (in.ConsumeBool()) return in.PickValueInArray(specials);
  return in.ConsumeIntegral<std::int64_t>();
}

core::ParticleSet valid_set(FuzzedDataProvider& in) {
  core::ParticleSet p;
  const auto dims = in.ConsumeIntegralInRange(0, 2);
  p.dimension = dims == 0   ? core::Dimension::planar
                : dims == 1 ? core::Dimension::axisymmetric
                            : core::Dimension::three_d;
  p.time_s = in.ConsumeBool() ? 0.0 : 1e-6;
  p.spacing_m = 1e-4;
  p.case_toml = in.ConsumeBool() ? "[case]\nname = \"fuzz\"\n" : "";
  p.body_names = {"projectile", "plate"};
  p.material_names = {"Al2017-T4", "Al6061-T6"};
  const std::size_t n = in.ConsumeIntegralInRange<std::size_t>(1, 40);
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = 1e-4 * static_cast<double>(i);
    p.position[i] = {x, 2.0 * x, dims == 2 ? x : 0.0};
    p.velocity[i] = {0.0, i % 2 == 0 ? 6500.0 : 0.0, 0.0};
    p.mass[i] = 1e-9;
    p.volume[i] = 3.7e-13;
    p.smoothing_length[i] = 1.3e-4;
    p.density[i] = 2700.0;
    p.pressure[i] = 0.0;
    p.material[i] = static_cast<std::int32_t>(i % 2);
    p.body[i] = static_cast<std::int32_t>(i % 2);
  }
  if (in.ConsumeBool()) {  // a snapshot's fields
    p.scalars["volume_damage"] = std::vector<double>(n, 0.1);
    p.scalars["failed"] = std::vector<double>(n, 0.0);
    p.tensors["deviatoric_stress"] = std::vector<std::array<double, 6>>(n, {1, 2, 3, 4, 5, 6});
  }
  return p;
}

std::string pick_dataset(FuzzedDataProvider& in) {
  if (in.ConsumeBool()) {
    return snapshot_fields[in.ConsumeIntegralInRange<std::size_t>(0, snapshot_fields.size() - 1)];
  }
  return base_fields[in.ConsumeIntegralInRange<std::size_t>(0, base_fields.size() - 1)];
}

// A new dataset /particles/NAME of a type and shape from the input, filled from the input.
void write_dataset(hid_t file, const std::string& name, FuzzedDataProvider& in) {
  const std::string path = "/particles/" + name;
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file, path.c_str(), H5P_DEFAULT);
  const int rank = in.ConsumeIntegralInRange(0, 3);
  hsize_t dims[3] = {in.ConsumeIntegralInRange<hsize_t>(0, 48),
                     in.ConsumeIntegralInRange<hsize_t>(0, 7),
                     in.ConsumeIntegralInRange<hsize_t>(1, 3)};
  const hid_t space = rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, nullptr);
  hsize_t count = 1;
  for (int k = 0; k < rank; ++k) count *= dims[k];
  const int type = in.ConsumeIntegralInRange(0, 4);
  const hid_t types[] = {H5T_NATIVE_DOUBLE, H5T_NATIVE_FLOAT, H5T_NATIVE_INT32, H5T_NATIVE_INT64,
                         H5T_NATIVE_UINT8};
  const hid_t set =
      H5Dcreate2(file, path.c_str(), types[type], space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (set >= 0) {
    if (type < 2) {
      std::vector<double> values(count);
      for (auto& v : values) v = special_double(in);
      H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    } else {
      std::vector<std::int64_t> values(count);
      for (auto& v : values) v = special_integer(in);
      H5Dwrite(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    }
    H5Dclose(set);
  }
  H5Sclose(space);
}

// Sets elements of an existing dataset to hostile values, keeping its type and shape.
void poke_dataset(hid_t file, const std::string& name, FuzzedDataProvider& in) {
  const std::string path = "/particles/" + name;
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0) return;
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (set < 0) return;
  const hid_t space = H5Dget_space(set);
  const hssize_t count = H5Sget_simple_extent_npoints(space);
  const hid_t type = H5Dget_type(set);
  const bool floating = H5Tget_class(type) == H5T_FLOAT;
  if (count > 0) {
    std::vector<double> d(static_cast<std::size_t>(count));
    std::vector<std::int64_t> k(static_cast<std::size_t>(count));
    const hid_t memory = floating ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
    void* buffer = floating ? static_cast<void*>(d.data()) : static_cast<void*>(k.data());
    if (H5Dread(set, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer) >= 0) {
      const int pokes = in.ConsumeIntegralInRange(1, 4);
      for (int j = 0; j < pokes; ++j) {
        const auto i =
            in.ConsumeIntegralInRange<std::size_t>(0, static_cast<std::size_t>(count) - 1);
        if (floating) {
          d[i] = special_double(in);
        } else {
          k[i] = special_integer(in);
        }
      }
      H5Dwrite(set, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
    }
  }
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(set);
}

void write_string_attribute(hid_t file, const char* name, const std::vector<std::string>& texts,
                            bool array) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  const hsize_t n = texts.size();
  const hid_t space = array ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_SCALAR);
  const hid_t attribute = H5Acreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (attribute >= 0) {
    std::vector<const char*> pointers;
    for (const auto& t : texts) pointers.push_back(t.c_str());
    if (!pointers.empty()) H5Awrite(attribute, type, pointers.data());
    H5Aclose(attribute);
  }
  H5Sclose(space);
  H5Tclose(type);
}

void replace_attribute(hid_t file, FuzzedDataProvider& in) {
  const std::string name =
      root_attributes[in.ConsumeIntegralInRange<std::size_t>(0, root_attributes.size() - 1)];
  if (H5Aexists(file, name.c_str()) > 0) H5Adelete(file, name.c_str());
  switch (in.ConsumeIntegralInRange(0, 4)) {
    case 0:  // dropped
      return;
    case 1: {  // a number
      const hid_t space = H5Screate(H5S_SCALAR);
      const hid_t attribute =
          H5Acreate2(file, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
      const double v = special_double(in);
      if (attribute >= 0) {
        H5Awrite(attribute, H5T_NATIVE_DOUBLE, &v);
        H5Aclose(attribute);
      }
      H5Sclose(space);
      return;
    }
    case 2: {  // an integer
      const hid_t space = H5Screate(H5S_SCALAR);
      const hid_t attribute =
          H5Acreate2(file, name.c_str(), H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT);
      const std::int64_t v = special_integer(in);
      if (attribute >= 0) {
        H5Awrite(attribute, H5T_NATIVE_INT64, &v);
        H5Aclose(attribute);
      }
      H5Sclose(space);
      return;
    }
    case 3:  // a text
      write_string_attribute(file, name.c_str(), {in.ConsumeRandomLengthString(64)}, false);
      return;
    default: {  // a list of texts
      std::vector<std::string> texts(in.ConsumeIntegralInRange(0, 4));
      for (auto& t : texts) t = in.ConsumeRandomLengthString(16);
      write_string_attribute(file, name.c_str(), texts, true);
      return;
    }
  }
}

void edit(hid_t file, FuzzedDataProvider& in) {
  const int edits = in.ConsumeIntegralInRange(1, 6);
  for (int e = 0; e < edits && in.remaining_bytes() > 0; ++e) {
    switch (in.ConsumeIntegralInRange(0, 5)) {
      case 0: {
        const std::string path = "/particles/" + pick_dataset(in);
        if (H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0)
          H5Ldelete(file, path.c_str(), H5P_DEFAULT);
        break;
      }
      case 1:
        write_dataset(file, pick_dataset(in), in);
        break;
      case 2:
        poke_dataset(file, pick_dataset(in), in);
        break;
      case 3:
        replace_attribute(file, in);
        break;
      case 4:
        write_dataset(file, in.ConsumeRandomLengthString(12), in);
        break;    // an unknown field
      default: {  // /particles is no group
        H5Ldelete(file, "/particles", H5P_DEFAULT);
        const hid_t space = H5Screate(H5S_SCALAR);
        const hid_t set = H5Dcreate2(file, "/particles", H5T_NATIVE_INT32, space, H5P_DEFAULT,
                                     H5P_DEFAULT, H5P_DEFAULT);
        if (set >= 0) H5Dclose(set);
        H5Sclose(space);
        break;
      }
    }
  }
}

bool positive_finite(const std::vector<double>& values) {
  for (const double v : values) {
    if (!(v > 0.0) || !std::isfinite(v)) return false;
  }
  return true;
}

bool finite(const std::vector<double>& values) {
  for (const double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

template <std::size_t N>
bool finite(const std::vector<std::array<double, N>>& values) {
  for (const auto& v : values) {
    for (const double c : v) {
      if (!std::isfinite(c)) return false;
    }
  }
  return true;
}

bool ids_within(const std::vector<std::int32_t>& ids, std::size_t names) {
  for (const auto id : ids) {
    if (id < 0 || static_cast<std::size_t>(id) >= names) return false;
  }
  return true;
}

void check_promises(const core::ParticleSet& p) {
  using sphield::fuzz::broken;
  try {
    p.check_consistent();
  } catch (const std::logic_error&) {
    broken("field lengths differ");
  }
  for (const auto& [name, values] : p.scalars) {
    if (values.size() != p.size()) broken("a scalar field's length differs");
    if (!finite(values)) broken("a scalar field holds a non-finite value");
  }
  for (const auto& [name, values] : p.tensors) {
    if (values.size() != p.size()) broken("a tensor field's length differs");
    if (!finite(values)) broken("a tensor field holds a non-finite value");
  }
  if (!finite(p.position) || !finite(p.velocity)) broken("position or velocity not finite");
  if (!finite(p.pressure)) broken("pressure not finite");
  if (!positive_finite(p.mass) || !positive_finite(p.volume) ||
      !positive_finite(p.smoothing_length) || !positive_finite(p.density)) {
    broken("mass, volume, smoothing_length or density not > 0 and finite");
  }
  if (!ids_within(p.material, p.material_names.size())) broken("a material id out of range");
  if (!ids_within(p.body, p.body_names.size())) broken("a body id out of range");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the reader's messages are what counts
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const auto file = sphield::fuzz::scratch() / "particles.h5";
  // The writer's file for these choices, written once (the writer costs most of an execution).
  const core::ParticleSet valid = valid_set(in);
  const auto base =
      sphield::fuzz::scratch() /
      ("base-" + core::to_string(valid.dimension) + "-" + std::to_string(valid.size()) +
       (valid.time_s > 0 ? "-t" : "") + (valid.case_toml.empty() ? "" : "-c") +
       (valid.scalars.empty() ? "" : "-s") + ".h5");
  if (!std::filesystem::exists(base)) core::write_particle_file(base, valid);
  std::filesystem::copy_file(base, file, std::filesystem::copy_options::overwrite_existing);
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (h5 < 0) sphield::fuzz::broken("the writer's file does not open");
  edit(h5, in);
  H5Fclose(h5);
  try {
    check_promises(core::read_particle_file(file));
  } catch (const core::InputError&) {
  }
  return 0;
}
