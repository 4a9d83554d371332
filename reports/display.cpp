#include "reports/display.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "reports/gnuplot.hpp"

namespace sphield::reports {

namespace {
constexpr const char* marker = "SPHIELD_REPORT_XVFB";
}

bool display_available() {
  const char* display = std::getenv("DISPLAY");
  return display != nullptr && *display != '\0';
}

bool running_under_report_xvfb() {
  const char* value = std::getenv(marker);
  return value != nullptr && *value != '\0';
}

std::string reexec_under_xvfb(int argc, char** argv) {
  if (display_available()) return "";
  if (running_under_report_xvfb()) return "xvfb-run started no X server (DISPLAY is still unset)";
  const auto xvfb_run = find_program("xvfb-run");
  if (!xvfb_run)
    return "no X display (DISPLAY is unset) and no xvfb-run (Debian: apt-get install xvfb xauth)";
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "cannot find the running executable (/proc/self/exe) to restart it under xvfb-run";
  std::vector<std::string> args = {xvfb_run->string(), "-a", "-s", "-screen 0 2560x1600x24",
                                   self.string()};
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  std::vector<char*> pointers;
  for (auto& a : args) pointers.push_back(a.data());
  pointers.push_back(nullptr);
  ::setenv(marker, "1", 1);
  ::execv(xvfb_run->c_str(), pointers.data());
  ::unsetenv(marker);
  return std::string("cannot run xvfb-run: ") + std::strerror(errno);
}

}  // namespace sphield::reports
