// The binaries' shared main() frame (core/cli_main.hpp): exit statuses and the one-line errors.
#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/cli_main.hpp"
#include "core/input_error.hpp"

namespace core = sphield::core;

namespace {

// run_main on a fresh app with one required option and the given arguments.
int run(std::vector<std::string> args, const std::function<int()>& body,
        const core::MainSettings& settings = {}) {
  CLI::App app{"test program", "sphield-test"};
  core::add_version_flag(app);
  std::string input;
  app.add_option("INPUT", input, "input")->required();
  args.insert(args.begin(), "sphield-test");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return core::run_main(app, static_cast<int>(argv.size()), argv.data(), body, settings);
}

}  // namespace

TEST_CASE("run_main: the exit status of each outcome", "[unit]") {
  int calls = 0;
  const auto ok = [&] {
    ++calls;
    return 0;
  };
  CHECK(run({"in.toml"}, ok) == 0);
  CHECK(calls == 1);
  CHECK(run({"--help"}, ok) == 0);
  CHECK(run({"--version"}, ok) == 0);
  CHECK(run({}, ok) == core::exit_bad_input);  // INPUT missing
  CHECK(run({"in.toml", "--no-such-option"}, ok) == core::exit_bad_input);
  CHECK(calls == 1);                               // the body runs only after a good parse
  CHECK(run({"in.toml"}, [] { return 3; }) == 3);  // the body's own status
  CHECK(run({"in.toml"}, []() -> int { throw core::InputError("f.toml: key 'k': bad"); }) ==
        core::exit_bad_input);
  CHECK(run({"in.toml"}, []() -> int { throw std::runtime_error("disk full"); }) ==
        core::exit_failure);
  // The MPI ranks other than the coordinator fail the same way, silently.
  CHECK(run({}, ok, {.print = false}) == core::exit_bad_input);
  CHECK(core::run_guarded([]() -> int { throw core::InputError("x"); }, {.print = false}) ==
        core::exit_bad_input);
}
