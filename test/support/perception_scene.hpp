// A scene of config/scenes seen by the robot's head camera, for perception tests and benchmarks:
// the robot stands at the scene's start (as bullet_sim places it), the scene's shapes have ids
// 0..n-1 and the robot's collision shapes kRobotId + index.
#pragma once

#include <string>
#include <vector>

#include "mc/model/data.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/perception/depth_renderer.hpp"
#include "scene.hpp"

namespace mc::test {

constexpr int kRobotId = 1000;

struct PerceptionScene {
  Scene scene;
  Model model;
  Configuration config;
  std::vector<RenderPrimitive> primitives;  // scene then robot
  Pose camera_pose;                         // head_camera_optical in the world

  // Loads config/scenes/NAME.yaml and the TORO model from `config_dir`.
  static PerceptionScene load(const std::string& config_dir, const std::string& name);
  // Moves the robot's base by `offset` (world) and turns its neck, then updates primitives and camera.
  void pose_robot(const Vec3& offset, double neck_pitch = 0.0, double neck_yaw = 0.0);

 private:
  Configuration start_;
};

// The scene's shapes as primitives (ids = shape index).
std::vector<RenderPrimitive> scene_primitives(const Scene& scene);
// The names of config/scenes/*.yaml, sorted.
std::vector<std::string> scene_names(const std::string& config_dir);

}  // namespace mc::test
