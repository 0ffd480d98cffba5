// The nodes' parameter tables (io/parameter_table.h) for people and scripts:
//   object_search_params --markdown [NODE]  doc/ros.md's parameter table of NODE: planner (the
//                                           default), executor or identifier
//   object_search_params --check FILE       every key of FILE is a planner parameter with a valid
//                                           value; a file of several nodes (config/demo.yaml):
//                                           its planner, executor and identifier sections
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/io/planner_params.h"

namespace {

// A file of several nodes has a section (a mapping) per node.
bool hasSection(const std::string& path, const char* section) {
  try {
    const YAML::Node r = YAML::LoadFile(path);
    return r.IsMap() && r[section] && r[section].IsMap();
  } catch (const YAML::Exception&) {
    return false;  // readPlannerParams says what is wrong with the file
  }
}

template <typename Read>
void checkNoUnknown(const std::string& path, const char* what, Read read) {
  std::vector<std::string> unknown;
  read(path, &unknown);
  if (!unknown.empty()) throw osp::InputError(path + ": " + unknown.front() + ": not " + what + " parameter");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string usage = "usage: object_search_params --markdown [planner|executor|identifier] | --check FILE";
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if ((args.size() == 1 || args.size() == 2) && args[0] == "--markdown") {
      const std::string node = args.size() == 2 ? args[1] : "planner";
      if (node == "planner")
        std::cout << osp::parameterTableMarkdown();
      else if (node == "executor")
        std::cout << osp::paramTableMarkdown<osp::ExecutorParams>();
      else if (node == "identifier")
        std::cout << osp::paramTableMarkdown<osp::IdentifierParams>();
      else
        throw osp::InputError("--markdown: unknown node '" + node + "' (planner, executor or identifier)");
      return 0;
    }
    if (args.size() == 2 && args[0] == "--check") {
      std::error_code ec;
      if (std::filesystem::is_directory(args[1], ec)) throw osp::InputError("--check: " + args[1] + ": is a directory");
      checkNoUnknown(args[1], "a planner", [](const std::string& f, auto* u) { osp::readPlannerParams(f, u); });
      if (hasSection(args[1], "object_search_executor"))
        checkNoUnknown(args[1], "an executor", [](const std::string& f, auto* u) { osp::readExecutorParams(f, u); });
      if (hasSection(args[1], "object_search_identifier"))
        checkNoUnknown(args[1], "an identifier",
                       [](const std::string& f, auto* u) { osp::readIdentifierParams(f, u); });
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
