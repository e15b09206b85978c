#include "graspx/cli/command.h"

#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>

namespace graspx::cli {
namespace {

std::vector<Command>& Registry() {
  static std::vector<Command> registry;
  return registry;
}

}  // namespace

Registrar::Registrar(std::string name, std::string help, Setup setup) {
  Registry().push_back({std::move(name), std::move(help), std::move(setup)});
}

std::vector<Command> Commands() {
  std::vector<Command> commands = Registry();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  return commands;
}

void PrintJson(const nlohmann::json& doc) {
  std::cout << doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  std::cout.flush();
}

void Warn(const std::string& message) { std::cerr << "graspx: warning: " << message << '\n'; }

bool StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

}  // namespace graspx::cli
