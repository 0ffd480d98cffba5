// The problem YAML format of doc/DESIGN.md section 4 (also read from JSON, which is YAML's subset).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "object_search_planner/core/problem.h"
#include "object_search_planner/core/solvers/solver.h"
#include "object_search_planner/core/team.h"

namespace osp {

/// Loading within SolveOptions::max_memory_mb (doc/DESIGN.md section 5), checked before parsing:
/// yaml-cpp's node tree holds up to kYamlBytesPerTextByte bytes per byte of text (measured: a
/// 76 MB problem YAML took 5.6 GB, 74 per byte), a travel-time matrix of n nodes 8 n^2 bytes.
constexpr double kYamlBytesPerTextByte = 80.0;
/// Throws InputError "<what>: needs ~X MiB to load, above max_memory_mb = N" when bytes exceed
/// max_memory_mb MiB.
void requireFitsMemory(double bytes, std::size_t max_memory_mb, const std::string& what);
/// requireFitsMemory for a file's size times bytes_per_byte, before it is read ("path: N bytes").
void requireFileFitsMemory(const std::string& path, double bytes_per_byte, std::size_t max_memory_mb);

/// Parses problem text; `source` names the file in error messages. Throws InputError
/// ("source:line:col: field: what is wrong") for malformed input; the result is validated.
/// `travel_time_file` names a binary matrix beside the YAML (relative to `base_dir`). Text or a
/// travel-time file that would not load within max_memory_mb is refused (requireFitsMemory).
SearchProblem parseProblemYaml(const std::string& text, const std::string& source, const std::string& base_dir = "",
                               std::size_t max_memory_mb = kDefaultMaxMemoryMb);
/// parseProblemYaml of a file, refused by its size before it is read (requireFileFitsMemory).
SearchProblem readProblemYaml(const std::string& path, std::size_t max_memory_mb = kDefaultMaxMemoryMb);

/// The team problem of doc/DESIGN.md section 4 ("Teams"): with `robots: [...]` one robot per
/// entry; without it, the one-robot problem as a team of one (its budget required). A one-robot
/// reader (parseProblemYaml) refuses a file with robots, naming the field.
TeamProblem parseTeamProblemYaml(const std::string& text, const std::string& source, const std::string& base_dir = "",
                                 std::size_t max_memory_mb = kDefaultMaxMemoryMb);
/// True when the text is a YAML mapping with a `robots` key (malformed text: false).
bool hasRobots(const std::string& text);

/// Writes the problem with its full travel_time matrix inline, or with `travel_time_file: NAME`
/// when a name is given (the caller writes that file), so it reads back identically.
void writeProblemYaml(const SearchProblem& problem, std::ostream& out, const std::string& travel_time_file = "");

/// Inline rows for small problems; above this many nodes the matrix goes to a binary side file
/// (500 candidates inline were 179 MB of YAML that took 5 GB and 150 s to read back).
constexpr std::size_t kInlineMatrixMaxNodes = 200;
enum class MatrixEncoding { Auto, Inline, Binary };
/// Binary: writes PATH's stem + ".travel_time.bin" beside it and names it in the YAML.
void writeProblemYamlFile(const SearchProblem& problem, const std::string& path,
                          MatrixEncoding encoding = MatrixEncoding::Auto);

/// The side file: 8-byte magic "OSPTT01\n", uint64 node count, nodes x nodes doubles (row-major,
/// native little-endian). Reading checks the header, the size and every value (finite, >= 0),
/// each error naming the file and the entry.
void writeTravelTimeFile(const std::vector<double>& matrix, std::size_t nodes, const std::string& path);
std::vector<double> readTravelTimeFile(const std::string& path, std::size_t nodes);

/// Reads a whole file; throws InputError naming the path when it cannot.
std::string readTextFile(const std::string& path);

}  // namespace osp
