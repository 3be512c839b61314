#include "mc/stance/hierarchical_ik.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cstdio>
#include <limits>

#include "mc/model/kinematics.hpp"

namespace mc {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// J^+ = J' (J J' + d^2 I)^-1
MatrixXd pseudo_inverse(const MatrixXd& J, double damping) {
  const MatrixXd JJt = J * J.transpose() + damping * damping * MatrixXd::Identity(J.rows(), J.rows());
  return J.transpose() * JJt.ldlt().solve(MatrixXd::Identity(J.rows(), J.rows()));
}

std::string fmt(const char* f, double a, double b = 0) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), f, a, b);
  return buf;
}

}  // namespace

const char* to_string(StanceResult::Status s) {
  switch (s) {
    case StanceResult::Status::kOk: return "ok";
    case StanceResult::Status::kContactsNotReached: return "contact frames not reached";
    case StanceResult::Status::kUnstable: return "not quasi-statically stable";
    case StanceResult::Status::kJointLimits: return "joint limits violated";
    case StanceResult::Status::kCollision: return "in collision";
  }
  return "?";
}

StanceSolver::StanceSolver(const Model& model, StanceOptions options)
    : model_(model), options_(std::move(options)), data_(model), rng_(options_.seed) {
  force_.options = loaded_force_.options = options_.force;
  for (const auto& j : options_.singular_joints) singular_.push_back(model.joint(j));
  if (options_.level_gains.size() != options_.levels.size())
    throw std::invalid_argument("StanceOptions: one gain per level");
}

void StanceSolver::evaluate(const ComConfiguration& y) {
  from_com_configuration(model_, data_, y);  // forward kinematics and CoM at y
  com_jacobian(model_, data_);
}

ComConfiguration StanceSolver::moved(const ComConfiguration& y, const VectorXd& dy) const {
  ComConfiguration out = y;
  out.com += dy.head<3>();
  out.base_rotation = exp_so3(dy.segment<3>(3)) * y.base_rotation;  // world-frame rotation
  out.q += dy.tail(model_.nq());
  return out;
}

// Level 0, eq. (10): dx = x_d - x(y) with the Jacobian in CoM coordinates. Needs evaluate().
double StanceSolver::contact_errors(const std::vector<Contact>& contacts, VectorXd& e, MatrixXd& J) {
  int rows = 0;
  for (const auto& c : contacts) rows += c.type == Contact::Type::kUnilateral ? 6 : 3;
  e.resize(rows);
  J.resize(rows, model_.nv());
  Mat6X Jf(6, model_.nv());
  int r = 0;
  double worst = 0;
  for (size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    const Pose X = frame_pose(model_, data_, frames_[i]);
    frame_jacobian(model_, data_, frames_[i], Reference::kWorldAligned, Jf);
    const int n = c.type == Contact::Type::kUnilateral ? 6 : 3;
    e.segment<3>(r) = c.pose.p - X.p;
    if (n == 6) e.segment<3>(r + 3) = log_so3(c.pose.R * X.R.transpose());
    J.middleRows(r, n) = Jf.topRows(n);
    worst = std::max(worst, e.segment(r, n).cwiseAbs().maxCoeff());
    r += n;
  }
  to_com_jacobian(data_, J);
  return worst;
}

// e_qp of eq. (18) at y (evaluates y).
double StanceSolver::stability(const std::vector<Contact>& contacts, const ComConfiguration& y) {
  (void)contacts;
  evaluate(y);
  auto e_qp = [&](ForceDistribution& force, const std::vector<Contact>& set) {
    force.set_contacts(model_, data_, set);
    const ForceDistributionResult& r = force.quasi_static();
    if (r.status == ForceDistributionResult::Status::kExact) return 0.0;
    if (r.status == ForceDistributionResult::Status::kResidual) return r.e_qp;
    return model_.total_mass * 9.81;  // no admissible wrench at all: as bad as unsupported
  };
  const double held = e_qp(force_, support_);
  // ... and, once the support holds it, the whole set with every contact carrying its minimum
  // load (6): the paths on either side of a shared stance hold it with all their contacts
  return held > 0 || loaded_.empty() ? held : e_qp(loaded_force_, loaded_);
}

// The finite-difference gradient of e_qp (the paper's choice for this constraint) along the
// motions that keep the contact frames: N_0' grad e_qp, from differences along an orthonormal
// basis of the null space of J0 (fewer force distributions than nv). Level 0 removes every
// other component of a lower level's step in (16); a step from the full gradient would keep
// only its null-space share, (|N_0 grad| / |grad|)^2 of the wanted decrease (about 2% for a
// robot on one foot and a hand), and the search would crawl. Evaluates moved configurations.
VectorXd StanceSolver::stability_gradient(const std::vector<Contact>& contacts, const ComConfiguration& y, double eqp,
                                          const MatrixXd& J0) {
  return null_space_gradient([&](const ComConfiguration& x) { return stability(contacts, x); }, y, eqp, J0);
}

VectorXd StanceSolver::null_space_gradient(const std::function<double(const ComConfiguration&)>& f,
                                           const ComConfiguration& y, double f_y, const MatrixXd& J0) {
  const int nv = model_.nv();
  Eigen::ColPivHouseholderQR<MatrixXd> qr(J0.transpose());
  const int rank = static_cast<int>(qr.rank());
  const MatrixXd Q = qr.householderQ();
  const MatrixXd Z = Q.rightCols(nv - rank);  // null(J0)
  VectorXd g(Z.cols());
  const double h = 1e-6;
  for (int i = 0; i < Z.cols(); ++i) g[i] = (f(moved(y, h * Z.col(i))) - f_y) / h;
  return Z * g;
}

// The finite-difference gradient of a pair's penetration-signed distance (evaluates moved
// configurations).
VectorXd StanceSolver::distance_gradient(const CollisionDistance& p, const ComConfiguration& y) {
  const int nv = model_.nv();
  VectorXd grad(nv);
  const double h = 1e-6;
  for (int i = 0; i < nv; ++i) {
    VectorXd step = VectorXd::Zero(nv);
    step[i] = h;
    evaluate(moved(y, step));
    collision_->update(data_);
    grad[i] = (collision_->distance(p) - p.distance) / h;
  }
  return grad;
}

bool StanceSolver::robustness_enabled() const {
  const auto& r = options_.robustness;
  return r.iterations > 0 && (r.cop_scale < 1 || r.friction_scale < 1 || r.torque_scale < 1);
}

double StanceSolver::robust_e_qp(const ComConfiguration& y) {
  evaluate(y);
  robust_force_.set_contacts(model_, data_, robust_support_);
  const ForceDistributionResult& r = robust_force_.quasi_static();
  if (r.status == ForceDistributionResult::Status::kExact) return 0.0;
  if (r.status == ForceDistributionResult::Status::kResidual) return r.e_qp;
  return model_.total_mass * 9.81;
}

double StanceSolver::singularity_shortfall(const ComConfiguration& y) const {
  double s = 0;
  for (int j : singular_) s += std::max(0.0, options_.singularity_margin - std::fabs(y.q[j]));
  return s;
}

bool StanceSolver::is_stance(const std::vector<Contact>& contacts, const ComConfiguration& y) {
  if (stability(contacts, y) > options_.stability_tolerance) return false;  // evaluates y
  VectorXd e;
  MatrixXd J;
  contact_errors(contacts, e, J);
  int r = 0;
  for (const auto& c : contacts) {
    if (e.segment<3>(r).norm() > options_.position_tolerance) return false;
    if (c.type == Contact::Type::kUnilateral && e.segment<3>(r + 3).norm() > options_.orientation_tolerance)
      return false;
    r += c.dim();
  }
  for (int j = 0; j < model_.nq(); ++j) {
    const Joint& jt = model_.joints[j];
    if (jt.has_position_limits && (y.q[j] < jt.lower - 1e-9 || y.q[j] > jt.upper + 1e-9)) return false;
  }
  for (const auto& p : collisions())
    if (p.distance <= 0.5 * options_.collision_distance) return false;
  return true;
}

// The step nearest `dy` that keeps the contact frames (J0 dy = 0) and, to first order, the
// joint limits, the singular joints' margins and the clearance of pairs nearer than
// collision_distance (a pair may close to 0.6 of it; the stance accepts half). A small QP.
bool StanceSolver::robust_step(const ComConfiguration& y, const MatrixXd& J0, VectorXd& dy) {
  const int nv = model_.nv();
  std::vector<std::pair<VectorXd, double>> rows;  // a' dy <= b
  for (int j = 0; j < model_.nq(); ++j) {
    const Joint& jt = model_.joints[j];
    if (!jt.has_position_limits) continue;
    rows.emplace_back(VectorXd::Unit(nv, 6 + j), std::max(0.0, jt.upper - y.q[j]));
    rows.emplace_back(-VectorXd::Unit(nv, 6 + j), std::max(0.0, y.q[j] - jt.lower));
  }
  for (int j : singular_) {
    const Joint& jt = model_.joints[j];
    const double side = jt.upper <= 1e-9 ? -1.0 : jt.lower >= -1e-9 ? 1.0 : (y.q[j] >= 0 ? 1.0 : -1.0);
    rows.emplace_back(-side * VectorXd::Unit(nv, 6 + j), std::max(0.0, side * y.q[j] - options_.singularity_margin));
  }
  evaluate(y);
  for (const auto& p : collisions())
    rows.emplace_back(-distance_gradient(p, y), std::max(0.0, p.distance - 0.6 * options_.collision_distance));
  MatrixXd A(rows.size(), nv);
  VectorXd b(rows.size());
  for (size_t i = 0; i < rows.size(); ++i)
    A.row(static_cast<int>(i)) = rows[i].first.transpose(), b[i] = rows[i].second;
  const VectorXd target = dy;
  if (step_qp_.solve(MatrixXd::Identity(nv, nv), -target, J0, VectorXd::Zero(J0.rows()), A, b) != qp::Status::kOptimal)
    return false;
  dy = step_qp_.x();
  return dy.squaredNorm() > 1e-16;
}

// Descent on the tighter model's e_qp along null(J0), each step brought back onto the contact
// frames by Newton steps on level 0 and kept only when the result is still a stance, no nearer
// a singularity, and held better by the tighter model.
double StanceSolver::make_robust(const std::vector<Contact>& contacts, ComConfiguration& y) {
  // [rad] the pass may bring singular joints this much nearer their zero in all (the frames'
  // second-order correction moves them past the step's linear bound)
  constexpr double kSingularSlack = 0.005;
  const auto& opt = options_.robustness;
  robust_support_ = support_;
  for (auto& c : robust_support_) {
    if (c.type != Contact::Type::kUnilateral) continue;
    const Eigen::Vector2d mid = 0.5 * (c.rect_min + c.rect_max), half = 0.5 * opt.cop_scale * (c.rect_max - c.rect_min);
    c.rect_min = mid - half, c.rect_max = mid + half;
    c.friction *= opt.friction_scale;
  }
  robust_force_.options = options_.force;
  robust_force_.options.torque_scale *= opt.torque_scale;
  double er = robust_e_qp(y);
  const double singular = singularity_shortfall(y);
  VectorXd e0;
  MatrixXd J0;
  const double good_enough = 1e-4 * model_.total_mass * model_.gravity.norm();  // [N] of a soft objective
  for (int it = 0; it < opt.iterations && er > good_enough; ++it) {
    evaluate(y);
    contact_errors(contacts, e0, J0);
    const VectorXd g = null_space_gradient([&](const ComConfiguration& x) { return robust_e_qp(x); }, y, er, J0);
    if (g.squaredNorm() < 1e-12) break;
    VectorXd dy = g * (-er / g.squaredNorm());  // a Newton step toward e_qp = 0
    if (const double big = dy.cwiseAbs().maxCoeff(); big > opt.max_step) dy *= opt.max_step / big;
    if (!robust_step(y, J0, dy)) break;
    bool improved = false;
    for (double alpha = 1.0; alpha >= 1.0 / 16 && !improved; alpha *= 0.5) {
      ComConfiguration trial = moved(y, alpha * dy);
      for (int k = 0; k < 5; ++k) {  // back onto the frames (the step left them at second order)
        evaluate(trial);
        if (contact_errors(contacts, e0, J0) <= 0.1 * options_.position_tolerance) break;
        trial = moved(trial, pseudo_inverse(J0, options_.damping) * e0);
      }
      if (singularity_shortfall(trial) > singular + kSingularSlack || !is_stance(contacts, trial)) continue;
      const double t = robust_e_qp(trial);
      if (t < er * (1 - 1e-3)) y = trial, er = t, improved = true;
    }
    if (!improved) break;
  }
  return er;
}

// A last, strictly lexicographic pass after a failed search: Newton steps on the contact frames
// (level 0) with stability in their null space, a step kept only when it does not lose the
// frames. The weighted merit of the search can trade a fraction of a millimetre at a contact
// for stability; this pass undoes that, so that a failure names the constraint that cannot be
// met. Returns whether `y` became a valid stance.
bool StanceSolver::polish(const std::vector<Contact>& contacts, ComConfiguration& y) {
  const int nq = model_.nq();
  VectorXd e0;
  MatrixXd J0;
  auto frame_error = [&](const ComConfiguration& x, double& eqp) {
    eqp = stability(contacts, x);  // evaluates x
    contact_errors(contacts, e0, J0);
    double pos = 0, ori = 0;
    int r = 0;
    for (const auto& c : contacts) {
      pos = std::max(pos, e0.segment<3>(r).norm());
      if (c.type == Contact::Type::kUnilateral) ori = std::max(ori, e0.segment<3>(r + 3).norm());
      r += c.dim();
    }
    return std::max(pos / options_.position_tolerance, ori / options_.orientation_tolerance);  // <= 1: reached
  };
  double eqp = 0;
  double err = frame_error(y, eqp);
  for (int it = 0; it < 50; ++it) {
    bool within_limits = true;
    for (int j = 0; j < nq; ++j) {
      const Joint& jt = model_.joints[j];
      if (jt.has_position_limits && (y.q[j] < jt.lower - 1e-9 || y.q[j] > jt.upper + 1e-9)) within_limits = false;
    }
    bool clear = true;
    for (const auto& p : collisions()) clear = clear && p.distance > 0.5 * options_.collision_distance;
    if (err <= 1 && eqp <= options_.stability_tolerance && within_limits && clear) return true;
    evaluate(y);
    contact_errors(contacts, e0, J0);
    const MatrixXd J0p = pseudo_inverse(J0, options_.damping);
    const VectorXd dy_frames = J0p * e0;
    VectorXd dy = dy_frames;
    if (eqp > options_.stability_tolerance) {
      const VectorXd row = stability_gradient(contacts, y, eqp, J0);
      if (row.squaredNorm() > 1e-12) dy += row * (-eqp / row.squaredNorm());
    }
    // with stability first; when that loses the frames, the frames alone
    bool improved = false;
    for (const VectorXd* step : {static_cast<const VectorXd*>(&dy), &dy_frames})
      for (double alpha = 1.0; alpha >= 1.0 / 64 && !improved; alpha *= 0.5) {
        const ComConfiguration trial = moved(y, alpha * *step);
        double trial_eqp = 0;
        const double trial_err = frame_error(trial, trial_eqp);
        if (trial_err <= std::max(1.0, err) && (trial_eqp < eqp || trial_err < err))
          y = trial, err = trial_err, eqp = trial_eqp, improved = true;
      }
    if (!improved) return false;
  }
  return false;
}

std::vector<CollisionDistance> StanceSolver::collisions() {
  if (!collision_) return {};
  collision_->update(data_);
  return collision_->close_pairs(options_.collision_distance);
}

double StanceSolver::merit(const std::vector<Contact>& contacts, const ComConfiguration& y,
                           const ComConfiguration* reference) {
  const double weight = model_.total_mass * 9.81;
  const double eqp = stability(contacts, y) / weight;  // evaluates y
  VectorXd e;
  MatrixXd J;
  contact_errors(contacts, e, J);
  double limits = 0, singular = 0;
  for (int j = 0; j < model_.nq(); ++j) {
    const Joint& jt = model_.joints[j];
    if (!jt.has_position_limits) continue;
    limits += std::pow(std::max(0.0, jt.lower - y.q[j]), 2) + std::pow(std::max(0.0, y.q[j] - jt.upper), 2);
  }
  for (int j : singular_) singular += std::pow(std::max(0.0, options_.singularity_margin - std::fabs(y.q[j])), 2);
  double posture = 0;
  if (reference) posture = (reference->q - y.q).squaredNorm();
  // Clearance counts only below 3/4 of collision_distance: the level pushes every pair out to
  // collision_distance, but a stance is accepted from half of it, and a merit that kept
  // rewarding the last millimetres would rank a stance unstable by 0.1 N with 1 cm clearance
  // above a stable one with 6 mm, and the search would stall there.
  double penetration = 0;
  for (const auto& p : collisions()) penetration += std::pow(std::max(0.0, counted_clearance() - p.distance), 2);
  // priorities as weights: 1 mm at a contact ~ 1% of the weight unbalanced ~ 10 mrad past a limit
  return 1e6 * e.squaredNorm() + 1e4 * eqp * eqp + 1e4 * limits + 1e4 * penetration + 1e2 * singular + 1e-3 * posture;
}

StanceResult StanceSolver::solve(const std::vector<Contact>& contacts, const ComConfiguration& initial,
                                 const ComConfiguration* reference, const std::vector<Contact>* support) {
  support_ = support ? *support : contacts;
  loaded_.clear();
  if (support && support->size() < contacts.size()) loaded_ = contacts;
  frames_.clear();
  for (const auto& c : contacts) frames_.push_back(model_.frame(c.end_effector));
  if (collision_) {  // feet touch their supports, hands their rails
    std::vector<std::pair<int, int>> allowed;
    for (size_t i = 0; i < contacts.size(); ++i) {
      for (int o : collision_->contact_surfaces(contacts[i].pose, contacts[i].type == Contact::Type::kUnilateral))
        allowed.emplace_back(model_.frames[frames_[i]].body, o);
    }
    collision_->set_allowed(allowed);
  }
  const int nv = model_.nv(), nq = model_.nq();
  rng_.seed(options_.seed);
  StanceResult result;
  ComConfiguration y = initial, best = initial;
  double best_merit = merit(contacts, y, reference);
  double current = best_merit;
  int stalled = 0, attempt = 0;  // iterations without progress, iterations of this attempt
  VectorXd e0;
  MatrixXd J0;

  for (;;) {
    // ----- levels at y
    const double eqp = stability(contacts, y);  // leaves the kinematics of y evaluated
    contact_errors(contacts, e0, J0);
    double ori_err = 0;
    {
      int r = 0;
      for (const auto& c : contacts) {
        if (c.type == Contact::Type::kUnilateral) ori_err = std::max(ori_err, e0.segment<3>(r + 3).norm());
        r += c.type == Contact::Type::kUnilateral ? 6 : 3;
      }
    }
    double pos_only = 0;
    {
      int r = 0;
      for (const auto& c : contacts) {
        pos_only = std::max(pos_only, e0.segment<3>(r).norm());
        r += c.type == Contact::Type::kUnilateral ? 6 : 3;
      }
    }
    bool within_limits = true;
    for (int j = 0; j < nq; ++j) {
      const Joint& jt = model_.joints[j];
      if (jt.has_position_limits && (y.q[j] < jt.lower - 1e-9 || y.q[j] > jt.upper + 1e-9)) within_limits = false;
    }
    const bool reached = pos_only <= options_.position_tolerance && ori_err <= options_.orientation_tolerance;
    std::vector<CollisionDistance> self_hits, env_hits;
    for (const auto& p : collisions()) (p.environment ? env_hits : self_hits).push_back(p);
    bool clear = true;
    for (const auto* hits : {&self_hits, &env_hits})
      for (const auto& p : *hits) clear = clear && p.distance > 0.5 * options_.collision_distance;
    if (reached && eqp <= options_.stability_tolerance && within_limits && clear) {
      result.status = StanceResult::Status::kOk;
      best = y;
      break;
    }
    if (attempt >= options_.max_iterations || stalled >= 15) {
      // a local minimum or out of budget: restart from a perturbed best, or give up
      if (result.restarts >= options_.max_restarts) {
        y = best;
        break;
      }
      ++result.restarts;
      const double p = options_.perturbation * std::pow(2.0, result.restarts - 1);
      std::uniform_real_distribution<double> u(-p, p);
      y = best;
      for (int j = 0; j < nq; ++j) {
        y.q[j] += u(rng_);
        const Joint& jt = model_.joints[j];
        if (jt.has_position_limits) y.q[j] = std::clamp(y.q[j], jt.lower, jt.upper);
      }
      current = merit(contacts, y, reference);
      stalled = attempt = 0;
      continue;
    }

    // ----- lower levels (eqs. 13-15), from the lowest up
    // Joint limits: a violated limit is a row of the joint-limit level; a joint only within
    // `joint_limit_margin` of its limit is pushed back at the singularity level, below stability.
    // As one level, the margin rows took the degrees of freedom that stability needed (a hip roll
    // 12 mrad and an elbow 19 mrad from their limits in the one-foot-and-hand stances of the
    // stairs: e_qp stuck at 0.14 N, 7 restarts), although the merit only counts violations.
    auto limit_rows = [&](bool violated, std::vector<std::pair<double, VectorXd>>& rows) {
      for (int j = 0; j < nq; ++j) {
        const Joint& jt = model_.joints[j];
        if (!jt.has_position_limits) continue;
        const double lo = jt.lower + options_.joint_limit_margin, hi = jt.upper - options_.joint_limit_margin;
        const bool beyond = y.q[j] < jt.lower || y.q[j] > jt.upper;
        if (beyond != violated || (y.q[j] >= lo && y.q[j] <= hi)) continue;
        VectorXd row = VectorXd::Zero(nv);
        row[6 + j] = 1;
        rows.emplace_back((y.q[j] < lo ? lo : hi) - y.q[j], row);
      }
    };
    VectorXd dy_next = VectorXd::Zero(nv);
    for (int l = static_cast<int>(options_.levels.size()) - 1; l >= 0; --l) {
      std::vector<std::pair<double, VectorXd>> rows;  // (error, Jacobian row)
      switch (options_.levels[l]) {
        case StanceOptions::Level::kJointLimits:
          limit_rows(true, rows);  // limits violated
          break;
        case StanceOptions::Level::kSelfCollision:
        case StanceOptions::Level::kEnvironmentCollision: {
          const auto& hits = options_.levels[l] == StanceOptions::Level::kSelfCollision ? self_hits : env_hits;
          for (const auto& p : hits) {
            // a pair the merit no longer counts (see merit()) takes no degrees of freedom from
            // the levels below
            if (p.distance >= counted_clearance()) continue;
            const VectorXd grad = distance_gradient(p, y);
            if (grad.squaredNorm() > 1e-12) rows.emplace_back(options_.collision_distance - p.distance, grad);
          }
          if (!hits.empty()) {
            evaluate(y);
            collision_->update(data_);
          }
          break;
        }
        case StanceOptions::Level::kStability:
          if (eqp > options_.stability_tolerance) {
            const VectorXd grad = stability_gradient(contacts, y, eqp, J0);
            if (grad.squaredNorm() > 1e-12) rows.emplace_back(-eqp, grad);
            evaluate(y);
          }
          break;
        case StanceOptions::Level::kSingularity:
          limit_rows(false, rows);  // joints within the margin of a limit, not beyond it
          for (int j : singular_) {
            const Joint& jt = model_.joints[j];
            // the side of zero the joint's range lies on (knees bend one way)
            const double side = jt.upper <= 1e-9 ? -1.0 : jt.lower >= -1e-9 ? 1.0 : (y.q[j] >= 0 ? 1.0 : -1.0);
            if (side * y.q[j] < options_.singularity_margin) {
              VectorXd row = VectorXd::Zero(nv);
              row[6 + j] = 1;
              rows.emplace_back(side * options_.singularity_margin - y.q[j], row);
            }
          }
          break;
        case StanceOptions::Level::kPosture:
          if (reference) {
            for (int j = 0; j < nq; ++j) {
              VectorXd row = VectorXd::Zero(nv);
              row[6 + j] = 1;
              rows.emplace_back(reference->q[j] - y.q[j], row);
            }
          }
          break;
      }
      if (rows.empty()) continue;  // N_l = I: dy_l = dy_{l+1}
      MatrixXd Jl(rows.size(), nv);
      VectorXd el(rows.size());
      for (size_t i = 0; i < rows.size(); ++i) el[i] = rows[i].first, Jl.row(i) = rows[i].second.transpose();
      const MatrixXd Jp = pseudo_inverse(Jl, options_.damping);
      dy_next = options_.level_gains[l] * Jp * el + (dy_next - Jp * (Jl * dy_next));  // K_l J_l^+ e_l + N_l dy_{l+1}
    }
    // ----- level 0 (eq. 12): dy = K J^+ dx + N_0 dy_1
    const MatrixXd J0p = pseudo_inverse(J0, options_.damping);
    const VectorXd dy = options_.gain * J0p * e0 + (dy_next - J0p * (J0 * dy_next));

    // ----- backtracking line search on the merit function
    double alpha = 1.0;
    ComConfiguration trial = moved(y, dy);
    double m = merit(contacts, trial, reference);
    while (m >= current && alpha > 1.0 / 64) {
      alpha *= 0.5;
      trial = moved(y, alpha * dy);
      m = merit(contacts, trial, reference);
    }
    stalled = m < current * (1 - 1e-6) ? 0 : stalled + 1;
    if (m < current || alpha <= 1.0 / 64) y = trial, current = m;
    if (current < best_merit) best = y, best_merit = current;
    ++result.iterations;
    ++attempt;
  }

  if (result.status != StanceResult::Status::kOk && polish(contacts, best)) result.status = StanceResult::Status::kOk;
  if (result.status == StanceResult::Status::kOk && robustness_enabled())
    result.robust_e_qp = make_robust(contacts, best);

  // ----- the answer, with what failed
  result.y = best;
  const double eqp = stability(contacts, best);
  result.config = from_com_configuration(model_, data_, best);
  com_jacobian(model_, data_);
  VectorXd e;
  MatrixXd J;
  contact_errors(contacts, e, J);
  int r = 0;
  for (const auto& c : contacts) {
    result.position_error = std::max(result.position_error, e.segment<3>(r).norm());
    if (c.type == Contact::Type::kUnilateral)
      result.orientation_error = std::max(result.orientation_error, e.segment<3>(r + 3).norm());
    r += c.type == Contact::Type::kUnilateral ? 6 : 3;
  }
  std::string collision_text;
  result.clearance = std::numeric_limits<double>::infinity();
  if (collision_) {
    collision_->update(data_);
    for (const auto& p : collision_->close_pairs(1.0))
      if (p.distance < result.clearance) result.clearance = p.distance, collision_text = collision_->describe(p);
  }
  force_.set_contacts(model_, data_, support_);
  const ForceDistributionResult& fr = force_.quasi_static();
  result.wrenches = fr.wrenches;
  result.tau = fr.tau;
  result.e_qp = eqp;
  if (result.status != StanceResult::Status::kOk) {
    if (result.position_error > options_.position_tolerance ||
        result.orientation_error > options_.orientation_tolerance) {
      result.status = StanceResult::Status::kContactsNotReached;
      result.message =
          fmt("contact frames not reached: %.4f m, %.4f rad away", result.position_error, result.orientation_error);
    } else if (eqp > options_.stability_tolerance) {
      result.status = StanceResult::Status::kUnstable;
      result.message = fmt("not quasi-statically stable: e_qp = %.3g N", eqp);
    } else if (result.clearance <= 0.5 * options_.collision_distance) {
      result.status = StanceResult::Status::kCollision;
      result.message = "in collision: " + collision_text;
    } else {
      result.status = StanceResult::Status::kJointLimits;
      result.message = "joint limits violated";
    }
  }
  return result;
}

}  // namespace mc
