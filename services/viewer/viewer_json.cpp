#include "viewer_json.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "mc/convert/perception.hpp"
#include "mc/model/com_coordinates.hpp"

namespace mc::viewer {

namespace {

using nlohmann::json;

// Millimetre-and-better precision without 17 digits per number.
double r5(double x) {
  return std::isfinite(x) ? std::round(x * 1e5) / 1e5 : 0.0;
}
json vec(const double* v, int n) {
  json a = json::array();
  for (int i = 0; i < n; ++i) a.push_back(r5(v[i]));
  return a;
}
json pose(const pose_t& p) {
  return {{"p", vec(p.position, 3)}, {"q", vec(p.orientation, 4)}};
}
// Text of a message: strings from the bus that are not UTF-8 get U+FFFD, never an exception.
std::string text(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

const char* shape_type(int8_t t) {
  return t == shape_t::BOX ? "box" : t == shape_t::CYLINDER ? "cylinder" : "sphere";
}
json shapes(const std::vector<shape_t>& list) {
  json out = json::array();
  for (const shape_t& s : list) {
    json j = pose(s.pose);
    j["name"] = s.name;
    j["type"] = shape_type(s.type);
    j["size"] = vec(s.size, 3);
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace

std::string model_json(const robot_model_t& m) {
  return text(json{{"type", "model"}, {"robot", m.robot_name}, {"hash", m.content_hash}, {"urdf", m.urdf}});
}

std::string scene_json(const scene_t& m) {
  return text(json{{"type", "scene"}, {"name", m.name}, {"shapes", shapes(m.shapes)}});
}

std::string surfaces_json(const surface_map_t& m) {
  json list = json::array();
  for (const support_surface_t& s : m.surfaces) {
    json b = json::array();
    for (const auto& p : s.boundary) b.push_back(vec(p.data(), static_cast<int>(p.size())));
    list.push_back({{"id", s.id},
                    {"centroid", vec(s.centroid, 3)},
                    {"normal", vec(s.normal, 3)},
                    {"area", r5(s.area)},
                    {"seen", s.observation_count},
                    {"boundary", std::move(b)}});
  }
  return text(json{{"type", "surfaces"}, {"utime", m.utime}, {"surfaces", std::move(list)}});
}

std::string obstacles_json(const obstacle_map_t& m) {
  json voxels = json::array();
  const size_t n = static_cast<size_t>(m.nx) * m.ny * m.nz;
  if (m.resolution > 0 && m.occupied.size() == n) {
    for (size_t i = 0; i < n; ++i) {
      if (!m.occupied[i]) continue;
      const size_t x = i % m.nx, y = (i / m.nx) % m.ny, z = i / (static_cast<size_t>(m.nx) * m.ny);
      voxels.push_back(r5(m.origin[0] + (x + 0.5) * m.resolution));
      voxels.push_back(r5(m.origin[1] + (y + 0.5) * m.resolution));
      voxels.push_back(r5(m.origin[2] + (z + 0.5) * m.resolution));
    }
  }
  return text(json{{"type", "obstacles"},
                   {"resolution", m.resolution},
                   {"voxels", std::move(voxels)},
                   {"shapes", shapes(m.shapes)}});
}

std::string footsteps_json(const footstep_plan_t& m) {
  json steps = json::array();
  for (const footstep_t& s : m.steps) {
    json j = pose(s.sole_pose);
    j["foot"] = s.foot == footstep_t::LEFT ? "left" : "right";
    j["surface"] = s.surface_id;
    steps.push_back(std::move(j));
  }
  return text(json{{"type", "footsteps"}, {"status", m.status}, {"message", m.message}, {"steps", std::move(steps)}});
}

std::string depth_points_json(const depth_image_t& m, int stride, std::string& error) {
  PinholeCamera cam;
  std::vector<uint16_t> depth;
  error = convert::from_msg(m, cam, depth);
  if (!error.empty()) return "";
  const Eigen::Quaterniond q(m.camera_pose.orientation[0], m.camera_pose.orientation[1], m.camera_pose.orientation[2],
                             m.camera_pose.orientation[3]);
  const Mat3 R = q.normalized().toRotationMatrix();
  const Vec3 t(m.camera_pose.position[0], m.camera_pose.position[1], m.camera_pose.position[2]);
  std::string s = "{\"type\":\"depth\",\"utime\":" + std::to_string(m.utime) + ",\"points\":[";
  char buf[64];
  bool first = true;
  for (int v = stride / 2; v < cam.height; v += stride)
    for (int u = stride / 2; u < cam.width; u += stride) {
      const uint16_t d = depth[static_cast<size_t>(v) * cam.width + u];
      if (!d) continue;
      const double z = d * m.depth_unit;
      const Vec3 p = R * Vec3((u - cam.cx) * z / cam.fx, (v - cam.cy) * z / cam.fy, z) + t;
      std::snprintf(buf, sizeof buf, "%s%.3f,%.3f,%.3f", first ? "" : ",", p.x(), p.y(), p.z());
      s += buf;
      first = false;
    }
  return s + "]}";
}

std::string plan_json(const whole_body_plan_t& m, const Model* model, int max_points, int max_stances) {
  json path = json::array(), sets = json::array(), stances = json::array();
  const int n = static_cast<int>(m.waypoints.size());
  const int every = std::max(1, (n + max_points - 1) / std::max(1, max_points));
  for (int i = 0; i < n; i += every) {
    const whole_body_waypoint_t& w = m.waypoints[i];
    path.push_back({r5(w.time), r5(w.com_position[0]), r5(w.com_position[1]), r5(w.com_position[2]), w.contact_set});
  }
  for (const contact_set_t& set : m.sequence.sets) {
    json contacts = json::array();
    for (const contact_t& c : set.contacts) {
      json j = pose(c.frame);
      j["end_effector"] = c.end_effector;
      j["label"] = c.label;
      j["rect_min"] = vec(c.rect_min, 2);
      j["rect_max"] = vec(c.rect_max, 2);
      j["friction"] = r5(c.friction);
      contacts.push_back(std::move(j));
    }
    sets.push_back(std::move(contacts));
  }
  if (model && n > 0 && max_stances > 0) {
    // The base pose of each ghost from the plan's CoM and hip orientation (from_com_configuration).
    std::vector<int> index(m.joint_name.size(), -1);
    for (size_t k = 0; k < m.joint_name.size(); ++k) index[k] = model->joint_index(m.joint_name[k]);
    Data data(*model);
    const int count = std::min(n, max_stances);
    for (int s = 0; s < count; ++s) {
      const int i = count == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(s) * (n - 1) / (count - 1)));
      const whole_body_waypoint_t& w = m.waypoints[i];
      ComConfiguration y;
      y.com = Vec3(w.com_position[0], w.com_position[1], w.com_position[2]);
      y.base_rotation =
          Eigen::Quaterniond(w.hip_orientation[0], w.hip_orientation[1], w.hip_orientation[2], w.hip_orientation[3])
              .normalized()
              .toRotationMatrix();
      y.q = Eigen::VectorXd::Zero(model->nq());
      for (size_t k = 0; k < index.size() && k < w.joint_position.size(); ++k)
        if (index[k] >= 0) y.q[index[k]] = w.joint_position[k];
      const Configuration c = from_com_configuration(*model, data, y);
      const Eigen::Quaterniond q(c.base_orientation);
      const double p[3] = {c.base_position.x(), c.base_position.y(), c.base_position.z()};
      const double qa[4] = {q.w(), q.x(), q.y(), q.z()};
      stances.push_back({{"time", r5(w.time)},
                         {"contact_set", w.contact_set},
                         {"p", vec(p, 3)},
                         {"q", vec(qa, 4)},
                         {"joints", vec(w.joint_position.data(), static_cast<int>(w.joint_position.size()))}});
    }
  }
  return text(json{{"type", "plan"},
                   {"request_id", m.request_id},
                   {"status", m.status},
                   {"message", m.message},
                   {"joint_names", m.joint_name},
                   {"duration", n ? r5(m.waypoints.back().time) : 0.0},
                   {"path", std::move(path)},
                   {"sets", std::move(sets)},
                   {"stances", std::move(stances)}});
}

std::string joint_names_json(const robot_state_t& m) {
  return text(json{{"type", "joint_names"}, {"names", m.joint_name}});
}

std::string state_json(const robot_state_t& m, const double com[3], int64_t receive_us,
                       const std::map<std::string, double>& friction) {
  // The hot path (up to 60 Hz per browser): written by hand, fixed precision.
  std::string s;
  s.reserve(160 + 10 * m.joint_position.size() + 60 * m.link_contacts.size());
  char buf[96];
  auto num = [&](double x, const char* fmt) {
    std::snprintf(buf, sizeof buf, fmt, std::isfinite(x) ? x : 0.0);
    s += buf;
  };
  auto arr = [&](const double* v, int n, const char* fmt) {
    s += '[';
    for (int i = 0; i < n; ++i) {
      if (i) s += ',';
      num(v[i], fmt);
    }
    s += ']';
  };
  s += "{\"type\":\"state\",\"utime\":" + std::to_string(m.utime) + ",\"received_us\":" + std::to_string(receive_us);
  s += ",\"p\":";
  arr(m.base_pose.position, 3, "%.5f");
  s += ",\"q\":";
  arr(m.base_pose.orientation, 4, "%.6f");
  s += ",\"j\":";
  arr(m.joint_position.data(), static_cast<int>(m.joint_position.size()), "%.5f");
  s += ",\"com\":";
  if (std::isfinite(com[0]))
    arr(com, 3, "%.5f");
  else
    s += "null";
  s += ",\"contacts\":[";
  for (size_t i = 0; i < m.link_contacts.size(); ++i) {
    const link_contact_t& c = m.link_contacts[i];
    if (i) s += ',';
    const auto mu = friction.find(c.other);
    const double v[8] = {c.position[0], c.position[1], c.position[2],  c.normal[0],
                         c.normal[1],   c.normal[2],   c.normal_force, mu == friction.end() ? 0.0 : mu->second};
    arr(v, 8, "%.4f");
  }
  s += "]}";
  return s;
}

std::string status_json(const std::map<std::string, std::pair<service_status_t, double>>& services,
                        const controller_status_t* controller, const mission_status_t* mission) {
  static const char* kState[] = {"ok", "degraded", "error", "stopping"};
  static const char* kMode[] = {"idle", "balancing", "following", "hold", "damping", "error", "fallen"};
  static const char* kMission[] = {"idle",      "waiting for map", "planning steps", "planning contacts",
                                   "executing", "reached",         "failed"};
  json list = json::array();
  for (const auto& [name, entry] : services) {
    const service_status_t& st = entry.first;
    list.push_back({{"name", name},
                    {"state", st.state >= 0 && st.state <= 3 ? kState[st.state] : "?"},
                    {"message", st.message},
                    {"age", r5(entry.second)}});
  }
  json out = {{"type", "status"}, {"services", std::move(list)}};
  if (controller) {
    const controller_status_t& c = *controller;
    out["controller"] = {{"mode", c.mode >= 0 && c.mode <= 6 ? kMode[c.mode] : "?"},
                         {"message", c.message},
                         {"plan_time", r5(c.plan_time)},
                         {"contact_set", c.contact_set},
                         {"qp_residual", r5(c.qp_residual)},
                         {"com_error", vec(c.com_error, 3)},
                         {"contacts", c.contact_end_effector}};
  }
  if (mission) {
    const mission_status_t& s = *mission;
    out["mission"] = {{"state", s.state >= 0 && s.state <= 6 ? kMission[s.state] : "?"},
                      {"message", s.message},
                      {"steps_taken", s.steps_taken},
                      {"distance_to_goal", r5(s.distance_to_goal)}};
  }
  return text(out);
}

}  // namespace mc::viewer
