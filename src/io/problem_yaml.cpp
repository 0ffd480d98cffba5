#include "object_search_planner/io/problem_yaml.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/core/team.h"

namespace osp {

std::string readTextFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return ss.str();
}

void requireFitsMemory(double bytes, std::size_t max_memory_mb, const std::string& what) {
  const double mib = bytes / (1024.0 * 1024.0);
  if (mib > static_cast<double>(max_memory_mb)) {
    char buf[96];
    std::snprintf(buf, sizeof buf, ": needs ~%.0f MiB to load, above max_memory_mb = %zu", std::ceil(mib),
                  max_memory_mb);
    throw InputError(what + buf);
  }
}

void requireFileFitsMemory(const std::string& path, double bytes_per_byte, std::size_t max_memory_mb) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return;  // not a regular file: the reader says what is wrong
  requireFitsMemory(static_cast<double>(size) * bytes_per_byte, max_memory_mb,
                    path + ": " + std::to_string(size) + " bytes");
}

namespace {

class Reader {
 public:
  Reader(std::string source, std::string base_dir, std::size_t max_memory_mb)
      : source_(std::move(source)), base_dir_(std::move(base_dir)), max_memory_mb_(max_memory_mb) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& what) const {
    std::ostringstream os;
    os << source_;
    const YAML::Mark m = at.Mark();
    if (m.line >= 0) os << ":" << m.line + 1 << ":" << m.column + 1;
    os << ": " << field << ": " << what;
    throw InputError(os.str());
  }

  void requireMap(const YAML::Node& n, const std::string& field) const {
    if (!n.IsMap()) fail(n, field, "expected a mapping");
  }
  void requireSeq(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence()) fail(n, field, "expected a list");
  }

  void allowOnly(const YAML::Node& map, const std::string& field, const std::set<std::string>& keys) const {
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      const std::string name = field.empty() ? k : field + "." + k;
      if (!keys.count(k)) fail(kv.first, name, "unknown key");
      if (!seen.insert(k).second) fail(kv.first, name, "duplicate key");
    }
  }

  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a number");
    const std::string& s = n.Scalar();
    double v = 0.0;
    if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == "nan" || s == "NaN")
      v = std::numeric_limits<double>::quiet_NaN();
    else if (s == ".inf" || s == ".Inf" || s == "+.inf" || s == "inf")
      v = std::numeric_limits<double>::infinity();
    else if (s == "-.inf" || s == "-.Inf" || s == "-inf")
      v = -std::numeric_limits<double>::infinity();
    else {
      std::size_t used = 0;
      try {
        v = std::stod(s, &used);
      } catch (const std::exception&) {
        fail(n, field, "expected a number, got '" + s + "'");
      }
      if (used != s.size()) fail(n, field, "expected a number, got '" + s + "'");
    }
    if (!std::isfinite(v)) fail(n, field, "must be a finite number, got '" + s + "'");
    return v;
  }

  double number(const YAML::Node& map, const char* key, const std::string& field, double fallback) const {
    const YAML::Node n = map[key];
    return n ? number(n, field) : fallback;
  }

  double requiredNumber(const YAML::Node& map, const char* key, const std::string& field) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, field, "missing");
    return number(n, field);
  }

  std::string string(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a string");
    return n.Scalar();
  }

  Pose2D pose(const YAML::Node& n, const std::string& field) const {
    requireMap(n, field);
    Pose2D p;
    p.x = requiredNumber(n, "x", field + ".x");
    p.y = requiredNumber(n, "y", field + ".y");
    p.yaw = number(n, "yaw", field + ".yaw", 0.0);
    return p;
  }

  SearchProblem problem(const YAML::Node& root, bool team = false) const {
    if (!root.IsMap()) fail(root, "(document)", "expected a mapping with start and objects");
    if (!team && root["robots"])
      fail(root["robots"], "robots", "a team problem: this tool plans for one robot (object_search_solve reads teams)");
    if (team && root["robots"] && root["budget"])
      fail(root["budget"], "budget", "with robots, each robot has its own budget (robots[].budget)");
    allowOnly(root, "", {"name", "budget", "speed", "start", "objects", "travel_time", "travel_time_file", "robots"});
    SearchProblem p;
    if (root["name"]) p.name = string(root["name"], "name");
    if (root["budget"]) {
      p.budget = number(root["budget"], "budget");
      if (*p.budget < 0) fail(root["budget"], "budget", "must be >= 0");
    }
    // A team whose robots all give their start needs none of its own (the first robot's stands in).
    bool every_robot_starts = team && root["robots"] && root["robots"].IsSequence() && root["robots"].size() > 0;
    if (every_robot_starts)
      for (const auto& r : root["robots"]) every_robot_starts = every_robot_starts && r.IsMap() && r["start"];
    if (!root["start"] && !every_robot_starts) fail(root, "start", "missing");
    {
      const YAML::Node s = root["start"] ? root["start"] : root["robots"][0]["start"];
      requireMap(s, "start");
      allowOnly(s, "start", {"x", "y", "yaw"});
      p.start = pose(s, "start");
    }
    if (!root["objects"]) fail(root, "objects", "missing");
    const YAML::Node objs = root["objects"];
    requireSeq(objs, "objects");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < objs.size(); ++i) {
      const YAML::Node o = objs[i];
      const std::string f = "objects[" + std::to_string(i) + "]";
      requireMap(o, f);
      allowOnly(o, f, {"id", "reward", "viewpoints"});
      SearchObject obj;
      if (!o["id"]) fail(o, f + ".id", "missing");
      obj.id = string(o["id"], f + ".id");
      if (obj.id.empty()) fail(o["id"], f + ".id", "must not be empty");
      if (!ids.insert(obj.id).second) fail(o["id"], f + ".id", "duplicate object id '" + obj.id + "'");
      obj.reward = number(o, "reward", f + ".reward", 1.0);
      if (!(obj.reward > 0)) fail(o["reward"], f + ".reward", "must be > 0");
      if (!o["viewpoints"]) fail(o, f + ".viewpoints", "missing");
      const YAML::Node vps = o["viewpoints"];
      requireSeq(vps, f + ".viewpoints");
      for (std::size_t j = 0; j < vps.size(); ++j) {
        const YAML::Node v = vps[j];
        const std::string g = f + ".viewpoints[" + std::to_string(j) + "]";
        requireMap(v, g);
        allowOnly(v, g, {"x", "y", "yaw", "observe_time", "p_success"});
        Viewpoint vp;
        vp.pose = pose(v, g);
        vp.observe_time = number(v, "observe_time", g + ".observe_time", 0.0);
        if (vp.observe_time < 0) fail(v["observe_time"], g + ".observe_time", "must be >= 0");
        vp.p_success = number(v, "p_success", g + ".p_success", 1.0);
        if (!(vp.p_success > 0) || vp.p_success > 1) fail(v["p_success"], g + ".p_success", "must be in (0, 1]");
        obj.viewpoints.push_back(vp);
      }
      p.objects.push_back(std::move(obj));
    }
    std::size_t nodes = 1;
    for (const auto& o : p.objects) nodes += o.viewpoints.size();
    if (root["travel_time"] && root["travel_time_file"])
      fail(root["travel_time_file"], "travel_time_file", "give travel_time or travel_time_file, not both");
    if (const YAML::Node tf = root["travel_time_file"]) {
      const std::string name = string(tf, "travel_time_file");
      const std::string file = !name.empty() && name[0] != '/' && !base_dir_.empty() ? base_dir_ + "/" + name : name;
      requireFitsMemory(
          8.0 * static_cast<double>(nodes) * static_cast<double>(nodes), max_memory_mb_,
          "travel_time_file: " + file + ": " + std::to_string(nodes) + " x " + std::to_string(nodes) + " travel times");
      p.travelMatrix() = readTravelTimeFile(file, nodes);
      p.finalize();
    } else if (const YAML::Node tt = root["travel_time"]) {
      requireSeq(tt, "travel_time");
      if (tt.size() != nodes)
        fail(tt, "travel_time",
             "expected " + std::to_string(nodes) + " rows (start + " + std::to_string(nodes - 1) +
                 " viewpoints), got " + std::to_string(tt.size()));
      std::vector<double>& m = p.travelMatrix();
      m.reserve(nodes * nodes);
      for (std::size_t a = 0; a < nodes; ++a) {
        const YAML::Node row = tt[a];
        const std::string f = "travel_time[" + std::to_string(a) + "]";
        requireSeq(row, f);
        if (row.size() != nodes)
          fail(row, f, "expected " + std::to_string(nodes) + " columns, got " + std::to_string(row.size()));
        for (std::size_t b = 0; b < nodes; ++b) {
          const double t = number(row[b], f + "[" + std::to_string(b) + "]");
          if (t < 0) fail(row[b], f + "[" + std::to_string(b) + "]", "must be >= 0");
          m.push_back(t);
        }
      }
      p.finalize();
    } else {
      if (!root["speed"]) fail(root, "speed", "required when travel_time is absent (Euclidean distance / speed)");
      const double speed = number(root["speed"], "speed");
      if (!(speed > 0)) fail(root["speed"], "speed", "must be > 0");
      p.finalize(speed);
    }
    if (!team || !root["robots"]) validateProblem(p);  // a team's budgets are checked per robot
    return p;
  }

  // doc/DESIGN.md section 4, "Teams": robots with their own start, home, budget and speed.
  // With travel_time the matrix is every robot's (one motion profile); each robot starts at node
  // 0 and ends there unless it gives travel_from_start / travel_to_home (one entry per viewpoint).
  TeamProblem team(const YAML::Node& root) const {
    const SearchProblem p = problem(root, true);
    const YAML::Node rs = root["robots"];
    requireSeq(rs, "robots");
    if (rs.size() == 0) fail(rs, "robots", "at least one robot is needed");
    const bool matrix = root["travel_time"] || root["travel_time_file"];
    const double file_speed = root["speed"] ? number(root["speed"], "speed") : 1.0;
    const std::size_t nv = p.numViewpoints();
    TeamProblem t = teamOfOne(p, 0.0);
    t.name = p.name;
    const RobotTravel node0 = t.robot_travel[0];
    t.robots.clear();
    t.robot_travel.clear();
    std::set<std::string> ids;
    std::map<std::string, double> profile_speed;
    for (std::size_t k = 0; k < rs.size(); ++k) {
      const YAML::Node r = rs[k];
      const std::string f = "robots[" + std::to_string(k) + "]";
      requireMap(r, f);
      allowOnly(r, f,
                {"id", "budget", "start", "home", "speed", "angular_speed", "motion_profile", "travel_from_start",
                 "travel_to_home"});
      RobotSpec spec;
      if (!r["id"]) fail(r, f + ".id", "missing");
      spec.id = string(r["id"], f + ".id");
      if (spec.id.empty()) fail(r["id"], f + ".id", "must not be empty");
      if (!ids.insert(spec.id).second) fail(r["id"], f + ".id", "duplicate robot id '" + spec.id + "'");
      if (!r["budget"]) fail(r, f + ".budget", "missing (every robot has its own budget)");
      spec.budget = number(r["budget"], f + ".budget");
      if (spec.budget < 0) fail(r["budget"], f + ".budget", "must be >= 0");
      spec.start = p.start;
      if (r["start"]) {
        allowOnly(r["start"], f + ".start", {"x", "y", "yaw"});
        spec.start = pose(r["start"], f + ".start");
      }
      if (r["home"]) {
        allowOnly(r["home"], f + ".home", {"x", "y", "yaw"});
        spec.home = pose(r["home"], f + ".home");
      }
      spec.speed = number(r, "speed", f + ".speed", file_speed);
      if (!(spec.speed > 0)) fail(r["speed"], f + ".speed", "must be > 0");
      spec.angular_speed = number(r, "angular_speed", f + ".angular_speed", 0.0);
      if (spec.angular_speed < 0) fail(r["angular_speed"], f + ".angular_speed", "must be >= 0");
      if (r["motion_profile"]) spec.motion_profile = string(r["motion_profile"], f + ".motion_profile");
      if (matrix) {
        for (const char* key : {"speed", "motion_profile"})
          if (r[key]) fail(r[key], f + "." + key, "with travel_time the matrix gives every robot's times");
        RobotTravel rt = node0;
        auto list = [&](const char* key, std::vector<double>& out) {
          const YAML::Node l = r[key];
          const std::string g = f + "." + key;
          requireSeq(l, g);
          if (l.size() != nv)
            fail(l, g,
                 "expected " + std::to_string(nv) + " entries (one per viewpoint), got " + std::to_string(l.size()));
          for (std::size_t v = 0; v < nv; ++v) {
            out[v] = number(l[v], g + "[" + std::to_string(v) + "]");
            if (out[v] < 0) fail(l[v], g + "[" + std::to_string(v) + "]", "must be >= 0");
          }
        };
        if (r["start"] && !r["travel_from_start"])
          fail(r["start"], f + ".travel_from_start", "required with a start of its own and travel_time");
        if (r["home"] && !r["travel_to_home"])
          fail(r["home"], f + ".travel_to_home", "required with a home of its own and travel_time");
        if (r["travel_from_start"]) list("travel_from_start", rt.from_start);
        if (r["travel_to_home"]) list("travel_to_home", rt.to_home);
        if (r["travel_from_start"] || r["travel_to_home"]) rt.start_to_home = 0.0;  // an empty tour takes 0 s anyway
        t.robot_travel.push_back(std::move(rt));
      } else {
        for (const char* key : {"travel_from_start", "travel_to_home"})
          if (r[key]) fail(r[key], f + "." + key, "only with travel_time (Euclidean times come from the poses)");
        // Robots of one speed share a profile unless named; one name, one speed.
        if (spec.motion_profile.empty()) {
          std::ostringstream name;
          name << "speed " << spec.speed;
          spec.motion_profile = name.str();
        }
        const auto [it, fresh] = profile_speed.emplace(spec.motion_profile, spec.speed);
        if (!fresh && it->second != spec.speed)
          fail(r, f + ".speed", "robots of motion_profile '" + spec.motion_profile + "' must share one speed");
      }
      t.robots.push_back(std::move(spec));
    }
    if (!matrix) {
      t.profiles.clear();
      t.robot_travel.clear();
      t.finalize();
    }
    validateTeamProblem(t);
    return t;
  }

 private:
  std::string source_;
  std::string base_dir_;
  std::size_t max_memory_mb_;
};

void requireTextFitsMemory(const std::string& text, const std::string& source, std::size_t max_memory_mb) {
  requireFitsMemory(static_cast<double>(text.size()) * kYamlBytesPerTextByte, max_memory_mb,
                    source + ": " + std::to_string(text.size()) + " bytes of YAML");
}

}  // namespace

SearchProblem parseProblemYaml(const std::string& text, const std::string& source, const std::string& base_dir,
                               std::size_t max_memory_mb) {
  requireTextFitsMemory(text, source, max_memory_mb);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << source;
    if (e.mark.line >= 0) os << ":" << e.mark.line + 1 << ":" << e.mark.column + 1;
    os << ": malformed YAML: " << e.msg;
    throw InputError(os.str());
  }
  try {
    return Reader(source, base_dir, max_memory_mb).problem(root);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": malformed problem: " + e.msg);
  }
}

TeamProblem parseTeamProblemYaml(const std::string& text, const std::string& source, const std::string& base_dir,
                                 std::size_t max_memory_mb) {
  requireTextFitsMemory(text, source, max_memory_mb);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << source;
    if (e.mark.line >= 0) os << ":" << e.mark.line + 1 << ":" << e.mark.column + 1;
    os << ": malformed YAML: " << e.msg;
    throw InputError(os.str());
  }
  try {
    const Reader reader(source, base_dir, max_memory_mb);
    if (!root.IsMap() || !root["robots"]) {
      SearchProblem p = reader.problem(root);
      if (!p.budget)
        throw InputError(source + ": budget: missing (a one-robot problem needs one; teams give robots[].budget)");
      return teamOfOne(p, *p.budget);
    }
    return reader.team(root);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": malformed problem: " + e.msg);
  }
}

bool hasRobots(const std::string& text) {
  try {
    const YAML::Node root = YAML::Load(text);
    return root.IsMap() && root["robots"];
  } catch (const YAML::Exception&) {
    return false;  // the reader says what is malformed
  }
}

SearchProblem readProblemYaml(const std::string& path, std::size_t max_memory_mb) {
  requireFileFitsMemory(path, kYamlBytesPerTextByte, max_memory_mb);
  const auto dir_end = path.find_last_of('/');
  SearchProblem p = parseProblemYaml(readTextFile(path), path,
                                     dir_end == std::string::npos ? "." : path.substr(0, dir_end), max_memory_mb);
  if (p.name.empty()) {
    const auto slash = path.find_last_of('/');
    std::string stem = slash == std::string::npos ? path : path.substr(slash + 1);
    p.name = stem.substr(0, stem.find_last_of('.'));
  }
  return p;
}

void writeProblemYaml(const SearchProblem& p, std::ostream& out, const std::string& travel_time_file) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  if (!p.name.empty()) e << YAML::Key << "name" << YAML::Value << p.name;
  if (p.budget) e << YAML::Key << "budget" << YAML::Value << *p.budget;
  e << YAML::Key << "start" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value
    << p.start.x << YAML::Key << "y" << YAML::Value << p.start.y << YAML::Key << "yaw" << YAML::Value << p.start.yaw
    << YAML::EndMap;
  e << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : p.objects) {
    e << YAML::BeginMap << YAML::Key << "id" << YAML::Value << o.id << YAML::Key << "reward" << YAML::Value << o.reward
      << YAML::Key << "viewpoints" << YAML::Value << YAML::BeginSeq;
    for (const auto& v : o.viewpoints)
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value << v.pose.x << YAML::Key << "y"
        << YAML::Value << v.pose.y << YAML::Key << "yaw" << YAML::Value << v.pose.yaw << YAML::Key << "observe_time"
        << YAML::Value << v.observe_time << YAML::Key << "p_success" << YAML::Value << v.p_success << YAML::EndMap;
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq;
  if (!travel_time_file.empty()) {
    e << YAML::Key << "travel_time_file" << YAML::Value << travel_time_file;
  } else {
    e << YAML::Key << "travel_time" << YAML::Value << YAML::BeginSeq;
    const std::size_t n = p.numNodes();
    for (std::size_t a = 0; a < n; ++a) {
      e << YAML::Flow << YAML::BeginSeq;
      for (std::size_t b = 0; b < n; ++b) e << p.travelMatrix()[a * n + b];
      e << YAML::EndSeq;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  out << e.c_str() << "\n";
}

void writeProblemYamlFile(const SearchProblem& p, const std::string& path, MatrixEncoding encoding) {
  const bool binary =
      encoding == MatrixEncoding::Binary || (encoding == MatrixEncoding::Auto && p.numNodes() > kInlineMatrixMaxNodes);
  std::string side;
  if (binary) {
    const auto slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    std::string stem = slash == std::string::npos ? path : path.substr(slash + 1);
    stem = stem.substr(0, stem.find_last_of('.'));
    side = stem + ".travel_time.bin";
    writeTravelTimeFile(p.travelMatrix(), p.numNodes(), dir + side);
  }
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open for writing");
  writeProblemYaml(p, out, side);
  if (!out) throw InputError(path + ": write error");
}

namespace {
constexpr char kTravelMagic[8] = {'O', 'S', 'P', 'T', 'T', '0', '1', '\n'};
}

void writeTravelTimeFile(const std::vector<double>& matrix, std::size_t nodes, const std::string& path) {
  if (matrix.size() != nodes * nodes) throw InputError(path + ": matrix is not nodes x nodes");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path + ": cannot open for writing");
  const std::uint64_t n = nodes;
  out.write(kTravelMagic, sizeof kTravelMagic);
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(matrix.data()), static_cast<std::streamsize>(matrix.size() * sizeof(double)));
  if (!out) throw InputError(path + ": write error");
}

std::vector<double> readTravelTimeFile(const std::string& path, std::size_t nodes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError("travel_time_file: " + path + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("travel_time_file: " + path + ": cannot open");
  char magic[sizeof kTravelMagic];
  std::uint64_t n = 0;
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kTravelMagic, sizeof magic) != 0)
    throw InputError("travel_time_file: " + path + ": not a travel-time file (bad header)");
  if (!in.read(reinterpret_cast<char*>(&n), sizeof n) || n != nodes)
    throw InputError("travel_time_file: " + path + ": holds " + std::to_string(n) + " nodes, the problem has " +
                     std::to_string(nodes) + " (start + viewpoints)");
  std::vector<double> m(nodes * nodes);
  if (!in.read(reinterpret_cast<char*>(m.data()), static_cast<std::streamsize>(m.size() * sizeof(double))))
    throw InputError("travel_time_file: " + path + ": truncated (expected " + std::to_string(nodes) + " x " +
                     std::to_string(nodes) + " doubles)");
  if (in.peek() != std::char_traits<char>::eof()) throw InputError("travel_time_file: " + path + ": trailing bytes");
  for (std::size_t k = 0; k < m.size(); ++k)
    if (!std::isfinite(m[k]) || m[k] < 0)
      throw InputError("travel_time_file: " + path + ": travel_time[" + std::to_string(k / nodes) + "][" +
                       std::to_string(k % nodes) + "]: must be a finite number >= 0");
  return m;
}

}  // namespace osp
