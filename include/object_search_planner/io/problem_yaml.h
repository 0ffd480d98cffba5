// The problem YAML format of DESIGN.md section 4 (also read from JSON, which is YAML's subset).
#pragma once

#include <iosfwd>
#include <string>

#include "object_search_planner/core/problem.h"

namespace osp {

/// Parses problem text; `source` names the file in error messages. Throws InputError
/// ("source:line:col: field: what is wrong") for malformed input; the result is validated.
SearchProblem parseProblemYaml(const std::string& text, const std::string& source);
SearchProblem readProblemYaml(const std::string& path);

/// Writes the problem with its full travel_time matrix, so it reads back identically.
void writeProblemYaml(const SearchProblem& problem, std::ostream& out);
void writeProblemYamlFile(const SearchProblem& problem, const std::string& path);

/// Reads a whole file; throws InputError naming the path when it cannot.
std::string readTextFile(const std::string& path);

}  // namespace osp
