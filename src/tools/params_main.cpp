// The planner's parameter table (io/parameter_table.h) for people and scripts:
//   object_search_params --markdown      the README's parameter table
//   object_search_params --check FILE    every key of FILE is a planner parameter with a valid value
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/io/planner_params.h"

int main(int argc, char** argv) {
  const std::string usage = "usage: object_search_params --markdown | --check FILE";
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.size() == 1 && args[0] == "--markdown") {
      std::cout << osp::parameterTableMarkdown();
      return 0;
    }
    if (args.size() == 2 && args[0] == "--check") {
      std::error_code ec;
      if (std::filesystem::is_directory(args[1], ec)) throw osp::InputError("--check: " + args[1] + ": is a directory");
      std::vector<std::string> unknown;
      osp::readPlannerParams(args[1], &unknown);
      if (!unknown.empty()) throw osp::InputError(args[1] + ": " + unknown.front() + ": not a planner parameter");
      std::cout << args[1] << ": ok\n";
      return 0;
    }
    if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
      std::cout << usage << "\n";
      return 0;
    }
    std::cerr << "object_search_params: " << usage << "\n";
    return 2;
  } catch (const osp::InputError& e) {
    std::cerr << "object_search_params: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {  // e.g. an unreadable file: still one line, never an abort
    std::cerr << "object_search_params: " << e.what() << "\n";
    return 2;
  }
}
