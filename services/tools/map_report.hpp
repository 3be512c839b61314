// The perceived map of a recorded run against the scene's true surfaces (Sec. II), for the demo
// report: a top view of the true support faces (the up-facing tops of the SCENE's boxes), the
// last SURFACE_MAP's boundaries and the last footstep plan; the edge error of every map boundary
// vertex that lies on an edge (outside the true face, or within `edge_band` inside it: a vertex
// further inside is where the view, not the surface, ended); and the planners' times.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "mc/footstep_plan_t.hpp"
#include "mc/scene_t.hpp"
#include "mc/surface_map_t.hpp"

namespace mc::report {

class MapReport {
 public:
  double edge_band = 0.03;  // [m]

  void on_scene(const scene_t& scene) { scene_ = scene, has_scene_ = true; }
  void on_map(const surface_map_t& map) { map_ = map, has_map_ = true; }
  void on_footstep_plan(const footstep_plan_t& plan);
  void on_contact_plan_time(double seconds) { contact_times_.push_back(seconds); }
  bool has_map() const { return has_map_ && has_scene_; }

  // [m] per vertex on an edge, over the map's surfaces that match a true face (stepped_on: only
  // those a footstep plan put a foot on)
  std::vector<double> edge_errors(bool stepped_on = false) const;
  // Into `dir`: truth.csv, map.csv, footsteps.csv, map.gp (map_top.png); the PNG written.
  std::vector<std::string> write(const std::string& dir) const;
  std::string summary() const;

 private:
  struct Face {
    std::string name;
    std::vector<Eigen::Vector2d> corners;  // counter-clockwise from above
    double z = 0;
  };
  std::vector<Face> faces() const;

  scene_t scene_{};
  surface_map_t map_{};
  bool has_scene_ = false, has_map_ = false;
  footstep_plan_t steps_{};
  bool has_steps_ = false;
  std::vector<double> step_times_, contact_times_;
  std::vector<int64_t> stepped_on_;  // surface ids of every footstep planned
};

}  // namespace mc::report
