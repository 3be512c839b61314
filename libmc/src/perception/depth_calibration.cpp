#include "mc/perception/depth_calibration.hpp"

namespace mc {

DepthCalibration::DepthCalibration(const PinholeCamera& camera, int cell, std::vector<double> bin_depths,
                                   double outlier)
    : camera_(camera), outlier_(outlier), learner_(camera.width, camera.height, cell, std::move(bin_depths)) {}

int64_t DepthCalibration::add(const uint16_t* depth, double depth_unit, const Pose& world_T_optical,
                              const std::vector<RenderPrimitive>& primitives, int first_occluder_id) {
  renderer_.render(camera_, world_T_optical, primitives, view_);
  measured_.resize(camera_.width, camera_.height);
  truth_.resize(camera_.width, camera_.height);
  for (size_t i = 0; i < measured_.size(); ++i) {
    measured_.data[i] = static_cast<float>(depth[i] * depth_unit);
    const int32_t label = view_.label[i];
    const bool known = label != SurfaceLabel::kNoSurface && SurfaceLabel::id(label) < first_occluder_id;
    truth_.data[i] = known ? view_.depth[i] : 0.0f;
  }
  const int64_t before = learner_.samples();
  learner_.add(measured_, truth_, outlier_);
  ++frames_;
  return learner_.samples() - before;
}

}  // namespace mc
