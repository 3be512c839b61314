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
#pragma once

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

struct Alignment {
  Pose correction;              // apply to the frame: correction * frame ~ map
  int observed_directions = 0;  // of 6 (x, y, z, roll, pitch, yaw in the map frame)
  double rms = 0;               // weighted residual of the matches after the correction
};

Alignment align_to_map(const std::vector<SurfaceMatch>& matches, const AlignmentWeights& weights = {});

}  // namespace mc
