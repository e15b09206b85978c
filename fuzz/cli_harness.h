#pragma once
/// @file
/// Runs one `graspx` sub-command in process, as cli/src/main.cpp does (the
/// registered command's flags, parsed by CLI11, then its runner), for the
/// fuzz targets whose input is read inside a command. stdout and the
/// command's warnings on std::cerr are discarded (libFuzzer reports through
/// C stdio, which stays).
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "graspx/cli/command.h"

namespace graspx::fuzz {

/// Discards what the commands print (once per process).
inline void SilenceCommandOutput() {
  struct NullBuf : std::streambuf {
    int overflow(int c) override { return c; }
  };
  static NullBuf null;
  std::cout.rdbuf(&null);
  std::cerr.rdbuf(&null);
}

/// Runs `graspx <args...>`; returns the runner's exit code. Throws what the
/// command throws (the caller checks it against the contract); a CLI11
/// parse error is a bug of the harness and aborts.
inline int RunCommand(const std::vector<std::string>& args) {
  CLI::App app{"graspx", "graspx"};
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, cli::Runner>> runners;
  for (const auto& command : cli::Commands()) {
    if (command.name != args.at(0)) continue;
    CLI::App* sub = app.add_subcommand(command.name, command.help);
    runners.emplace_back(sub, command.setup(*sub));
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "fuzz harness: bad command line: %s\n", e.what());
    std::abort();
  }
  return runners.at(0).second();
}

}  // namespace graspx::fuzz
