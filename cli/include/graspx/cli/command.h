#pragma once
/// @file
/// Sub-command registry of the `graspx` executable.
///
/// Every sub-command lives in its own `cli/src/cmd_<name>.cpp` and registers
/// itself with GRASPX_REGISTER_COMMAND, so adding a command touches no other
/// file. A command's setup function declares its flags on the CLI11
/// sub-command and returns the function that runs it.
///
/// Error convention (interface.md): bad input is a core::InputError (thrown
/// by the libraries or by a command) whose message names the file, field or
/// value at fault; `main` prints it as `graspx: error: <message>` and exits 2.
/// Any other exception is an internal failure (exit 1).

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace CLI {
class App;
}

namespace graspx::cli {

/// Runs a parsed command; returns the process exit code.
using Runner = std::function<int()>;
/// Declares a command's flags on `app` and returns its runner.
using Setup = std::function<Runner(CLI::App& app)>;

struct Command {
  std::string name;
  std::string help;
  Setup setup;
};

/// All registered commands, sorted by name.
std::vector<Command> Commands();

/// Registers a command at static-initialisation time.
struct Registrar {
  Registrar(std::string name, std::string help, Setup setup);
};

/// Prints `doc` as the single JSON document on stdout (indented, newline).
void PrintJson(const nlohmann::json& doc);

/// Writes a non-fatal diagnostic `graspx: warning: <message>` to stderr.
void Warn(const std::string& message);

/// True when stderr is a terminal (progress bars are shown only then).
bool StderrIsTerminal();

}  // namespace graspx::cli

#define GRASPX_CONCAT_INNER(a, b) a##b
#define GRASPX_CONCAT(a, b) GRASPX_CONCAT_INNER(a, b)
/// GRASPX_REGISTER_COMMAND("name", "one-line help", setup_function)
#define GRASPX_REGISTER_COMMAND(name, help, setup)                                             \
  static const ::graspx::cli::Registrar GRASPX_CONCAT(graspx_registrar_, __LINE__)(name, help, \
                                                                                   setup)
