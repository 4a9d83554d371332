#include "studies/case_runner.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "studies/process.hpp"

namespace sphield::studies {
namespace fs = std::filesystem;

namespace {

constexpr double rad_to_deg = 180.0 / std::numbers::pi;
constexpr const char* stop_when_settled_set = "solver.stop_when_settled=true";

fs::path find_binary(const std::string& name) {
  std::vector<fs::path> dirs;
  if (const char* bin = std::getenv("SPHIELD_BIN"); bin != nullptr && *bin != '\0') {
    dirs.emplace_back(bin);
  } else {
    dirs.push_back(executable_directory());
  }
  for (const auto& dir : dirs) {
    const fs::path p = dir / name;
    if (access(p.c_str(), X_OK) == 0) return fs::absolute(p);
  }
  throw std::runtime_error(fmt::format(
      "cannot find {} in {} ({})", name, dirs.front().string(),
      std::getenv("SPHIELD_BIN") ? "$SPHIELD_BIN" : "next to sphield-study; set SPHIELD_BIN"));
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "localhost";
  return name;
}

}  // namespace

fs::path find_toolchain_binary(const std::string& name) { return find_binary(name); }

Toolchain Toolchain::locate() {
  return {find_binary("sphield-layout"), find_binary("sphield-solve"), find_binary("sphield-post")};
}

std::string case_id(double velocity_m_s, double angle_rad, double diameter_m) {
  return fmt::format("v{:.6g}_a{:.6g}_d{:.6g}mm", velocity_m_s, angle_rad * rad_to_deg,
                     diameter_m * 1e3);
}

std::vector<std::string> projectile_overrides(double diameter_m, double velocity_m_s,
                                              double angle_rad) {
  return {fmt::format("projectile.diameter=\"{} m\"", diameter_m),
          fmt::format("projectile.velocity=\"{} m/s\"", velocity_m_s),
          fmt::format("projectile.angle=\"{} rad\"", angle_rad)};
}

CaseCommands case_commands(const CaseSpec& spec, const RunnerConfig& config) {
  CaseCommands c;
  const std::string case_file =
      (spec.case_file.empty() ? config.case_file : spec.case_file).string();
  c.layout = {case_file, "-o", "layout.h5"};
  c.solve = {case_file,
             "--layout",
             "layout.h5",
             "-o",
             "run/",
             "--threads",
             std::to_string(config.threads)};
  if (config.stop_when_settled) c.solve.insert(c.solve.end(), {"--set", stop_when_settled_set});
  for (const auto& o : spec.overrides) {
    c.layout.insert(c.layout.end(), {"--set", o});
    c.solve.insert(c.solve.end(), {"--set", o});
  }
  c.post = {"run/", "-o", "run/post.json"};
  return c;
}

namespace {
int read_attempts_file(const fs::path& case_directory) {
  std::ifstream in(case_directory / "attempts");
  int n = 0;
  if (in >> n) return n;
  return 0;
}
}  // namespace

int read_attempts(const fs::path& study_directory, const std::string& id) {
  return read_attempts_file(study_directory / "cases" / id);
}

namespace {

/// Makes the case directory and counts the attempt; clears what an interrupted attempt left
/// (result.json cannot be there: it is final). False (r failed, message set) when it cannot.
bool prepare_case_directory(const fs::path& dir, const CaseSpec& spec, const RunnerConfig& config,
                            CaseResult& r) {
  const bool own_directory = !config.case_directory.empty();
  try {
    fs::create_directories(dir);
    r.attempts =
        (own_directory ? read_attempts_file(dir) : read_attempts(config.study_directory, spec.id)) +
        1;
    write_file_atomically(dir / "attempts", std::to_string(r.attempts) + "\n");
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().filename() != "attempts") fs::remove_all(entry.path());
    }
  } catch (const std::exception& e) {
    r.verdict = Verdict::failed;
    r.message = std::string("cannot prepare the case directory: ") + e.what();
    return false;
  }
  return true;
}

/// Runs one stage (a toolchain binary) in the case directory, its output in NAME.log. False
/// (r failed, message set) when it does not exit 0.
bool run_stage(CaseResult& r, const fs::path& dir, const RunnerConfig& config,
               const std::string& name, const fs::path& exe, const std::vector<std::string>& args) {
  ProcessSpec p;
  p.executable = exe;
  p.arguments = args;
  p.working_directory = dir;
  p.log_file = dir / (name + ".log");
  p.environment = {{"OMP_NUM_THREADS", std::to_string(config.threads)}};
  if (config.on_stage) config.on_stage(name, p.log_file);
  const ProcessResult pr = run_process(p);
  r.wall_seconds += pr.wall_seconds;
  if (!pr.ok()) {
    r.verdict = Verdict::failed;
    r.message = fmt::format("{}: {} (see {}/{}.log)", exe.filename().string(), pr.describe(),
                            r.directory, name);
    return false;
  }
  return true;
}

/// Reads post.json into the verdict; false (verdict failed, message set) when it cannot.
bool evaluate_post(CaseResult& r, const fs::path& dir) {
  try {
    r.post = nlohmann::json::parse(read_text(dir / "run" / "post.json"));
    const auto& perforated = r.post.at("perforated");
    if (!perforated.is_boolean()) throw std::runtime_error("\"perforated\" is not a boolean");
    r.verdict = perforated.get<bool>() ? Verdict::perforated : Verdict::not_perforated;
    r.failure_mode = r.post.contains("failure_mode")
                         ? r.post.at("failure_mode").get<std::string>()
                         : (r.verdict == Verdict::perforated ? "perforation" : "none");
    r.message.clear();
  } catch (const std::exception& e) {
    r.verdict = Verdict::failed;
    r.failure_mode.clear();
    r.message = std::string("cannot read ") + r.directory + "/run/post.json: " + e.what();
    return false;
  }
  return true;
}

/// summary.json's stop_reason of the case's run ("" when absent or unreadable).
std::string stop_reason(const fs::path& dir) {
  try {
    const auto j = nlohmann::json::parse(read_text(dir / "run" / "summary.json"));
    if (j.contains("stop_reason") && j["stop_reason"].is_string())
      return j["stop_reason"].get<std::string>();
  } catch (const std::exception&) {
    // no summary: the continuation below reports it
  }
  return "";
}

/// Debris still on its way when the run ended: continues the run from its last checkpoint with
/// a later end time (the leading edge's distance to the rear wall at its speed, plus the
/// study's after-arrival time), up to config.max_extensions times; past them the case fails
/// with the reason (a run that ends before its verdict is decided is not a "held").
void continue_until_decided(CaseResult& r, const fs::path& dir, const CaseSpec& spec,
                            const RunnerConfig& config, const CaseCommands& cmd) {
  const double rear_wall_front_m =
      spec.rear_wall_front_m > 0 ? spec.rear_wall_front_m : config.rear_wall_front_m;
  const std::string threads = std::to_string(config.threads);
  for (int extension = 1; r.verdict == Verdict::not_perforated && rear_wall_front_m > 0;
       ++extension) {
    // A run the verdict monitor ended has its verdict: it ran for as long as it could change.
    if (stop_reason(dir).starts_with("settled")) break;
    const auto why = inconclusive_reason(r.post, rear_wall_front_m);
    if (!why) break;
    if (extension > config.max_extensions) {
      r.verdict = Verdict::failed;
      r.failure_mode.clear();
      r.message = *why;
      break;
    }
    double t_end = 0;
    try {
      t_end = nlohmann::json::parse(read_text(dir / "run" / "summary.json"))
                  .at("simulated_time_s")
                  .get<double>();
    } catch (const std::exception& e) {
      r.verdict = Verdict::failed;
      r.message = std::string("cannot read ") + r.directory + "/run/summary.json: " + e.what();
      return;
    }
    const double position = r.post["debris_cloud"]["leading_edge_position_m"].get<double>();
    const double speed = r.post["debris_cloud"]["leading_edge_velocity_m_s"].get<double>();
    const double new_end =
        t_end + 1.25 * (rear_wall_front_m - position) / speed + config.after_arrival_s;
    std::vector<std::string> solve = {
        cmd.solve.front(), "--restart", "run/checkpoint.h5", "-o", "run/", "--threads", threads};
    if (config.stop_when_settled) solve.insert(solve.end(), {"--set", stop_when_settled_set});
    for (const auto& o : spec.overrides) solve.insert(solve.end(), {"--set", o});
    solve.insert(solve.end(), {"--set", fmt::format("case.end_time=\"{} s\"", new_end)});
    const std::string tag = fmt::format("extend-{}", extension);
    {
      std::ofstream log(dir / "command.txt", std::ios::app);
      log << "# " << *why << "\n"
          << command_line(config.toolchain.solve, solve) << "\n"
          << command_line(config.toolchain.post, cmd.post) << "\n";
    }
    if (!run_stage(r, dir, config, "solve-" + tag, config.toolchain.solve, solve)) return;
    if (!run_stage(r, dir, config, "post-" + tag, config.toolchain.post, cmd.post)) return;
    if (!evaluate_post(r, dir)) return;
    r.extensions = extension;
  }
}

}  // namespace

CaseResult run_case(const CaseSpec& spec, const RunnerConfig& config) {
  CaseResult r;
  r.id = spec.id;
  r.diameter_m = spec.diameter_m;
  r.velocity_m_s = spec.velocity_m_s;
  r.angle_rad = spec.angle_rad;
  r.threads = config.threads;
  const bool own_directory = !config.case_directory.empty();
  r.directory = own_directory ? config.case_directory.string() : "cases/" + spec.id;
  r.host = host_name();
  const fs::path dir =
      own_directory ? config.case_directory : config.study_directory / "cases" / spec.id;
  if (!prepare_case_directory(dir, spec, config, r)) return r;
  const CaseCommands cmd = case_commands(spec, config);
  try {
    write_file_atomically(dir / "command.txt",
                          command_line(config.toolchain.layout, cmd.layout) + "\n" +
                              command_line(config.toolchain.solve, cmd.solve) + "\n" +
                              command_line(config.toolchain.post, cmd.post) + "\n");
  } catch (const std::exception& e) {
    r.verdict = Verdict::failed;
    r.message = std::string("cannot write the case's command.txt: ") + e.what();
    return r;
  }
  if (!run_stage(r, dir, config, "layout", config.toolchain.layout, cmd.layout)) return r;
  if (!run_stage(r, dir, config, "solve", config.toolchain.solve, cmd.solve)) return r;
  if (!run_stage(r, dir, config, "post", config.toolchain.post, cmd.post)) return r;
  if (!evaluate_post(r, dir)) return r;
  continue_until_decided(r, dir, spec, config, cmd);
  return r;
}

std::optional<std::string> inconclusive_reason(const nlohmann::json& post,
                                               double rear_wall_front_m) {
  auto number = [&](const char* section, const char* key) -> std::optional<double> {
    if (!post.is_object() || !post.contains(section) || !post[section].is_object())
      return std::nullopt;
    const auto& s = post[section];
    if (!s.contains(key) || !s[key].is_number()) return std::nullopt;
    return s[key].get<double>();
  };
  // Arrived: debris touched the wall (within its h of the front face: a coarse cloud may only
  // rebound from it); post.json files of older builds have only the mass past the face.
  auto reached = number("rear_wall_loading", "peak_debris_touching_mass_kg");
  if (!reached) reached = number("rear_wall_loading", "peak_debris_mass_kg");
  const auto position = number("debris_cloud", "leading_edge_position_m");
  const auto speed = number("debris_cloud", "leading_edge_velocity_m_s");
  if (!reached || *reached > 0 || !position || !speed) return std::nullopt;
  if (*position >= rear_wall_front_m || *speed <= 10.0) return std::nullopt;
  return fmt::format(
      "inconclusive: the debris cloud had not reached the rear wall when the run ended "
      "(leading edge at {:.1f} mm of {:.1f} mm, moving at {:.0f} m/s); lengthen the end time "
      "(study.timing) in a new study directory",
      *position * 1e3, rear_wall_front_m * 1e3, *speed);
}

nlohmann::json to_json(const CaseResult& r) {
  return {{"id", r.id},
          {"diameter_m", r.diameter_m},
          {"velocity_m_s", r.velocity_m_s},
          {"angle_rad", r.angle_rad},
          {"angle_deg", r.angle_rad * rad_to_deg},
          {"verdict", std::string(to_string(r.verdict))},
          {"perforated", r.verdict == Verdict::perforated},
          {"failure_mode", r.failure_mode},
          {"message", r.message},
          {"wall_seconds", r.wall_seconds},
          {"attempts", r.attempts},
          {"end_time_extensions", r.extensions},
          {"threads", r.threads},
          {"directory", r.directory},
          {"host", r.host},
          {"post", r.post}};
}

CaseResult case_result_from_json(const nlohmann::json& j) {
  CaseResult r;
  r.id = j.at("id").get<std::string>();
  r.diameter_m = j.at("diameter_m").get<double>();
  r.velocity_m_s = j.at("velocity_m_s").get<double>();
  r.angle_rad = j.at("angle_rad").get<double>();
  r.verdict = verdict_from_string(j.at("verdict").get<std::string>());
  r.failure_mode = j.at("failure_mode").get<std::string>();
  r.message = j.value("message", "");
  r.wall_seconds = j.at("wall_seconds").get<double>();
  r.attempts = j.at("attempts").get<int>();
  r.extensions = j.value("end_time_extensions", 0);
  r.threads = j.value("threads", 1);
  r.directory = j.at("directory").get<std::string>();
  r.host = j.value("host", "");
  r.post = j.value("post", nlohmann::json());
  return r;
}

std::optional<CaseResult> load_result(const fs::path& study_directory, const std::string& id) {
  const fs::path file = study_directory / "cases" / id / "result.json";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  try {
    CaseResult r = case_result_from_json(nlohmann::json::parse(read_text(file)));
    if (r.id != id) return std::nullopt;
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable: the case counts as unfinished and runs again
  }
}

void store_result(const fs::path& study_directory, const CaseResult& result) {
  const fs::path dir = study_directory / "cases" / result.id;
  fs::create_directories(dir);
  write_file_atomically(dir / "result.json", to_json(result).dump(2) + "\n");
}

}  // namespace sphield::studies
