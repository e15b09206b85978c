// graspx: grasp-experience planning toolkit, command-line entry point.
#include <csignal>
#include <exception>
#include <iostream>
#include <map>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "graspx/cli/command.h"
#include "graspx/core/input_error.h"

namespace {

int Error(const std::string& message, int code) {
  std::cerr << "graspx: error: " << message << '\n';
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{
      "graspx: grasp-experience planning (objects, hands, kinematic and dynamic grasp "
      "simulation, wrench-space quality, SQLite experience database)",
      "graspx"};
  app.set_version_flag("--version", GRASPX_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  std::map<const CLI::App*, graspx::cli::Runner> runners;
  try {
    for (const auto& command : graspx::cli::Commands()) {
      CLI::App* sub = app.add_subcommand(command.name, command.help);
      runners[sub] = command.setup(*sub);
    }
  } catch (const std::exception& e) {
    return Error(std::string("internal: ") + e.what(), 1);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return Error(e.what(), 2);
  }

  try {
    for (const CLI::App* sub : app.get_subcommands()) {
      auto it = runners.find(sub);
      if (it != runners.end()) return it->second();
    }
    return Error("no command given (see graspx --help)", 2);
  } catch (const graspx::core::InputError& e) {  // user input at fault
    return Error(e.what(), 2);
  } catch (const std::bad_alloc&) {
    return Error("out of memory", 1);
  } catch (const std::exception& e) {
    return Error(std::string("internal: ") + e.what(), 1);
  }
}
