// libFuzzer target: the problem YAML reader must throw InputError or succeed, never crash.
#include <cstdint>
#include <string>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/io/problem_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    osp::parseProblemYaml(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const osp::InputError&) {}
  return 0;
}
