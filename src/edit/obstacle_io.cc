#include "src/edit/obstacle_io.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/core/types.h"
#include "src/edit/mjcf_file.h"
#include "src/platform/atomic_file.h"

namespace urplan {

namespace fs = std::filesystem;

namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (true) {
    const std::size_t c = line.find(',', b);
    out.push_back(Trim(line.substr(b, c == std::string::npos ? std::string::npos : c - b)));
    if (c == std::string::npos) break;
    b = c + 1;
  }
  return out;
}

bool ParseDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(s.c_str(), &end);
  return *end == '\0' && errno != ERANGE;
}

constexpr char kColumns[] = "x1,y1,z1,x2,y2,z2,r";

std::vector<Obstacle> ReadCsv(const std::string& text, const std::string& path) {
  std::vector<Obstacle> out;
  std::istringstream in(text);
  std::string line;
  int number = 0, name_column = -1;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> fields = SplitCsv(trimmed);
    const std::string where = path + ":" + std::to_string(number);
    double probe;
    if (header_allowed && !ParseDouble(fields[0], &probe) &&
        !(fields.size() == 8 && ParseDouble(fields[1], &probe))) {
      // A header: the seven columns, optionally with a name column.
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (fields[i] == "name") name_column = static_cast<int>(i);
      }
      const std::size_t expected = name_column >= 0 ? 8 : 7;
      if (fields.size() != expected) {
        throw InputError(where + ": a header of " + std::to_string(fields.size()) +
                         " columns; expected " + kColumns + " (and optionally name)");
      }
      header_allowed = false;
      continue;
    }
    header_allowed = false;
    if (name_column < 0 && fields.size() == 8) name_column = 0;  // name first, no header
    const std::size_t expected = name_column >= 0 ? 8 : 7;
    if (fields.size() != expected) {
      throw InputError(where + ": " + std::to_string(fields.size()) + " fields; expected " +
                       std::to_string(expected) + " (" + (name_column >= 0 ? "name," : "") +
                       kColumns + ")");
    }
    Obstacle c;
    double v[7];
    int k = 0;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (static_cast<int>(i) == name_column) {
        c.name = fields[i];
        continue;
      }
      if (!ParseDouble(fields[i], &v[k]) || !std::isfinite(v[k])) {
        throw InputError(where + ": column " + std::to_string(i + 1) + " ('" + fields[i] +
                         "') is not a finite number");
      }
      ++k;
    }
    c.from = {v[0], v[1], v[2]};
    c.to = {v[3], v[4], v[5]};
    c.radius = v[6];
    if (!(c.radius > 0))
      throw InputError(where + ": the radius (column " + std::to_string(name_column >= 0 ? 8 : 7) +
                       ") must be > 0 m");
    out.push_back(c);
  }
  return out;
}

// One JSON object of ReadJson: {"name", "type", ...} with its type's fields.
Obstacle ObstacleFromJson(const nlohmann::json& o, const std::string& where) {
  auto vec = [&](const char* field, int n) {
    const nlohmann::json& j = o[field];
    const std::string what = where + "." + field + " must be " + std::to_string(n) + " numbers";
    if (!j.is_array() || static_cast<int>(j.size()) != n) throw InputError(what);
    Eigen::Vector4d v = Eigen::Vector4d::Zero();
    for (int i = 0; i < n; ++i) {
      if (!j[i].is_number()) throw InputError(what);
      v[i] = j[i].get<double>();
    }
    return v;
  };
  Obstacle c;
  if (o.contains("type")) {
    const std::string type = o["type"].is_string() ? o["type"].get<std::string>() : "";
    if (type == "box") {
      c.type = ObstacleType::kBox;
    } else if (type == "cylinder") {
      c.type = ObstacleType::kCylinder;
    } else if (type == "sphere") {
      c.type = ObstacleType::kSphere;
    } else if (type != "capsule") {
      throw InputError(where +
                       ".type must be \"capsule\", \"box\", \"cylinder\" or \"sphere\" (got " +
                       o["type"].dump() + ")");
    }
  }
  // Each type's fields; another type's field is a mistake worth naming (a box given "radius").
  const std::vector<std::string> fields =
      HasSegment(c.type)                ? std::vector<std::string>{"from", "to", "radius"}
      : c.type == ObstacleType::kSphere ? std::vector<std::string>{"pos", "radius"}
                                        : std::vector<std::string>{"pos", "size"};
  for (const char* known : {"from", "to", "radius", "pos", "size", "quat", "euler_deg"}) {
    const bool own = std::find(fields.begin(), fields.end(), known) != fields.end() ||
                     (c.type == ObstacleType::kBox &&
                      (std::string(known) == "quat" || std::string(known) == "euler_deg"));
    if (o.contains(known) && !own) {
      throw InputError(where + ": a " + TypeName(c.type) + " has no \"" + known +
                       "\" (its fields: " + JoinNames(fields) +
                       (c.type == ObstacleType::kBox ? ", quat or euler_deg" : "") + ")");
    }
  }
  for (const std::string& f : fields) {
    if (!o.contains(f)) {
      throw InputError(where + ": a " + TypeName(c.type) + " needs \"" + f +
                       "\" (its fields: " + JoinNames(fields) + ")");
    }
  }
  if (HasSegment(c.type)) {
    c.from = vec("from", 3).head<3>();
    c.to = vec("to", 3).head<3>();
  } else {
    c.pos = vec("pos", 3).head<3>();
  }
  if (c.type == ObstacleType::kBox) {
    c.size = vec("size", 3).head<3>();
    if (o.contains("quat") && o.contains("euler_deg")) {
      throw InputError(where + ": give \"quat\" or \"euler_deg\", not both");
    }
    if (o.contains("quat")) c.quat = vec("quat", 4);
    if (o.contains("euler_deg")) {
      const Eigen::Vector4d e = vec("euler_deg", 3);
      c.quat = QuatFromEuler({DegToRad(e[0]), DegToRad(e[1]), DegToRad(e[2])});
    }
  } else {
    if (!o["radius"].is_number()) throw InputError(where + ".radius is not a number");
    c.radius = o["radius"].get<double>();
  }
  if (o.contains("name")) {
    if (!o["name"].is_string()) throw InputError(where + ".name is not a string");
    c.name = o["name"].get<std::string>();
  }
  CheckObstacle(c, where);
  return c;
}

std::vector<Obstacle> ReadJson(const std::string& text, const std::string& path) {
  auto doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_discarded()) throw InputError(path + ": not valid JSON");
  if (doc.is_object() && doc.contains("obstacles")) doc = doc["obstacles"];
  if (!doc.is_array()) {
    throw InputError(path + ": expected an array of obstacles (or {\"obstacles\": [...]})");
  }
  std::vector<Obstacle> out;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    const auto& o = doc[i];
    const std::string where = path + ": [" + std::to_string(i) + "]";
    Obstacle c;
    if (o.is_array()) {
      if (o.size() != 7) {
        throw InputError(where + " has " + std::to_string(o.size()) + " numbers; expected 7 (" +
                         kColumns + ")");
      }
      double v[7];
      for (int k = 0; k < 7; ++k) {
        if (!o[k].is_number())
          throw InputError(where + "[" + std::to_string(k) + "] is not a number");
        v[k] = o[k].get<double>();
      }
      c.from = {v[0], v[1], v[2]};
      c.to = {v[3], v[4], v[5]};
      c.radius = v[6];
    } else if (o.is_object()) {
      c = ObstacleFromJson(o, where);
      out.push_back(c);
      continue;
    } else {
      throw InputError(where + " is neither a 7-array nor an object");
    }
    if (!(c.radius > 0) || !std::isfinite(c.radius))
      throw InputError(where + ": the radius must be > 0 m");
    out.push_back(c);
  }
  return out;
}

}  // namespace

std::vector<Obstacle> ReadObstacles(const std::string& path) {
  return ParseObstacles(ReadFileBytes(path), path);
}

std::vector<Obstacle> ParseObstacles(const std::string& text, const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  const bool json = ext == ".json" || (ext != ".csv" && first != std::string::npos &&
                                       (text[first] == '[' || text[first] == '{'));
  if (text.find('\0') != std::string::npos)
    throw InputError(path + ": a binary file, not CSV or JSON");
  std::vector<Obstacle> obstacles = json ? ReadJson(text, path) : ReadCsv(text, path);
  if (obstacles.size() > kMaxObstacles) {
    throw InputError(path + ": " + std::to_string(obstacles.size()) + " obstacles, more than the " +
                     std::to_string(kMaxObstacles) + " urplan takes in one scene");
  }
  return obstacles;
}

std::string NonCapsules(const std::vector<Obstacle>& obstacles) {
  std::string out;
  for (const Obstacle& o : obstacles) {
    if (o.type == ObstacleType::kCapsule) continue;
    out += (out.empty() ? "" : ", ") + (o.name.empty() ? std::string("(unnamed)") : o.name) + " (" +
           TypeName(o.type) + ")";
  }
  return out;
}

std::string ObstaclesCsv(const std::vector<Obstacle>& obstacles, bool names) {
  if (const std::string others = NonCapsules(obstacles); !others.empty()) {
    throw InputError("the N x 7 CSV holds capsules only; not capsules: " + others);
  }
  std::string out = names ? std::string("name,") + kColumns + "\n" : "";
  for (const Obstacle& c : obstacles) {
    if (names) out += c.name;
    bool first = !names;
    for (const double v : {c.from[0], c.from[1], c.from[2], c.to[0], c.to[1], c.to[2], c.radius}) {
      out += (first ? "" : ",") + Number(v);
      first = false;
    }
    out += "\n";
  }
  return out;
}

}  // namespace urplan
