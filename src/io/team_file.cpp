#include "object_search_planner/io/team_file.h"

#include <cmath>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/io/problem_yaml.h"
#include "object_search_planner/io/top_format.h"

namespace osp {

namespace {
bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
bool isYaml(const std::string& path) {
  return endsWith(path, ".yaml") || endsWith(path, ".yml") || endsWith(path, ".json");
}
}  // namespace

TeamProblem readTeamProblemFile(const std::string& path, std::size_t max_memory_mb) {
  if (endsWith(path, ".txt")) return readTop(path, max_memory_mb);
  if (isYaml(path)) {
    requireFileFitsMemory(path, kYamlBytesPerTextByte, max_memory_mb);
    const auto dir_end = path.find_last_of('/');
    TeamProblem t = parseTeamProblemYaml(readTextFile(path), path,
                                         dir_end == std::string::npos ? "." : path.substr(0, dir_end), max_memory_mb);
    if (t.name.empty()) {
      const std::string stem = dir_end == std::string::npos ? path : path.substr(dir_end + 1);
      t.name = stem.substr(0, stem.find_last_of('.'));
    }
    return t;
  }
  throw InputError(
      path + ": unknown team problem format (expected .txt (TOP), .yaml, .yml or .json; a .sop file with --robots)");
}

bool isTeamProblemFile(const std::string& path, std::size_t max_memory_mb) {
  if (endsWith(path, ".txt")) return true;
  if (!isYaml(path)) return false;
  try {
    requireFileFitsMemory(path, kYamlBytesPerTextByte, max_memory_mb);  // hasRobots parses it all
    return hasRobots(readTextFile(path));
  } catch (const InputError&) {
    return false;  // the one-robot reader says why it cannot read it
  }
}

TeamProblem teamFromOneRobot(const SearchProblem& problem, int robots, double tmax) {
  if (robots < 1) throw InputError("--robots: must be at least 1, got " + std::to_string(robots));
  if (!std::isfinite(tmax) || tmax < 0) throw InputError("budget: must be a finite number >= 0");
  TeamProblem t = identicalRobots(problem, robots, std::ceil(tmax / robots));
  validateTeamProblem(t);
  return t;
}

}  // namespace osp
