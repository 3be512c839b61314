// Sec. II-B: the rigid correction that moves a frame's matched surfaces onto the map's.
//
// The paper aligns the centroids of at least three matches by the transform from their
// covariance. A centroid is only the surface's centroid when the surface was seen whole; a part
// seen at the image border has a centroid biased towards the inside of the image, but its plane
// is still exact. So each match contributes what it knows:
//   - a whole view (in the frame and in the map): centroid onto centroid (3 rows),
//   - every match: its centroid onto the map surface's plane (1 row) and normal onto normal,
// solved by weighted Gauss-Newton on the 6 parameters. A direction the matches do not observe
// (stairs seen only in part leave x, y and yaw free) keeps the pose prediction: a prior of the
// prediction's own uncertainty holds the correction at zero there and only there, so observed
// directions are not biased towards the prediction.
//
// Roll and pitch may be left out: an IMU observes gravity, so the odometry's tilt does not drift,
// while noise on the matched normals would tilt the map a little with every frame (a map 1.6
// degrees off stood 2-3 cm too high at the top of the building stairs). With `vertical` (the
// world's up in the map frame) the correction is a translation and a rotation about it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mc/model/spatial.hpp"

namespace mc {

struct AlignmentWeights {
  double centroid_sigma = 0.01;  // [m] of a whole surface's centroid
  double plane_sigma = 0.005;    // [m] of a centroid's distance to the matched plane
  double normal_sigma = 0.01;    // [rad] of a normal
  double prior_position = 0.05;  // [m] of the pose prediction per frame
  double prior_rotation = 0.05;  // [rad]
  double observed_ratio = 4.0;   // a direction counts as observed when the matches inform it this
                                 // many times more than the prior
  std::string check() const;
};

struct SurfaceMatch {
  Vec3 frame_centroid, frame_normal;  // the frame's surface, already in the map frame
  Vec3 map_centroid, map_normal;
  bool whole = false;  // seen whole in the frame and in the map
};

// The pose prediction's uncertainty, for a filter over frames (SurfaceMap): the covariance of the
// camera pose's error, position then rotation (both in the map frame, the rotation about
// `centre`, the camera's position). With it, the alignment is the posterior of that prior and the
// matches in every direction (a Kalman update), not the matches alone where they observe.
struct AlignmentPrior {
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Vec3 centre = Vec3::Zero();
};

struct Alignment {
  Pose correction;              // apply to the frame: correction * frame ~ map
  int directions = 6;           // corrected: 6 (x, y, z, roll, pitch, yaw), or 4 (x, y, z, yaw)
  int observed_directions = 0;  // of those
  double rms = 0;               // weighted residual of the matches after the correction
  // With a prior: the corrected pose's covariance, in the prior's terms (about its centre); zero
  // in the directions not corrected (roll and pitch with `vertical`).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

Alignment align_to_map(const std::vector<SurfaceMatch>& matches, const AlignmentWeights& weights = {},
                       const std::optional<Vec3>& vertical = std::nullopt, const AlignmentPrior* prior = nullptr);

}  // namespace mc
