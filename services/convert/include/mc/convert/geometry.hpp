// pose_t and wrench_t <-> libmc's Pose and 6-vectors.
#pragma once

#include <Eigen/Core>

#include "mc/model/spatial.hpp"
#include "mc/pose_t.hpp"
#include "mc/wrench_t.hpp"

namespace mc::convert {

Pose to_pose(const pose_t& m);
pose_t to_msg(const Pose& p);
// (force, torque); a 3-vector is a force only (bilateral contacts).
Eigen::Matrix<double, 6, 1> to_vector(const wrench_t& m);
wrench_t to_wrench(const Eigen::VectorXd& F);

}  // namespace mc::convert
