// Sec. II-B: the continuous map of support surfaces. Its internal frame is the first frame's
// camera frame; each new frame's surfaces are moved into it by the last camera pose estimate and
// the camera's motion since (from the frames' poses), matched to the map by centroid proximity,
// and, with at least three matches, aligned by the rigid transform that best maps them onto the
// map's (map_alignment.hpp: centroids of whole views, planes and normals of all), matching again
// until the matches no longer change. The pose is filtered over frames: the alignment is the
// posterior of the prediction, whose uncertainty grows with the odometry's noise, and the
// matches (a Kalman update, map_alignment.hpp); an alignment farther from the odometry than its
// drift budget is refused (bad matches, not odometry error). Matched or overlapping surfaces are fused (also a second
// piece of a matched one, and map surfaces that grew into each other in one plane): centroid and
// normal by a 1/5 low-pass, boundaries by angular bins about the centroid keeping the farthest
// point per bin (a surface already seen whole takes boundary points only from frames aligned in
// all its directions: a frame that kept part of its pose prediction would smear the edges out);
// the others are added. Ids are stable; the map is published in the world frame.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mc/perception/map_alignment.hpp"
#include "mc/perception/segmentation.hpp"

namespace mc {

struct SurfaceMapParams {
  int bins = 72;                 // angular bins of a boundary over 2 pi
  double gain = 0.2;             // low-pass gain of a new observation (the paper's 1/5)
  double match_distance = 0.25;  // [m] centroids closer than this may match
  double match_angle = 0.25;     // [rad] ... when their normals differ by less
  double match_offset = 0.04;    // [m] ... and each centroid lies this close to the other's plane
  int min_matches = 1;           // matches needed to align a frame (the paper's centroid-only
                                 // alignment needs 3; planes and normals align what they observe)
  int max_iterations = 8;        // match-align rounds per frame
  double max_correction = 0.25;  // [m] and [rad]: a larger alignment is refused (bad matches)
  // The odometry (the frames' poses) drifts slowly: an alignment that would take the camera
  // further from it than drift_floor + drift_per_metre * (distance the camera travelled) [m, and
  // rad for the rotation] is refused (bad matches: a tread occluded by the one before it passes
  // for whole and its centroid pulls the frame along the stairs; on a 0.6 m walk the map drifted
  // 0.2 m). Set them to the odometry's error: a robot's kinematic odometry, a SLAM's pose.
  double drift_floor = 0.01;
  double drift_per_metre = 0.02;
  // The camera pose estimate is filtered over frames (a Kalman filter on its error): each frame's
  // prediction (the last estimate moved by the odometry's motion) grows less certain by the
  // odometry's noise, odometry_noise^2 per frame plus drift_per_metre^2 per metre moved [m^2, and
  // rad^2 for the rotation], and the alignment is the posterior of that prediction and the frame's
  // matches (map_alignment.hpp). A good odometry is then corrected slowly, so one frame's biased
  // matches (a part of a surface passing for whole) move the map by little; a poor one by the
  // matches alone. Without the filter each frame followed its matches wherever they observed.
  double odometry_noise_position = 0.0005;  // [m] per frame
  double odometry_noise_rotation = 0.0005;  // [rad] per frame
  // The odometry's roll and pitch do not drift (an IMU observes gravity): the alignment corrects
  // position and yaw only (map_alignment.hpp). false: all six, for a pose source without gravity.
  bool tilt_from_odometry = true;
  AlignmentWeights alignment;
  std::string check() const;
};

struct MapSurface {
  int64_t id = 0;
  Vec3 centroid = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  std::vector<Vec3> boundary;  // one point per occupied bin, counter-clockwise seen from above
  double area = 0;             // [m^2] of the boundary polygon
  int observations = 0;
  int64_t last_seen_utime = 0;
  bool complete = false;  // seen at least once whole (not cut by the image border)
};

struct MapUpdate {
  int observed = 0, matched = 0, fused = 0, added = 0;
  int merged = 0;               // map surfaces merged into another (pieces of one surface)
  int iterations = 0;           // match-align rounds
  bool aligned = false;         // the frame was aligned to the map (else the camera pose was trusted)
  int directions = 6;           // the alignment corrects: 6, or 4 with tilt_from_odometry
  int observed_directions = 0;  // of those, the matches constrained (map_alignment.hpp)
  Pose correction;              // applied to the pose prediction, map frame
  std::string note;             // why no alignment, when there was none
};

class SurfaceMap {
 public:
  explicit SurfaceMap(SurfaceMapParams params = {});
  const SurfaceMapParams& params() const { return params_; }

  // Adds a frame: `surfaces` in the camera's optical frame, `world_T_camera` the frame's pose.
  MapUpdate update(const std::vector<Surface>& surfaces, const Pose& world_T_camera, int64_t utime);
  void clear();
  // The camera pose source jumped (relocalised): the motion of the next frames is taken from
  // `world_T_camera` on, the map's estimate of the camera stays.
  void rebase(const Pose& world_T_camera);

  bool empty() const { return surfaces_.empty() && !initialised_; }
  // The map in the world frame (the first frame's pose defines it).
  std::vector<MapSurface> world_surfaces() const;
  const std::vector<MapSurface>& surfaces() const { return surfaces_; }  // map frame
  // The camera's pose in the world after the last update's alignment.
  Pose world_T_camera() const { return world_T_map_ * map_T_camera_; }

 private:
  struct Observation {
    Vec3 centroid, normal;
    std::vector<Vec3> points;  // boundary points
    bool complete = false;
    double area = 0, radius = 0;
  };
  bool overlap(const MapSurface& m, const Observation& o, double centroid_distance) const;
  bool same_plane(const Vec3& c1, const Vec3& n1, const Vec3& c2, const Vec3& n2) const;
  std::vector<int> match(const std::vector<Observation>& obs) const;
  int overlapping(const Observation& o) const;  // the nearest map surface it overlaps in one plane, or -1
  int merge_overlapping();                      // returns how many were merged away
  void fuse(MapSurface& m, const Observation& o, bool pose_observed, int64_t utime);
  void rebuild_boundary(MapSurface& m, const std::vector<Vec3>& points) const;

  SurfaceMapParams params_;
  std::vector<MapSurface> surfaces_;
  bool initialised_ = false;
  Pose world_T_map_, map_T_camera_, last_world_T_camera_;
  Pose odometry_map_T_world_;  // where the odometry alone puts the camera: this * world_T_camera
  double travelled_ = 0;       // [m] by the camera since the first frame (or the last rebase)
  // Of the camera pose estimate's error: position, rotation (map frame, about the camera).
  Eigen::Matrix<double, 6, 6> pose_covariance_ = Eigen::Matrix<double, 6, 6>::Zero();
  int64_t next_id_ = 1;
};

}  // namespace mc
