// Segmentation of camera frames of config/scenes against their ground truth, shared by the
// perception tests and benchmarks: Hoover scores and edge errors over a family of views.
#pragma once

#include <string>
#include <vector>

#include "mc/perception/depth_multipliers.hpp"
#include "mc/perception/depth_sensor_model.hpp"
#include "mc/perception/segmentation.hpp"
#include "mc/perception/segmentation_metrics.hpp"

namespace mc::test {

constexpr double kXtionHfov = 58.0 * 3.14159265358979323846 / 180;  // Asus Xtion data sheet

// Multipliers learned from frames of the flat scene seen from many neck pitches and heights
// (known flat surfaces, known camera poses), with the sensor model's noise and distortion on.
DepthMultipliers learn_flat_floor_multipliers(const std::string& config_dir, const DepthSensorModel& sensor,
                                              int frames_per_pose = 1);

struct ViewScore {
  std::string scene;
  std::string view;  // how the robot stood
  HooverScore hoover;
  std::vector<double> edge_errors;    // [m] over the correctly detected regions
  std::vector<std::string> failures;  // one line per ground-truth region not correctly detected
};

// Every scene of config/scenes from the robot's start and a few poses around it (stepping
// forward, looking further down), each frame with its own noise.
std::vector<ViewScore> score_scenes(const std::string& config_dir, const DepthSensorModel& sensor,
                                    const DepthMultipliers* multipliers, const SegmentationParams& params = {});

}  // namespace mc::test
