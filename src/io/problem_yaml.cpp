#include "object_search_planner/io/problem_yaml.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

#include "object_search_planner/core/errors.h"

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

namespace {

class Reader {
 public:
  Reader(std::string source, std::string base_dir) : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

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
    if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == "nan" || s == "NaN") v = std::numeric_limits<double>::quiet_NaN();
    else if (s == ".inf" || s == ".Inf" || s == "+.inf" || s == "inf") v = std::numeric_limits<double>::infinity();
    else if (s == "-.inf" || s == "-.Inf" || s == "-inf") v = -std::numeric_limits<double>::infinity();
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

  SearchProblem problem(const YAML::Node& root) const {
    if (!root.IsMap()) fail(root, "(document)", "expected a mapping with start and objects");
    allowOnly(root, "", {"name", "budget", "speed", "start", "objects", "travel_time", "travel_time_file"});
    SearchProblem p;
    if (root["name"]) p.name = string(root["name"], "name");
    if (root["budget"]) {
      p.budget = number(root["budget"], "budget");
      if (*p.budget < 0) fail(root["budget"], "budget", "must be >= 0");
    }
    if (!root["start"]) fail(root, "start", "missing");
    {
      const YAML::Node s = root["start"];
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
      p.travelMatrix() = readTravelTimeFile(file, nodes);
      p.finalize();
    } else if (const YAML::Node tt = root["travel_time"]) {
      requireSeq(tt, "travel_time");
      if (tt.size() != nodes)
        fail(tt, "travel_time", "expected " + std::to_string(nodes) + " rows (start + " + std::to_string(nodes - 1) +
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
    validateProblem(p);
    return p;
  }

 private:
  std::string source_;
  std::string base_dir_;
};

}  // namespace

SearchProblem parseProblemYaml(const std::string& text, const std::string& source, const std::string& base_dir) {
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
    return Reader(source, base_dir).problem(root);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": malformed problem: " + e.msg);
  }
}

SearchProblem readProblemYaml(const std::string& path) {
  const auto dir_end = path.find_last_of('/');
  SearchProblem p = parseProblemYaml(readTextFile(path), path, dir_end == std::string::npos ? "." : path.substr(0, dir_end));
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
    e << YAML::BeginMap << YAML::Key << "id" << YAML::Value << o.id << YAML::Key << "reward" << YAML::Value
      << o.reward << YAML::Key << "viewpoints" << YAML::Value << YAML::BeginSeq;
    for (const auto& v : o.viewpoints)
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value << v.pose.x << YAML::Key << "y"
        << YAML::Value << v.pose.y << YAML::Key << "yaw" << YAML::Value << v.pose.yaw << YAML::Key
        << "observe_time" << YAML::Value << v.observe_time << YAML::Key << "p_success" << YAML::Value << v.p_success
        << YAML::EndMap;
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
  const bool binary = encoding == MatrixEncoding::Binary ||
                      (encoding == MatrixEncoding::Auto && p.numNodes() > kInlineMatrixMaxNodes);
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
