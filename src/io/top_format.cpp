#include "object_search_planner/io/top_format.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/io/problem_yaml.h"

namespace osp {

namespace {

class TopParser {
 public:
  TopParser(const std::string& text, std::string source, std::size_t max_memory_mb)
      : in_(text), source_(std::move(source)), max_memory_mb_(max_memory_mb) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source_ + ":" + std::to_string(line_no_) + ": " + what);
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

  // The next non-empty line split into tokens; false at the end of the text.
  bool next(std::vector<std::string>& tokens) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_no_;
      std::istringstream ls(line);
      tokens.clear();
      for (std::string t; ls >> t;) tokens.push_back(t);
      if (!tokens.empty()) return true;
    }
    return false;
  }

  double header(const std::string& key) {
    std::vector<std::string> t;
    if (!next(t)) fail(key + ": missing (expected '" + key + " <value>')");
    if (t.size() != 2 || t[0] != key) fail(key + ": expected '" + key + " <value>', got '" + joined(t) + "'");
    return number(t[1], key);
  }

  TeamProblem parse() {
    const double n = header("n");
    if (n != std::floor(n) || n < 2 || n > static_cast<double>(kMaxProblemNodes))
      fail("n: expected an integer in [2, " + std::to_string(kMaxProblemNodes) + "], got " + std::to_string(n));
    requireFitsMemory(8.0 * n * n, max_memory_mb_,
                      source_ + ": n: the travel times of " + std::to_string(static_cast<long>(n)) + " points");
    const double m = header("m");
    if (m != std::floor(m) || m < 1 || m > 1000) fail("m: expected an integer in [1, 1000], got " + std::to_string(m));
    const double tmax = header("tmax");
    if (tmax < 0) fail("tmax: must be >= 0");
    struct Point {
      double x, y, score;
    };
    std::vector<Point> points;
    std::vector<std::string> t;
    while (next(t)) {
      if (t.size() != 3)
        fail("point " + std::to_string(points.size() + 1) + ": expected 'x y score', got '" + joined(t) + "'");
      const std::string where = "point " + std::to_string(points.size() + 1);
      Point p{number(t[0], where + ".x"), number(t[1], where + ".y"), number(t[2], where + ".score")};
      if (p.score < 0) fail(where + ".score: must be >= 0");
      if (points.size() >= static_cast<std::size_t>(n))
        fail("n: the file has more than n = " + std::to_string(long(n)) + " points");
      points.push_back(p);
    }
    if (points.size() != static_cast<std::size_t>(n))
      fail("n: the file has " + std::to_string(points.size()) + " points, n says " + std::to_string(long(n)));
    TeamProblem team;
    team.name = source_;
    for (std::size_t i = 1; i + 1 < points.size(); ++i) {
      if (points[i].score == 0) continue;
      SearchObject o;
      o.id = std::to_string(i);
      o.reward = points[i].score;
      o.viewpoints.push_back({{points[i].x, points[i].y, 0.0}, 0.0, 1.0});
      team.objects.push_back(std::move(o));
    }
    for (int k = 0; k < static_cast<int>(m); ++k) {
      RobotSpec r;
      r.id = "robot_" + std::to_string(k);
      r.budget = tmax;
      r.start = {points.front().x, points.front().y, 0.0};
      r.home = Pose2D{points.back().x, points.back().y, 0.0};
      team.robots.push_back(r);
    }
    team.finalize();
    return team;
  }

 private:
  static std::string joined(const std::vector<std::string>& t) {
    std::string s;
    for (std::size_t i = 0; i < t.size(); ++i) s += (i ? " " : "") + t[i];
    return s;
  }

  std::istringstream in_;
  std::string source_;
  int line_no_ = 0;
  std::size_t max_memory_mb_;
};

}  // namespace

TeamProblem parseTop(const std::string& text, const std::string& source, std::size_t max_memory_mb) {
  return TopParser(text, source, max_memory_mb).parse();
}

TeamProblem readTop(const std::string& path, std::size_t max_memory_mb) {
  TeamProblem p = parseTop(readTextFile(path), path, max_memory_mb);
  const auto slash = path.find_last_of('/');
  p.name = slash == std::string::npos ? path : path.substr(slash + 1);
  return p;
}

std::map<std::string, TopBestKnown> parseTopBestKnownCsv(const std::string& text, const std::string& source) {
  std::map<std::string, TopBestKnown> rows;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) { throw InputError(source + ":" + std::to_string(line_no) + ": " + what); };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line_no == 1) continue;  // header: instance,best,proven,chao1996
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (f.size() != 4) fail("expected 4 fields (instance,best,proven,chao1996), got " + std::to_string(f.size()));
    TopBestKnown b;
    try {
      if (!f[1].empty()) b.best = std::stod(f[1]);
      b.proven = f[2] == "1";
      b.chao1996 = std::stod(f[3]);
    } catch (const std::exception&) {
      fail("expected numbers in '" + line + "'");
    }
    if (b.proven && !b.best) fail("proven = 1 without a best value");
    rows[f[0]] = b;
  }
  return rows;
}

std::map<std::string, TopBestKnown> readTopBestKnownCsv(const std::string& path) {
  return parseTopBestKnownCsv(readTextFile(path), path);
}

}  // namespace osp
