// Shared by the command-line tools: parses the arguments and runs the tool's body, turning parse
// errors and exceptions into one line on stderr and the documented exit codes (0 done, 2 bad
// input or a problem too large for the chosen method, 1 internal error).
#pragma once

#include <CLI/CLI.hpp>

#include <iostream>
#include <new>
#include <string>

#include "object_search_planner/core/errors.h"

namespace osp {

template <typename Body>
int runCli(const std::string& name, CLI::App& app, int argc, char** argv, Body body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  }
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const ProblemTooLarge& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << name << ": out of memory: the problem is too large for this method\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace osp
