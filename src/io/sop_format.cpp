#include "object_search_planner/io/sop_format.h"

#include <cmath>
#include <map>
#include <sstream>
#include <vector>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/io/problem_yaml.h"

namespace osp {

namespace {

struct Node2D {
  double x, y;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

class SopParser {
 public:
  SopParser(const std::string& text, std::string source, std::size_t max_memory_mb)
      : in_(text),
        source_(std::move(source)),
        ends_with_newline_(text.empty() || text.back() == '\n'),
        max_memory_mb_(max_memory_mb) {}

  // At the line being read, or at the header key's line; without a line for a missing key.
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source_ + (line_no_ > 0 ? ":" + std::to_string(line_no_) : std::string()) + ": " + what);
  }

  double number(const std::string& tok, const std::string& field) const {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(tok, &used);
    } catch (const std::exception&) {
      fail(field + ": expected a number, got '" + tok + "'");
    }
    if (used != tok.size() || !std::isfinite(v)) fail(field + ": expected a finite number, got '" + tok + "'");
    return v;
  }

  long integer(const std::string& tok, const std::string& field) const {
    const double v = number(tok, field);
    if (v != std::floor(v) || std::abs(v) > 1e15) fail(field + ": expected an integer, got '" + tok + "'");
    return static_cast<long>(v);
  }

  SearchProblem parse() {
    std::map<std::string, std::string> header;
    std::string line;
    enum class Section { Header, Coords, Sets } section = Section::Header;
    std::map<long, Node2D> coords;
    struct Set {
      long id;
      double profit;
      std::vector<long> nodes;
      int line;
    };
    std::vector<Set> sets;
    while (std::getline(in_, line)) {
      ++line_no_;
      const std::string t = trim(line);
      if (t.empty()) continue;
      if (t == "EOF") break;
      // A set line holds no count of its nodes: a cut last line would pass as a smaller set.
      if (in_.eof() && !ends_with_newline_) fail("the last line has no newline: the file looks truncated");
      if (t.rfind("NODE_COORD_SECTION", 0) == 0) {
        section = Section::Coords;
        continue;
      }
      if (t.rfind("GTSP_SET_SECTION", 0) == 0) {
        section = Section::Sets;
        continue;
      }
      const auto colon = t.find(':');
      if (section == Section::Header ||
          (colon != std::string::npos && std::isalpha(static_cast<unsigned char>(t[0])))) {
        if (colon == std::string::npos) fail("expected 'KEY: value' in the header, got '" + t + "'");
        header[trim(t.substr(0, colon))] = trim(t.substr(colon + 1));
        header_line_[trim(t.substr(0, colon))] = line_no_;
        continue;
      }
      std::istringstream ls(t);
      std::vector<std::string> tok;
      for (std::string s; ls >> s;) tok.push_back(s);
      if (section == Section::Coords) {
        if (tok.size() != 3) fail("NODE_COORD_SECTION: expected 'id x y', got '" + t + "'");
        const long id = integer(tok[0], "node id");
        if (coords.count(id)) fail("node " + tok[0] + ": listed twice");
        coords[id] = {number(tok[1], "node " + tok[0] + " x"), number(tok[2], "node " + tok[0] + " y")};
      } else {
        if (tok.size() < 3) fail("GTSP_SET_SECTION: expected 'set_id profit node...', got '" + t + "'");
        Set s{integer(tok[0], "set id"), number(tok[1], "set " + tok[0] + " profit"), {}, line_no_};
        for (std::size_t k = 2; k < tok.size(); ++k) s.nodes.push_back(integer(tok[k], "set " + tok[0] + " node"));
        sets.push_back(std::move(s));
      }
    }
    line_no_ = 0;
    auto need = [&](const char* key) -> const std::string& {
      auto it = header.find(key);
      line_no_ = 0;
      if (it == header.end()) fail(std::string(key) + ": missing from the header");
      line_no_ = header_line_[key];  // its value's errors point at its line
      return it->second;
    };
    const std::string weight = need("EDGE_WEIGHT_TYPE");
    if (weight != "CEIL_2D" && weight != "EUC_2D")
      fail("EDGE_WEIGHT_TYPE: '" + weight + "' is not supported (CEIL_2D, EUC_2D)");
    const double tmax = number(need("TMAX"), "TMAX");
    if (tmax < 0) fail("TMAX: must be >= 0");
    const long dim = integer(need("DIMENSION"), "DIMENSION");
    if (static_cast<long>(coords.size()) != dim)
      fail("DIMENSION: says " + std::to_string(dim) + " nodes, NODE_COORD_SECTION lists " +
           std::to_string(coords.size()));
    if (header.count("SETS")) line_no_ = header_line_["SETS"];
    if (header.count("SETS") && integer(header["SETS"], "SETS") != static_cast<long>(sets.size()))
      fail("SETS: says " + header["SETS"] + " sets, GTSP_SET_SECTION lists " + std::to_string(sets.size()));

    line_no_ = 0;
    SearchProblem p;
    p.name = header.count("NAME") ? header["NAME"] : "";
    p.budget = tmax;
    const Set* depot = nullptr;
    for (const Set& s : sets)
      if (s.id == 0) depot = &s;
    if (!depot) fail("GTSP_SET_SECTION: no set 0 (the start)");
    if (depot->nodes.size() != 1) {
      line_no_ = depot->line;
      fail("set 0: must hold exactly one node (the start)");
    }
    std::vector<Node2D> pts;
    auto lookup = [&](long id, const Set& s) {
      auto it = coords.find(id);
      if (it == coords.end()) {
        line_no_ = s.line;
        fail("set " + std::to_string(s.id) + ": node " + std::to_string(id) + " has no coordinates");
      }
      return it->second;
    };
    const Node2D start = lookup(depot->nodes[0], *depot);
    p.start = {start.x, start.y, 0.0};
    pts.push_back(start);
    std::map<long, int> seen_sets;
    for (const Set& s : sets) {
      if (s.id == 0) continue;
      line_no_ = s.line;
      if (seen_sets.count(s.id)) fail("set " + std::to_string(s.id) + ": listed twice");
      seen_sets[s.id] = 1;
      if (!(s.profit > 0)) fail("set " + std::to_string(s.id) + ": profit must be > 0");
      SearchObject obj;
      obj.id = std::to_string(s.id);
      obj.reward = s.profit;
      for (long id : s.nodes) {
        const Node2D c = lookup(id, s);
        Viewpoint v;
        v.pose = {c.x, c.y, 0.0};
        obj.viewpoints.push_back(v);
        pts.push_back(c);
        if (pts.size() > kMaxProblemNodes) fail("GTSP_SET_SECTION: more viewpoints than the limit");
      }
      p.objects.push_back(std::move(obj));
    }
    const std::size_t n = pts.size();
    if (n > kMaxProblemNodes) fail("GTSP_SET_SECTION: " + std::to_string(n) + " viewpoints exceed the limit");
    requireFitsMemory(8.0 * static_cast<double>(n) * static_cast<double>(n), max_memory_mb_,
                      source_ + ": the travel-time matrix of " + std::to_string(n) + " nodes");
    std::vector<double>& m = p.travelMatrix();
    m.assign(n * n, 0.0);
    const bool ceil2d = weight == "CEIL_2D";
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        const double d = std::hypot(pts[a].x - pts[b].x, pts[a].y - pts[b].y);
        m[a * n + b] = ceil2d ? std::ceil(d) : std::floor(d + 0.5);  // TSPLIB nint for EUC_2D
      }
    p.finalize();
    validateProblem(p);
    return p;
  }

 private:
  std::istringstream in_;
  std::string source_;
  bool ends_with_newline_;
  std::size_t max_memory_mb_;
  std::map<std::string, int> header_line_;
  int line_no_ = 0;
};

}  // namespace

SearchProblem parseSop(const std::string& text, const std::string& source, std::size_t max_memory_mb) {
  return SopParser(text, source, max_memory_mb).parse();
}

SearchProblem readSop(const std::string& path, std::size_t max_memory_mb) {
  return parseSop(readTextFile(path), path, max_memory_mb);
}

std::map<std::string, BestKnown> parseBestKnownCsv(const std::string& text, const std::string& source) {
  std::map<std::string, BestKnown> best;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) { throw InputError(source + ":" + std::to_string(line_no) + ": " + what); };
  std::getline(in, line);  // the header
  ++line_no;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    if (f.size() < 5) fail("expected 5 columns (file,best_known,bc_upper_bound,bc_time_s,proven_optimal)");
    BestKnown b;
    std::size_t used = 0;
    try {
      b.reward = std::stod(f[1], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != f[1].size() || !std::isfinite(b.reward))
      fail("best_known: expected a number, got '" + f[1] + "'");
    if (f[4] != "0" && f[4] != "1") fail("proven_optimal: expected 0 or 1, got '" + f[4] + "'");
    b.proven = f[4] == "1";
    best[f[0]] = b;
  }
  return best;
}

std::map<std::string, BestKnown> readBestKnownCsv(const std::string& path) {
  return parseBestKnownCsv(readTextFile(path), path);
}

}  // namespace osp
