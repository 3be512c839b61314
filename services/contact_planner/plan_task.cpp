#include "plan_task.hpp"

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>

#include "mc/convert/contacts.hpp"
#include "mc/convert/geometry.hpp"
#include "mc/convert/scene.hpp"
#include "mc/model/kinematics.hpp"
#include "task_file.hpp"

namespace mc {

namespace {

std::string at(const Vec3& p) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return buf;
}

Contact foot(const std::string& frame, const std::string& label, const Pose& pose, const FootContactOptions& o) {
  Contact c;
  c.end_effector = frame, c.label = label, c.pose = pose;
  c.torsional_friction = o.torsional_friction, c.min_normal_force = o.min_normal_force;
  c.rect_min = o.rect_min, c.rect_max = o.rect_max;
  c.friction = -1;  // from the surface, below
  return c;
}

Pose yaw_pose(const Vec3& p, double yaw) {
  Pose x;
  x.p = p;
  x.R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  return x;
}

// The point of a shape's axis where it crosses world x (a rail in any direction but across x).
std::string point_at_x(const shape_t& s, double x, Vec3& out) {
  const Pose X = convert::to_pose(s.pose);
  const Vec3 axis = X.R.col(2);
  if (std::fabs(axis.x()) < 1e-6) return "its axis runs across world x: give s or spacing instead of x";
  const double t = (x - X.p.x()) / axis.x();
  if (std::fabs(t) > 0.5 * s.size[2]) return "x = " + std::to_string(x) + " is beyond its ends";
  out = X.p + t * axis;
  return "";
}

// The task's hand candidates: points on the axes of the shapes they name.
std::string task_hands(const Task& task, const std::string& path, const scene_t& scene, std::vector<Contact>& hands) {
  for (const auto& h : task.hands) {
    const shape_t* rail = convert::find_shape(scene, h.along);
    if (!rail) return path + ": no shape '" + h.along + "' in scene '" + scene.name + "'";
    if (rail->type != shape_t::CYLINDER) return path + ": hand candidates on '" + h.along + "': not a cylinder";
    const Pose X = convert::to_pose(rail->pose);
    const double half = 0.5 * rail->size[2];
    const Vec3 a = X.p - half * X.R.col(2), b = X.p + half * X.R.col(2);
    std::vector<Vec3> points;
    for (double x : h.x) {
      Vec3 p;
      if (const std::string err = point_at_x(*rail, x, p); !err.empty())
        return path + ": hand candidate on '" + h.along + "': " + err;
      points.push_back(p);
    }
    for (double s : h.s) {
      if (std::fabs(s) > half)
        return path + ": hand candidate on '" + h.along + "': s = " + std::to_string(s) + " is beyond its ends (+-" +
               std::to_string(half) + ")";
      points.push_back(X.p + s * X.R.col(2));
    }
    if (h.spacing > 0)
      for (const Contact& c : rail_grasps(a, b, h.end_effector, h.spacing, 0.1)) points.push_back(c.pose.p);
    if (points.empty()) return path + ": no hand candidate fits on '" + h.along + "'";
    for (const Vec3& p : points) {
      Contact c;
      c.end_effector = h.end_effector, c.label = "H" + std::to_string(hands.size() + 1);
      c.type = Contact::Type::kBilateral;
      c.pose.p = p;
      c.target = h.along;
      hands.push_back(c);
    }
  }
  return "";
}

// Without candidates from the request or the task: every `spacing` along each graspable
// cylinder of the scene, for the hand on its side of the robot (its heading at the start).
void graspable_hands(const scene_t& scene, const ContactSet& initial, const FootContactOptions& o,
                     std::vector<Contact>& hands) {
  const Vec3 mid = 0.5 * (initial[0].pose.p + initial[1].pose.p);
  const Vec3 left = initial[0].pose.R.col(1);  // the soles' y axis: to the robot's left
  for (const shape_t& s : scene.shapes) {
    if (!s.graspable || s.type != shape_t::CYLINDER) continue;
    const Pose X = convert::to_pose(s.pose);
    const Vec3 half = 0.5 * s.size[2] * X.R.col(2);
    const std::string& hand = (X.p - mid).dot(left) >= 0 ? o.left_hand : o.right_hand;
    for (Contact c :
         rail_grasps(X.p - half, X.p + half, hand, o.grasp_spacing, 0.1, static_cast<int>(hands.size()) + 1)) {
      c.target = s.name;
      hands.push_back(c);
    }
  }
}

// Surfaces under feet give their friction; contacts in the air or hands off any shape are errors.
std::string attach_to_scene(ContactSequence& seq, const CollisionChecker& checker, const scene_t& scene,
                            const FootContactOptions& o) {
  for (auto& set : seq)
    for (auto& c : set) {
      const bool unilateral = c.type == Contact::Type::kUnilateral;
      // the checker's tolerances are the config's (surface_tolerance, grasp_tolerance)
      const auto near = checker.contact_surfaces(c.pose, unilateral);
      if (near.empty())
        return "contact " + c.label + " (" + c.end_effector + " at " + at(c.pose.p) + ") is on no " +
               (unilateral ? "surface" : "shape") + " of scene '" + scene.name + "'";
      if (unilateral && c.friction < 0) {
        double mu = 1e9;
        for (int i : near) mu = std::min(mu, scene.shapes[static_cast<size_t>(i)].friction);
        c.friction = o.friction_margin * mu;
      }
      // a hand holds the graspable shape it is on (the first, else the first shape it is near):
      // the controller closes the gripper on it
      if (!unilateral && c.target.empty()) {
        c.target = scene.shapes[static_cast<size_t>(near.front())].name;
        for (int i : near)
          if (scene.shapes[static_cast<size_t>(i)].graspable) {
            c.target = scene.shapes[static_cast<size_t>(i)].name;
            break;
          }
      }
    }
  return "";
}

}  // namespace

PlanTask make_plan_task(const Model& model, const CollisionChecker& checker, const scene_t& scene,
                        const convert::RobotState& state, const contact_plan_request_t& request,
                        const std::string& task_dir, const FootContactOptions& options) {
  PlanTask out;
  Data data(model);
  out.start = to_com_configuration(model, data, state.config);
  for (const std::string& f : {options.left_frame, options.right_frame})
    if (model.frame_index(f) < 0) return out.error = "the model has no foot frame '" + f + "'", out;

  if (request.mode == contact_plan_request_t::FROM_SEQUENCE) {
    out.sequence = convert::to_sequence(request.sequence);
    if (out.sequence.empty()) return out.error = "FROM_SEQUENCE request with an empty sequence", out;
  } else {
    // the feet where they are: the sole's position and heading, z up
    forward_kinematics(model, data, state.config);
    ContactSet initial;
    for (const bool left : {true, false}) {
      const std::string& frame = left ? options.left_frame : options.right_frame;
      const Pose X = frame_pose(model, data, model.frame(frame));
      initial.push_back(foot(frame, left ? "L1" : "R1", yaw_pose(X.p, yaw_of(X)), options));
    }
    std::vector<Contact> footsteps, hands;
    int count[2] = {1, 1};
    if (request.mode == contact_plan_request_t::FROM_FOOTSTEPS) {
      if (request.num_footsteps == 0) return out.error = "FROM_FOOTSTEPS request without footsteps", out;
      for (const auto& f : request.footsteps) {
        const bool left = f.foot == footstep_t::LEFT;
        footsteps.push_back(foot(left ? options.left_frame : options.right_frame,
                                 (left ? "L" : "R") + std::to_string(++count[left ? 0 : 1]),
                                 convert::to_pose(f.sole_pose), options));
      }
      for (const auto& h : request.hand_candidates) hands.push_back(convert::to_contact(h));
      // Without candidates of its own, the request uses the scene's task file's hands, if any
      // (the affordances the paper placed by hand); its footsteps are the request's.
      const std::string path = task_dir + "/" + scene.name + ".yaml";
      if (hands.empty() && std::filesystem::exists(path)) {
        Task task;
        try {
          task = load_task(path);
        } catch (const TaskError& e) {
          return out.error = std::string("FROM_FOOTSTEPS: ") + e.what(), out;
        }
        if (const std::string err = task_hands(task, path, scene, hands); !err.empty()) return out.error = err, out;
      }
      if (hands.empty()) graspable_hands(scene, initial, options, hands);
    } else {
      Task task;
      const std::string path = task_dir + "/" + scene.name + ".yaml";
      try {
        task = load_task(path);
      } catch (const TaskError& e) {
        return out.error = std::string("FROM_SCENE: ") + e.what(), out;
      }
      if (task.scene != scene.name)
        return out.error = path + ": the task is for scene '" + task.scene + "', the scene is '" + scene.name + "'",
               out;
      if (task.footsteps.empty()) return out.error = path + ": FROM_SCENE needs the task's footsteps", out;
      for (const auto& f : task.footsteps)
        footsteps.push_back(foot(f.left ? options.left_frame : options.right_frame,
                                 (f.left ? "L" : "R") + std::to_string(++count[f.left ? 0 : 1]),
                                 f.has_orientation ? Pose{f.orientation, f.position} : yaw_pose(f.position, f.yaw),
                                 options));
      if (const std::string err = task_hands(task, path, scene, hands); !err.empty()) return out.error = err, out;
    }
    out.sequence = build_contact_sequence(initial, footsteps, hands, options.sequence);
    if (request.mode == contact_plan_request_t::FROM_FOOTSTEPS) end_on_the_feet(out.sequence);
  }
  if (const std::string err = check_sequence(out.sequence); !err.empty())
    return out.error = "invalid sequence: " + err, out;
  if (const std::string err = attach_to_scene(out.sequence, checker, scene, options); !err.empty())
    return out.error = err, out;
  if (const std::string err = convert::check_contacts(model, out.sequence); !err.empty()) return out.error = err, out;
  return out;
}

}  // namespace mc
