#include "mc/perception/map_alignment.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <optional>
#include <sstream>

namespace mc {

std::string AlignmentWeights::check() const {
  std::ostringstream e;
  if (!(centroid_sigma > 0) || !(plane_sigma > 0) || !(normal_sigma > 0))
    e << "centroid_sigma, plane_sigma and normal_sigma must be > 0";
  else if (!(prior_position > 0) || !(prior_rotation > 0))
    e << "prior_position and prior_rotation must be > 0";
  else if (!(observed_ratio >= 1))
    e << "observed_ratio must be >= 1";
  return e.str();
}

Alignment align_to_map(const std::vector<SurfaceMatch>& matches, const AlignmentWeights& w,
                       const std::optional<Vec3>& vertical, const AlignmentPrior* given) {
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  Alignment out;
  // The parameters: (t, w) = B y. All six, or (with `vertical`) t and a rotation about the vertical only.
  const int n = vertical ? 4 : 6;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(6, n);
  B.topLeftCorner<3, 3>().setIdentity();
  if (vertical)
    B.block<3, 1>(3, 3) = vertical->normalized();
  else
    B.bottomRightCorner<3, 3>().setIdentity();
  out.directions = n;
  if (matches.empty()) {
    if (given) out.covariance = given->covariance;  // nothing learnt
    return out;
  }
  // Rotate about the frame centroids' mean: translation and rotation decouple.
  Vec3 pivot = Vec3::Zero();
  for (const SurfaceMatch& m : matches) pivot += m.frame_centroid;
  pivot /= static_cast<double>(matches.size());

  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();  // p' = R (p - pivot) + pivot + t
  // A given prior about the camera, moved to the pivot: a rotation w about the camera is the same
  // rotation about the pivot plus the translation w x (pivot - camera), x_pivot = A x_camera.
  Mat6 A = Mat6::Identity();
  Eigen::MatrixXd prior_information;  // in the parameters y
  if (given) {
    A.topRightCorner<3, 3>() = -skew(pivot - given->centre);
    const Eigen::MatrixXd cov = B.transpose() * (A * given->covariance * A.transpose()) * B;
    prior_information = (cov + 1e-12 * Eigen::MatrixXd::Identity(n, n)).inverse();
  }
  // Position and rotation in units of their prior sigmas, so that the two compare.
  Eigen::VectorXd sigmas(n);
  if (given) {
    sigmas = prior_information.diagonal().cwiseInverse().cwiseSqrt();
  } else {
    sigmas.head<3>().setConstant(w.prior_position);
    sigmas.tail(n - 3).setConstant(w.prior_rotation);
  }
  const Eigen::MatrixXd scale = sigmas.asDiagonal(), scale_inv = sigmas.cwiseInverse().asDiagonal();
  double cost = 0;
  Eigen::MatrixXd information;  // of the last iteration, prior included
  for (int iteration = 0; iteration < 10; ++iteration) {
    Mat6 H6 = Mat6::Zero();
    Vec6 g6 = Vec6::Zero();
    cost = 0;
    auto add = [&](const Eigen::Matrix<double, Eigen::Dynamic, 6>& J, const Eigen::VectorXd& r, double sigma) {
      const double s = 1 / (sigma * sigma);
      H6 += s * J.transpose() * J;
      g6 += s * J.transpose() * r;
      cost += s * r.squaredNorm();
    };
    for (const SurfaceMatch& m : matches) {
      const Vec3 d = R * (m.frame_centroid - pivot);
      const Vec3 p = d + pivot + t;
      // d(p)/d(t, w) for a small rotation w applied on the left: [I, -[d]x].
      Eigen::Matrix<double, 3, 6> Jp;
      Jp << Mat3::Identity(), -skew(d);
      if (m.whole) add(Jp, m.map_centroid - p, w.centroid_sigma);
      add(m.map_normal.transpose() * Jp, Eigen::VectorXd::Constant(1, m.map_normal.dot(m.map_centroid - p)),
          w.plane_sigma);
      const Vec3 nf = R * m.frame_normal;
      Eigen::Matrix<double, 3, 6> Jn;
      Jn << Mat3::Zero(), -skew(nf);
      add(Jn, m.map_normal - nf, w.normal_sigma);
    }
    Eigen::MatrixXd H = B.transpose() * H6 * B;
    Eigen::VectorXd g = B.transpose() * g6;
    // The prior holds the correction at zero along the directions the matches do not observe
    // (information below observed_ratio times the prior's) and leaves the others to the data.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scale * H * scale);
    Eigen::MatrixXd prior_scaled = 1e-9 * Eigen::MatrixXd::Identity(n, n);
    out.observed_directions = 0;
    for (int i = 0; i < n; ++i) {
      if (eig.eigenvalues()(i) >= w.observed_ratio)
        ++out.observed_directions;
      else
        prior_scaled += eig.eigenvectors().col(i) * eig.eigenvectors().col(i).transpose();
    }
    // A given prior holds every direction, in proportion to the prediction's certainty there.
    const Eigen::MatrixXd prior = given ? prior_information : scale_inv * prior_scaled * scale_inv;
    Vec6 x;
    x << t, log_so3(R);
    H += prior;
    g -= prior * (B.transpose() * x);
    information = H;
    const Vec6 step = B * H.ldlt().solve(g);
    t += step.head<3>();
    R = exp_so3(step.tail<3>()) * R;
    if (step.norm() < 1e-12) break;
  }
  out.correction.R = R;
  out.correction.p = pivot + t - R * pivot;
  out.rms = std::sqrt(cost / (6.0 * matches.size()));
  if (given) {  // back about the camera: x_camera = A^-1 x_pivot
    Mat6 A_inv = Mat6::Identity();
    A_inv.topRightCorner<3, 3>() = skew(pivot - given->centre);
    const Mat6 cov_pivot = B * information.inverse() * B.transpose();
    out.covariance = A_inv * cov_pivot * A_inv.transpose();
  }
  return out;
}

}  // namespace mc
