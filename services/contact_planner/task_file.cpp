#include "task_file.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace mc {

namespace {

[[noreturn]] void fail(const std::string& origin, const std::string& where, const std::string& what) {
  throw TaskError(origin + ": " + where + ": " + what);
}

std::vector<double> numbers(const YAML::Node& n, size_t size, const std::string& origin, const std::string& where) {
  if (!n || !n.IsSequence() || (size && n.size() != size))
    fail(origin, where,
         size ? "expected a list of " + std::to_string(size) + " numbers" : "expected a list of numbers");
  std::vector<double> out;
  for (const auto& v : n) {
    try {
      out.push_back(v.as<double>());
    } catch (const YAML::Exception&) {
      fail(origin, where, "'" + v.as<std::string>("?") + "' is not a number");
    }
    if (!std::isfinite(out.back())) fail(origin, where, "not a finite number");
  }
  return out;
}

void only_keys(const YAML::Node& n, const std::vector<std::string>& keys, const std::string& origin,
               const std::string& where) {
  if (!n.IsMap()) fail(origin, where, "expected a map");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) fail(origin, where, "unknown key '" + k + "'");
  }
}

}  // namespace

Task parse_task(const std::string& yaml, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw TaskError(origin + ": " + e.what());
  }
  only_keys(root, {"scene", "footsteps", "hands", "goal"}, origin, "top level");
  Task t;
  if (!root["scene"]) fail(origin, "top level", "'scene' is missing");
  t.scene = root["scene"].as<std::string>();
  if (root["footsteps"] && (!root["footsteps"].IsSequence() || root["footsteps"].size() == 0))
    fail(origin, "footsteps", "expected a non-empty list");
  if (root["goal"]) {
    const YAML::Node g = root["goal"];
    only_keys(g, {"position", "yaw"}, origin, "goal");
    const auto p = numbers(g["position"], 3, origin, "goal.position");
    t.goal_position = Vec3(p[0], p[1], p[2]);
    t.has_goal = true;
    if (g["yaw"]) {
      try {
        t.goal_yaw = g["yaw"].as<double>();
      } catch (const YAML::Exception&) {
        fail(origin, "goal.yaw", "not a number");
      }
    }
  }
  for (size_t i = 0; root["footsteps"] && i < root["footsteps"].size(); ++i) {
    const YAML::Node f = root["footsteps"][i];
    const std::string where = "footsteps[" + std::to_string(i) + "]";
    only_keys(f, {"foot", "position", "yaw", "orientation"}, origin, where);
    TaskFootstep s;
    const std::string foot = f["foot"] ? f["foot"].as<std::string>() : "";
    if (foot != "left" && foot != "right") fail(origin, where, "foot must be left or right, not '" + foot + "'");
    s.left = foot == "left";
    const auto p = numbers(f["position"], 3, origin, where + ".position");
    s.position = Vec3(p[0], p[1], p[2]);
    if (f["yaw"]) {
      try {
        s.yaw = f["yaw"].as<double>();
      } catch (const YAML::Exception&) {
        fail(origin, where + ".yaw", "not a number");
      }
    }
    if (f["orientation"]) {
      if (f["yaw"]) fail(origin, where, "give yaw or orientation, not both");
      const auto q = numbers(f["orientation"], 4, origin, where + ".orientation");
      const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
      if (std::fabs(quat.norm() - 1) > 1e-3)
        fail(origin, where + ".orientation", "not a unit quaternion (w, x, y, z): norm " + std::to_string(quat.norm()));
      s.orientation = quat.normalized().toRotationMatrix();
      s.has_orientation = true;
      if (s.orientation(2, 2) < 0.5)
        fail(origin, where + ".orientation",
             "the sole's z axis points " + std::to_string(std::acos(s.orientation(2, 2))) +
                 " rad from up (at most 1.047)");
    }
    t.footsteps.push_back(s);
  }
  if (root["hands"]) {
    if (!root["hands"].IsSequence()) fail(origin, "hands", "expected a list");
    for (size_t i = 0; i < root["hands"].size(); ++i) {
      const YAML::Node h = root["hands"][i];
      const std::string where = "hands[" + std::to_string(i) + "]";
      only_keys(h, {"end_effector", "along", "x", "s", "spacing"}, origin, where);
      TaskHands hands;
      if (!h["end_effector"] || !h["along"]) fail(origin, where, "needs end_effector and along");
      hands.end_effector = h["end_effector"].as<std::string>();
      hands.along = h["along"].as<std::string>();
      if (!!h["x"] + !!h["s"] + !!h["spacing"] != 1) fail(origin, where, "needs exactly one of x, s and spacing");
      if (h["x"]) hands.x = numbers(h["x"], 0, origin, where + ".x");
      if (h["s"]) hands.s = numbers(h["s"], 0, origin, where + ".s");
      if (h["spacing"]) {
        try {
          hands.spacing = h["spacing"].as<double>();
        } catch (const YAML::Exception&) {
          fail(origin, where + ".spacing", "not a number");
        }
        if (!(hands.spacing >= 0.05)) fail(origin, where + ".spacing", "at least 0.05 m");
      }
      t.hands.push_back(hands);
    }
  }
  return t;
}

Task load_task(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TaskError(path + ": cannot read the task file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_task(ss.str(), path);
}

}  // namespace mc
