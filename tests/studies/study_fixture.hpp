#pragma once
// A throw-away study directory for the study tests: mock materials (density only), the
// Christiansen 1993 fig. 2 Whipple case under mock names, a study file, and a bin folder whose
// sphield-layout/-solve/-post are links to the mock toolchain.
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sphield::studies::testing {

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

/// The mock Whipple case: 1.27 mm bumper (ρ 2713), 102 mm gap, 3.2 mm rear wall (ρ 2851),
/// projectile ρ 2800 — the shield of mock_threshold.hpp.
inline const char* mock_case_toml = R"(# mock Whipple case (Christiansen 1993 fig. 2 geometry)
[case]
name = "mock-whipple"
dimension = "axisymmetric"
spacing = "0.1 mm"
end_time = "30 us"

[projectile]
material = "MockAl2017"
shape = "sphere"
diameter = "3 mm"
velocity = "6.5 km/s"
angle = "0 deg"
standoff = "0.5 mm"

[[layer]]
name = "bumper"
material = "MockAl6061"
thickness = "1.27 mm"
width = "80 mm"

[[layer]]
name = "rear_wall"
material = "MockAl2219"
thickness = "3.2 mm"
gap = "102 mm"
width = "80 mm"
)";

/// A small bisection study over the mock case.
inline std::string mock_study_toml(const std::string& extra_study_keys = "",
                                   const std::string& tail = "") {
  return std::string(R"([study]
name = "mock"
case = "cases/mock-whipple.toml"
mode = "bisection"
velocities = ["3 km/s", "5 km/s", "7 km/s"]
)") + extra_study_keys +
         R"(
[study.bisection]
relative_tolerance = 0.05

[study.resolution]
rule = "fixed"

[study.ble]
model = "whipple"
rear_wall_yield = "57 ksi"
)" + tail;
}

class StudyFixture {
 public:
  StudyFixture() {
    static std::atomic<int> counter{0};
    root_ = std::filesystem::temp_directory_path() /
            ("sphield-study-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(root_);
    write_file(root_ / "materials" / "MockAl2017.toml",
               "[material]\nname = \"MockAl2017\"\ndensity = \"2800 kg/m^3\"\n");
    write_file(root_ / "materials" / "MockAl6061.toml",
               "[material]\nname = \"MockAl6061\"\ndensity = \"2713 kg/m^3\"\n");
    write_file(root_ / "materials" / "MockAl2219.toml",
               "[material]\nname = \"MockAl2219\"\ndensity = \"2851 kg/m^3\"\n");
    write_file(root_ / "cases" / "mock-whipple.toml", mock_case_toml);
    if (const char* m = std::getenv("SPHIELD_MATERIALS")) saved_materials_ = m;
    setenv("SPHIELD_MATERIALS", (root_ / "materials").c_str(), 1);
  }
  ~StudyFixture() {
    if (saved_materials_.empty()) {
      unsetenv("SPHIELD_MATERIALS");
    } else {
      setenv("SPHIELD_MATERIALS", saved_materials_.c_str(), 1);
    }
    std::error_code ec;
    if (std::getenv("SPHIELD_KEEP_TEST_DIRS") == nullptr) std::filesystem::remove_all(root_, ec);
  }
  StudyFixture(const StudyFixture&) = delete;
  StudyFixture& operator=(const StudyFixture&) = delete;

  [[nodiscard]] const std::filesystem::path& root() const { return root_; }
  std::filesystem::path write_study(const std::string& name, const std::string& text) const {
    const auto p = root_ / name;
    write_file(p, text);
    return p;
  }
  /// bin/ with the three toolchain names linked to the mock; returns the folder.
  std::filesystem::path mock_bin(const std::filesystem::path& mock_executable) const {
    const auto bin = root_ / "bin";
    std::filesystem::create_directories(bin);
    for (const char* name : {"sphield-layout", "sphield-solve", "sphield-post"}) {
      std::filesystem::create_symlink(mock_executable, bin / name);
    }
    return bin;
  }

 private:
  std::filesystem::path root_;
  std::string saved_materials_;
};

}  // namespace sphield::studies::testing
