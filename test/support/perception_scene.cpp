#include "perception_scene.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>

#include "mc/model/urdf_loader.hpp"
#include "mc/perception/robot_primitives.hpp"

namespace mc::test {

std::vector<RenderPrimitive> scene_primitives(const Scene& scene) {
  std::vector<RenderPrimitive> out;
  for (size_t i = 0; i < scene.shapes.size(); ++i) {
    const SceneShape& s = scene.shapes[i];
    RenderPrimitive p;
    p.type = s.type == SceneShape::Type::kBox ? RenderPrimitive::Type::kBox : RenderPrimitive::Type::kCylinder;
    p.pose = s.pose;
    p.size = s.size;
    p.id = static_cast<int>(i);
    out.push_back(p);
  }
  return out;
}

std::vector<std::string> scene_names(const std::string& config_dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(config_dir + "/scenes"))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

PerceptionScene PerceptionScene::load(const std::string& config_dir, const std::string& name) {
  PerceptionScene ps;
  ps.scene = load_scene(config_dir + "/scenes/" + name + ".yaml");
  ps.model = load_urdf_file(config_dir + "/robots/toro/toro.urdf");
  Configuration c = Configuration::neutral(ps.model);
  c.base_position = ps.scene.base_position;
  c.base_orientation = ps.scene.base_orientation;
  for (const auto& [joint, q] : ps.scene.joint_positions) c.q[ps.model.joint(joint)] = q;
  Data data(ps.model);
  if (!ps.scene.stand_on.empty()) {
    forward_kinematics(ps.model, data, c);
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& f : ps.scene.stand_on)
      lowest = std::min(lowest, frame_pose(ps.model, data, ps.model.frame(f)).p.z());
    c.base_position.z() += ps.scene.ground_height - lowest;
  }
  ps.start_ = c;
  ps.pose_robot(Vec3::Zero());
  return ps;
}

void PerceptionScene::pose_robot(const Vec3& offset, double neck_pitch, double neck_yaw) {
  config = start_;
  config.base_position += offset;
  config.q[model.joint("neck_pitch")] = neck_pitch;
  config.q[model.joint("neck_yaw")] = neck_yaw;
  Data data(model);
  forward_kinematics(model, data, config);
  primitives = scene_primitives(scene);
  robot_primitives(model, data, kRobotId, 0.0, primitives);
  camera_pose = frame_pose(model, data, model.frame("head_camera_optical"));
}

}  // namespace mc::test
