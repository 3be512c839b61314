// The safety supervisor around the balancing controller: which reference it tracks at each
// tick, and when to stop trusting the plan or the state (issue #6, "Safety").
//   IDLE       nothing ticked yet
//   BALANCING  both feet balancing, holding the stance the robot was in when the state started
//   FOLLOWING  a plan, in plan time; its final stance is held once it is done
//   HOLD       plan time frozen: the force distribution (26) left a residual beyond
//              max_qp_residual for max_residual_pause with the plan paused, or the CoM or an
//              interaction end effector is off by more than its bound. The robot balances on the contacts of that
//              instant; a new plan may take over.
//   FALLEN     the base tilted beyond max_tilt, or the CoM sank below min_com_height_ratio of its
//              height over the soles when the stance was taken: joint damping only, plans
//              refused, until the state's clock goes back (a reset) and the stance is taken again
//   DAMPING    a state arrived more than max_state_age after the previous one: joint damping
//              only, for that tick. A plan being followed is paused: the robot balances on the
//              plan's reference of that instant, at rest, until plan_pause seconds of state time
//              have passed without another late state, and the plan goes on from there
//              (FOLLOWING throughout, the pause and the resumption reported). After a gap
//              beyond max_outage a plan is held (HOLD), and without one the stance is taken
//              again where the robot is. State time going backwards (a simulator reset) drops
//              the plan and takes the stance again.
// No LCM here: the service feeds it states and plans and publishes what it returns.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mc/control/balance_controller.hpp"
#include "mc/control/plan_follower.hpp"

namespace mc {

enum class ControlMode : int8_t { kIdle, kBalancing, kFollowing, kHold, kDamping, kFallen };

struct SupervisorConfig {
  std::vector<std::string> feet{"l_sole", "r_sole"};  // balancing without a plan
  double foot_friction = 0.7;
  double foot_min_normal_force = 10;                                         // f_z^min of eq. (6) [N]
  Eigen::Vector2d foot_rect_min{-0.09, -0.045}, foot_rect_max{0.09, 0.045};  // eq. (9) [m]
  double max_state_age = 0.005;                                              // [s]
  double max_outage = 0.1;                                                   // [s]
  // [s] of state time on time after a late state before a paused plan goes on (a loaded
  // machine delays states in bursts; the robot settles on the paused reference meanwhile)
  double plan_pause = 0.3;
  double damping = 5.0;                 // [N m s/rad]
  double max_com_error = 0.05;          // [m]
  double max_interaction_error = 0.05;  // [m]
  // [N] a residual of (26) beyond this pauses the plan; 0: the residual that would displace the
  // CoM by residual_com_offset against the CoM compliance, residual_com_offset * min(K_t)
  // (7.5 N for the default 1500 N/m: 0.7 % of TORO's weight)
  double max_qp_residual = 0;
  double residual_com_offset = 0.005;  // [m]
  double max_residual_pause = 1.0;     // [s] of state time with the residual beyond it: HOLD
  double max_plan_start_error = 0.03;  // [m] CoM of the plan's first waypoint to the robot's
  double plan_blend_time = 2.0;        // [s] see start_from()
  double max_tilt = 1.0;               // [rad] of the base's z axis from the vertical: fallen
  double min_com_height_ratio = 0.5;   // CoM over the lowest sole below this share of the stance's: fallen

  double residual_bound(const BalanceGains& gains) const {
    return max_qp_residual > 0 ? max_qp_residual : residual_com_offset * gains.com_stiffness.minCoeff();
  }
};

// What one tick commands.
struct ControlTick {
  Eigen::VectorXd tau;                          // joint torques
  std::vector<GraspEvent> events;               // grasps and releases due now
  const BalanceReference* reference = nullptr;  // tracked this tick (null when damping)
  const BalanceOutput* output = nullptr;        // the controller's (null when damping)
  int phase = -1, contact_set = -1;             // of the plan, when following
};

class Supervisor {
 public:
  Supervisor(const Model& model, SupervisorConfig config, BalanceGains gains = {});

  // Takes plan `id` over from the next tick on, blended from the current posture. Returns an
  // empty string, or why the plan was refused (and nothing changes).
  std::string follow(const SequencePlan& plan, int64_t id);
  // The same for a plan the robot may already be part of the way through (a restarted
  // controller given the plan it was following): from the waypoint closest to the robot's CoM
  // among those whose contacts the robot's end effectors are on (within 3 cm), blended from the
  // current posture; refused with the reason when there is none within max_plan_start_error.
  std::string resume(const SequencePlan& plan, int64_t id);
  static constexpr double kResumeContactTolerance = 0.03;  // [m]

  // One tick for the state measured at `time` [s] (configuration, nu = (v_b, w_b, qdot)).
  const ControlTick& tick(double time, const Configuration& config, const Eigen::VectorXd& nu);

  ControlMode mode() const { return mode_; }
  const std::string& message() const { return message_; }
  // Whether mode or message changed since the last call (a service reports each change once).
  bool take_change();

  const PlanFollower* follower() const { return follower_.get(); }
  int64_t plan_id() const { return plan_id_; }
  const SupervisorConfig& config() const { return config_; }
  const BalanceController& controller() const { return controller_; }

 private:
  void set_mode(ControlMode mode, const std::string& why);
  void take_stance(const Configuration& config);
  void check_tracking(const BalanceOutput& out, double time);
  std::string refusal(const SequencePlan& plan) const;  // why no plan can be taken over, "" when it can
  void take_over(const SequencePlan& plan, int64_t id, const std::string& message);
  std::string fallen(const Data& data) const;  // why the robot has fallen, "" when it has not
  double lowest_sole(const Data& data) const;

  const Model& model_;
  SupervisorConfig config_;
  BalanceController controller_;
  Data data_;
  std::unique_ptr<PlanFollower> follower_;
  int64_t plan_id_ = -1;
  BalanceReference stance_;  // BALANCING reference
  bool has_stance_ = false;
  double stance_com_height_ = 0;  // [m] CoM over the lowest sole when the stance was taken
  bool has_time_ = false;
  double last_time_ = 0;
  double resume_time_ = 0;        // [s] state time at which a paused plan goes on
  double residual_bound_ = 0;     // [N] SupervisorConfig::residual_bound
  double residual_since_ = -1;    // [s] state time since which the residual is beyond max_qp_residual (-1: it is not)
  const char* pause_cause_ = "";  // what the plan is paused for, for the resumption's message
  static constexpr const char* kAfterLateState = "after a late state";
  static constexpr const char* kResidualCleared = "once the residual of (26) was back within its bound";
  Configuration current_;
  ControlMode mode_ = ControlMode::kIdle;
  std::string message_ = "waiting for the first state";
  bool changed_ = false;
  ControlTick tick_;
};

const char* to_string(ControlMode mode);

}  // namespace mc
