#include "object_search_planner/io/problem_file.h"

#include "object_search_planner/core/errors.h"
#include "object_search_planner/io/problem_yaml.h"
#include "object_search_planner/io/sop_format.h"

namespace osp {

namespace {
bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

SearchProblem readProblemFile(const std::string& path, std::size_t max_memory_mb) {
  if (endsWith(path, ".sop")) return readSop(path, max_memory_mb);
  if (endsWith(path, ".yaml") || endsWith(path, ".yml") || endsWith(path, ".json"))
    return readProblemYaml(path, max_memory_mb);
  throw InputError(path + ": unknown problem format (expected .yaml, .yml, .json or .sop)");
}

}  // namespace osp
