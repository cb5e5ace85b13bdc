#include "src/io/trajectory_file.h"

#include <cmath>
#include <cstdio>

#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

OrderedJson PathJson(const Path& path) {
  OrderedJson out = OrderedJson::array();
  for (const JointVector& q : path) out.push_back(JointsJson(q));
  return out;
}

// Six finite numbers, or InputError naming `where`.
JointVector ReadJoints(const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != kArmJoints) {
    throw InputError(where + " must be an array of 6 numbers");
  }
  JointVector q;
  for (int j = 0; j < kArmJoints; ++j) {
    if (!v[j].is_number() || !std::isfinite(v[j].get<double>())) {
      throw InputError(where + "[" + std::to_string(j) + "] is not a finite number");
    }
    q[j] = v[j].get<double>();
  }
  return q;
}

void RequireSize(const Json& array, const std::string& where) {
  if (array.size() > kMaxTrajectoryPoints) {
    throw InputError(where + ": " + std::to_string(array.size()) + " entries, more than the " +
                     std::to_string(kMaxTrajectoryPoints) + " urplan takes");
  }
}

Path ReadPath(const Json& v, const std::string& where) {
  if (!v.is_array()) throw InputError(where + " must be an array of configurations");
  RequireSize(v, where);
  Path out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.push_back(ReadJoints(v[i], where + "[" + std::to_string(i) + "]"));
  }
  return out;
}

// A number with a lower bound (strict when `positive`), or InputError naming the field.
double ReadNumber(const Json& object, const char* key, const std::string& where, bool positive,
                  double fallback) {
  if (!object.contains(key)) return fallback;
  const Json& v = object[key];
  const std::string name = where + "." + key;
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw InputError(name + " must be a finite number");
  }
  const double x = v.get<double>();
  if (positive ? !(x > 0) : !(x >= 0)) {
    throw InputError(name + " must be " + (positive ? "positive" : "non-negative"));
  }
  return x;
}

TrajectoryTiming ReadTiming(const Json& t, const std::string& where) {
  if (!t.is_object()) throw InputError(where + " must be an object");
  TrajectoryTiming out;
  out.move.a = ReadNumber(t, "a", where, true, out.move.a);
  out.move.v = ReadNumber(t, "v", where, true, out.move.v);
  out.move.t = ReadNumber(t, "t", where, false, out.move.t);
  out.move.r = ReadNumber(t, "r", where, false, out.move.r);
  out.duration_s = ReadNumber(t, "duration_s", where, false, 0.0);
  if (t.contains("peak_speed")) out.peak_speed = ReadJoints(t["peak_speed"], where + ".peak_speed");
  if (t.contains("peak_accel")) out.peak_accel = ReadJoints(t["peak_accel"], where + ".peak_accel");
  return out;
}

std::vector<SearchTree> ReadTrees(const Json& trees, const std::string& where) {
  if (!trees.is_array()) throw InputError(where + " must be an array");
  std::vector<SearchTree> out;
  for (std::size_t t = 0; t < trees.size(); ++t) {
    const std::string here = where + "[" + std::to_string(t) + "]";
    const Json& tree = trees[t];
    if (!tree.is_object() || !tree.contains("nodes") || !tree.contains("parents") ||
        !tree["nodes"].is_array() || !tree["parents"].is_array() ||
        tree["nodes"].size() != tree["parents"].size()) {
      throw InputError(here + " needs \"nodes\" and \"parents\" of the same length");
    }
    SearchTree st;
    st.nodes = ReadPath(tree["nodes"], here + ".nodes");
    const long long n = static_cast<long long>(st.nodes.size());
    for (std::size_t i = 0; i < tree["parents"].size(); ++i) {
      const Json& p = tree["parents"][i];
      const std::string name = here + ".parents[" + std::to_string(i) + "]";
      if (!p.is_number_integer()) throw InputError(name + " must be an integer");
      const long long parent = p.get<long long>();
      if (parent < -1 || parent >= n) throw InputError(name + " is not a node index");
      st.parents.push_back(static_cast<int>(parent));
    }
    out.push_back(std::move(st));
  }
  return out;
}

}  // namespace

OrderedJson JointsJson(const JointVector& q) {
  return OrderedJson(std::vector<double>(q.data(), q.data() + kArmJoints));
}

OrderedJson TrajectoryFile::ToJson() const {
  OrderedJson doc;
  doc["format"] = "urplan-trajectory";
  doc["version"] = 1;
  doc["joint_names"] = joint_names;
  OrderedJson points = OrderedJson::array();
  for (std::size_t i = 0; i < path.size(); ++i) {
    OrderedJson point = {{"positions", JointsJson(path[i])}};
    if (!time_from_start.empty()) point["time_from_start"] = time_from_start.at(i);
    points.push_back(point);
  }
  doc["points"] = points;
  if (!planner.is_null()) doc["planner"] = planner;
  if (!stats.is_null()) doc["stats"] = stats;
  if (timing) {
    doc["timing"] = {{"model", "movej"},
                     {"a", timing->move.a},
                     {"v", timing->move.v},
                     {"r", timing->move.r},
                     {"duration_s", timing->duration_s},
                     {"peak_speed", JointsJson(timing->peak_speed)},
                     {"peak_accel", JointsJson(timing->peak_accel)}};
    if (timing->move.t > 0) doc["timing"]["t"] = timing->move.t;
  }
  if (!problem.is_null()) doc["problem"] = problem;
  if (!raw_path.empty()) doc["raw_path"] = PathJson(raw_path);
  if (!trees.empty()) {
    OrderedJson out = OrderedJson::array();
    for (const SearchTree& t : trees) {
      out.push_back({{"nodes", PathJson(t.nodes)}, {"parents", t.parents}});
    }
    doc["trees"] = out;
  }
  return doc;
}

std::string TrajectoryFile::Text() const { return ToJson().dump(2) + "\n"; }

std::string TrajectoryFile::PlannerSummary() const {
  if (!planner.is_object() || !planner.contains("name") || !planner["name"].is_string()) {
    return "unknown";
  }
  std::string out = planner["name"].get<std::string>();
  if (planner.contains("seed") && planner["seed"].is_number_integer()) {
    out += ", seed " + std::to_string(planner["seed"].get<long long>());
  }
  return out;
}

void RequireArmJoints(const std::vector<std::string>& names, const Scene& scene,
                      const std::string& what) {
  const std::vector<std::string> arm(scene.joint_names().begin(), scene.joint_names().end());
  if (names != arm) {
    throw InputError(what + " (" + JoinNames(names) + ") are not the scene's arm joints (" +
                     JoinNames(arm) + ")");
  }
}

TrajectoryFile MakeTrajectoryFile(const Scene& scene, const Path& path) {
  TrajectoryFile out;
  out.joint_names.assign(scene.joint_names().begin(), scene.joint_names().end());
  out.path = path;
  return out;
}

TrajectoryFile ReadTrajectoryFile(const std::string& file, const Scene& scene) {
  return ParseTrajectoryFile(ReadFileBytes(file), file, scene);
}

TrajectoryFile ParseTrajectoryFile(const std::string& text, const std::string& file,
                                   const Scene& scene) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(file + ": the file is empty");
  }
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const Json::exception& e) {
    throw InputError(file + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string() ||
      doc["format"].get<std::string>() != "urplan-trajectory") {
    throw InputError(file +
                     ": not a urplan trajectory (field 'format' must be \"urplan-trajectory\")");
  }
  if (!doc.contains("version") || !doc["version"].is_number_integer() ||
      doc["version"].get<int>() != 1) {
    throw InputError(file + ": field 'version' must be 1");
  }
  TrajectoryFile out;
  out.source = file;
  out.joint_names.assign(scene.joint_names().begin(), scene.joint_names().end());
  if (doc.contains("joint_names")) {
    if (!doc["joint_names"].is_array())
      throw InputError(file + ": field 'joint_names' must be an array");
    std::vector<std::string> names;
    for (const auto& n : doc["joint_names"])
      names.push_back(n.is_string() ? n.get<std::string>() : "?");
    RequireArmJoints(names, scene, file + ": joint_names");
  }
  if (!doc.contains("points") || !doc["points"].is_array()) {
    throw InputError(file + ": field 'points' is missing or not an array");
  }
  const Json& points = doc["points"];
  if (points.size() > kMaxTrajectoryPoints) {
    throw InputError(file + ": " + std::to_string(points.size()) + " points, more than the " +
                     std::to_string(kMaxTrajectoryPoints) + " urplan takes in one trajectory");
  }
  out.path.reserve(points.size());
  std::size_t timed = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Json& p = points[i];
    const std::string where = file + ": points[" + std::to_string(i) + "]";
    if (!p.is_object() || !p.contains("positions")) {
      throw InputError(where + ".positions must be an array of 6 numbers");
    }
    out.path.push_back(ReadJoints(p["positions"], where + ".positions"));
    if (p.contains("time_from_start")) {
      const Json& t = p["time_from_start"];
      if (!t.is_number() || !std::isfinite(t.get<double>()) || t.get<double>() < 0) {
        throw InputError(where + ".time_from_start must be a non-negative number of seconds");
      }
      out.time_from_start.push_back(t.get<double>());
      ++timed;
    }
  }
  // Times are kept only when every point has one (urplan re-times every motion it verifies or
  // plays; the field is for other tools).
  if (timed != out.path.size()) out.time_from_start.clear();
  if (out.path.empty()) throw InputError(file + ": the trajectory has no points");
  if (doc.contains("planner")) {
    if (!doc["planner"].is_object()) throw InputError(file + ": field 'planner' must be an object");
    out.planner = doc["planner"];
  }
  if (doc.contains("stats")) {
    if (!doc["stats"].is_object()) throw InputError(file + ": field 'stats' must be an object");
    out.stats = doc["stats"];
  }
  if (doc.contains("timing")) out.timing = ReadTiming(doc["timing"], file + ": timing");
  if (doc.contains("problem")) {
    if (!doc["problem"].is_object()) throw InputError(file + ": field 'problem' must be an object");
    out.problem = doc["problem"];
  }
  if (doc.contains("raw_path")) out.raw_path = ReadPath(doc["raw_path"], file + ": raw_path");
  if (doc.contains("trees")) out.trees = ReadTrees(doc["trees"], file + ": trees");
  return out;
}

void WriteTrajectoryFile(const TrajectoryFile& trajectory, const std::string& path,
                         const std::string& csv_path) {
  std::vector<std::pair<std::string, std::string>> files = {{path, trajectory.Text()}};
  if (!csv_path.empty()) files.push_back({csv_path, PathCsv(trajectory.path)});
  WriteFilesAtomically(files);
}

std::string PathCsv(const Path& path) {
  std::string out;
  char buf[32];
  for (const JointVector& q : path) {
    for (int i = 0; i < kArmJoints; ++i) {
      std::snprintf(buf, sizeof buf, "%.17g", q[i]);
      out += (i ? "," : "") + std::string(buf);
    }
    out += "\n";
  }
  return out;
}

}  // namespace urplan
