#pragma once
// HDF5 through its C API for the particle files (particle_file.cpp reads, particle_file_write.cpp
// writes): RAII handles, HDF5's error printing switched off, failures as one-line exceptions that
// name the file and carry HDF5's innermost message. Internal to sphield::core.
#include <hdf5.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/input_error.hpp"

namespace sphield::core::detail {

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
inline void silence_hdf5() {
  static const bool silenced = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)silenced;
}

/// HDF5's innermost error description on the current stack ("" if none).
inline std::string hdf5_error_text() {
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
[[noreturn]] inline void fail_read(const std::filesystem::path& file, const std::string& what) {
  const std::string detail = hdf5_error_text();
  throw InputError(input_error_text(file.string(), 0, "", "",
                                    detail.empty() ? what : what + " (" + detail + ")"));
}

/// Writer-side failures: std::runtime_error "FILE: what".
[[noreturn]] inline void fail_write(const std::filesystem::path& file, const std::string& what) {
  const std::string detail = hdf5_error_text();
  throw std::runtime_error(file.string() + ": " + what +
                           (detail.empty() ? "" : " (" + detail + ")"));
}

inline Handle checked(hid_t id, Handle::Closer close, const std::filesystem::path& file,
                      const std::string& what, bool reading) {
  if (id < 0) {
    if (reading) fail_read(file, what);
    fail_write(file, what);
  }
  return {id, close};
}

inline Handle vlen_string_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!t.valid() || H5Tset_size(t.get(), H5T_VARIABLE) < 0 ||
      H5Tset_cset(t.get(), H5T_CSET_UTF8) < 0) {
    throw std::runtime_error("HDF5: cannot make a string type (" + hdf5_error_text() + ")");
  }
  return t;
}

/// The root attributes of the base schema; any other root string attribute is optional text.
inline bool is_schema_attribute(const std::string& name) {
  static const char* const schema[] = {"schema_version", "time_s",        "dimension",
                                       "spacing_m",      "case_toml",     "body_names",
                                       "material_names", "particle_count"};
  for (const char* s : schema) {
    if (name == s) return true;
  }
  return false;
}

}  // namespace sphield::core::detail
