#include "mc/model/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "mc/model/mesh_file.hpp"

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

namespace mc {
namespace {

// A link lighter than this without collision geometry is a sensor or a frame, not a body part.
constexpr double kMassWithoutShapeReported = 0.05;  // [kg]

std::string fmt_mass(double kg) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g kg", kg);
  return buf;
}

// urdfdom reports through console_bridge: collect its errors to put them into ours.
class CollectErrors : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

urdf::ModelInterfaceSharedPtr parse(const std::string& xml, std::string& errors) {
  static std::mutex mutex;  // console_bridge's handler is global
  std::lock_guard<std::mutex> lock(mutex);
  CollectErrors collect;
  console_bridge::useOutputHandler(&collect);
  urdf::ModelInterfaceSharedPtr m = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  errors = collect.messages;
  return m;
}

Pose to_pose(const urdf::Pose& p) {
  Pose out;
  out.R = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  out.p = Vec3(p.position.x, p.position.y, p.position.z);
  return out;
}

// Checks the XML and the tree structure before urdfdom, whose messages do not always name
// the culprit: invalid XML, several roots, loops (a link that is the child of two joints).
void check_tree(const std::string& xml, const std::string& origin) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    throw ModelError(origin + ": invalid XML at line " + std::to_string(doc.ErrorRow()) + ": " + doc.ErrorDesc());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw ModelError(origin + ": no <robot> element: not a URDF");
  std::set<std::string> links;
  std::map<std::string, std::string> parent_joint;  // child link -> joint
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link"))
    if (const char* name = l->Attribute("name")) links.insert(name);
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* link = child ? child->Attribute("link") : nullptr;
    if (!name || !link) continue;  // urdfdom reports these
    if (parent_joint.count(link))
      throw ModelError(origin + ": link '" + link + "' is the child of two joints ('" + parent_joint[link] + "' and '" +
                       name + "'): the kinematic graph has a loop");
    parent_joint[link] = name;
  }
  std::string roots;
  int num_roots = 0;
  for (const auto& l : links)
    if (!parent_joint.count(l)) roots += (num_roots++ ? ", '" : "'") + l + "'";
  if (num_roots > 1)
    throw ModelError(origin + ": the URDF has several root links (" + roots + "): links must form one tree");
  if (num_roots == 0 && !links.empty())
    throw ModelError(origin + ": every link is the child of a joint: the kinematic graph has a loop");
}

void check_inertial(const urdf::Link& link, const std::string& origin) {
  const auto& in = *link.inertial;
  const std::string where = origin + ": link '" + link.name + "': ";
  if (!(in.mass > 0)) throw ModelError(where + "mass must be positive, got " + std::to_string(in.mass));
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) throw ModelError(where + "inertia is not finite");
  const Vec3 ev = Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(ev.minCoeff() > 0))
    throw ModelError(where + "inertia is not positive definite (eigenvalues " + std::to_string(ev[0]) + ", " +
                     std::to_string(ev[1]) + ", " + std::to_string(ev[2]) + ")");
  const double tol = 1e-12 * ev.sum();
  if (ev[0] + ev[1] < ev[2] - tol)
    throw ModelError(where + "inertia violates the triangle inequality (principal moments " + std::to_string(ev[0]) +
                     " + " + std::to_string(ev[1]) + " < " + std::to_string(ev[2]) + ")");
}

// Adds `in` (given in the body frame) to `acc` (parallel axis theorem).
void merge_inertia(BodyInertia& acc, const BodyInertia& in) {
  const double m = acc.mass + in.mass;
  if (m <= 0) return;
  const Vec3 com = (acc.mass * acc.com + in.mass * in.com) / m;
  auto shifted = [&](const BodyInertia& b) {
    const Vec3 d = b.com - com;
    return Mat3(b.inertia + b.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
  };
  acc.inertia = shifted(acc) + shifted(in);
  acc.com = com;
  acc.mass = m;
}

int axis_kind(const Vec3& a) {
  for (int k = 0; k < 3; ++k)
    if (a == Vec3::Unit(k)) return k;
  return 3;
}

Model build(const urdf::ModelInterface& urdf, const std::string& origin, const std::string& urdf_dir) {
  Model model;
  model.name = urdf.getName();
  const urdf::LinkConstSharedPtr root = urdf.getRoot();
  if (!root) throw ModelError(origin + ": the URDF has no root link");

  for (const auto& [name, link] : urdf.links_)
    if (link->inertial) check_inertial(*link, origin);

  // Depth-first from the root. A link behind a fixed joint joins its parent's body.
  struct Item {
    urdf::LinkConstSharedPtr link;
    int body;
    Pose in_body;  // link frame in the body frame
  };
  std::vector<Item> stack{{root, 0, Pose::identity()}};
  std::string without_shape;  // links with mass and no collision geometry
  Body base;
  base.link = root->name;
  model.bodies.push_back(base);
  while (!stack.empty()) {
    Item it = stack.back();
    stack.pop_back();
    const urdf::Link& link = *it.link;
    model.frames.push_back({link.name, it.body, it.in_body});
    if (link.inertial) {
      BodyInertia in;
      in.mass = link.inertial->mass;
      const Pose c = it.in_body * to_pose(link.inertial->origin);
      const auto& i = *link.inertial;
      Mat3 I;
      I << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
      in.com = c.p;
      in.inertia = c.R * I * c.R.transpose();
      merge_inertia(model.bodies[it.body].inertia, in);
    }
    const size_t shapes_before = model.collisions.size();
    for (const auto& col : link.collision_array) {
      if (!col || !col->geometry) continue;
      CollisionShape s;
      s.link = link.name;
      s.body = it.body;
      s.placement = it.in_body * to_pose(col->origin);
      const auto& g = *col->geometry;
      if (g.type == urdf::Geometry::BOX) {
        const auto& b = static_cast<const urdf::Box&>(g);
        s.type = CollisionShape::Type::kBox, s.size = Vec3(b.dim.x, b.dim.y, b.dim.z);
      } else if (g.type == urdf::Geometry::CYLINDER) {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        s.type = CollisionShape::Type::kCylinder, s.size = Vec3(c.radius, c.radius, c.length);
      } else if (g.type == urdf::Geometry::SPHERE) {
        const auto& sp = static_cast<const urdf::Sphere&>(g);
        s.type = CollisionShape::Type::kSphere, s.size = Vec3::Constant(sp.radius);
      } else if (g.type == urdf::Geometry::MESH) {
        const auto& mesh = static_cast<const urdf::Mesh&>(g);
        const std::string where = origin + ": link '" + link.name + "': ";
        try {
          s.mesh = resolve_mesh_uri(mesh.filename, urdf_dir);
          const auto vertices = read_mesh_vertices(s.mesh, Vec3(mesh.scale.x, mesh.scale.y, mesh.scale.z));
          auto hull = std::make_shared<const ConvexHull>(convex_hull(vertices));
          s.type = CollisionShape::Type::kConvex, s.size = hull->box_max - hull->box_min, s.hull = std::move(hull);
        } catch (const DegenerateHull& e) {
          model.warnings.push_back("link '" + link.name + "': collision mesh " + s.mesh + " is left out: " + e.what());
          continue;
        } catch (const ModelError& e) {
          throw ModelError(where + "collision " + e.what());
        }
      } else {
        model.warnings.push_back("link '" + link.name +
                                 "': a collision geometry of unknown type is left out: planner, controller checks "
                                 "and simulator do not see that part of the link");
        continue;
      }
      model.collisions.push_back(s);
    }
    if (link.inertial && link.inertial->mass > kMassWithoutShapeReported && model.collisions.size() == shapes_before)
      without_shape += (without_shape.empty() ? "" : ", ") + link.name + " (" + fmt_mass(link.inertial->mass) + ")";
    // Push children in reverse so that they are visited in urdfdom's order.
    for (auto c = link.child_joints.rbegin(); c != link.child_joints.rend(); ++c) {
      const urdf::Joint& j = **c;
      const urdf::LinkConstSharedPtr child = urdf.getLink(j.child_link_name);
      const Pose joint_in_body = it.in_body * to_pose(j.parent_to_joint_origin_transform);
      const std::string where = origin + ": joint '" + j.name + "': ";
      if (j.type == urdf::Joint::FIXED) {
        stack.push_back({child, it.body, joint_in_body});
        continue;
      }
      if (j.type == urdf::Joint::FLOATING || j.type == urdf::Joint::PLANAR)
        throw ModelError(where + "type '" + (j.type == urdf::Joint::FLOATING ? "floating" : "planar") +
                         "' is not supported (fixed, revolute, continuous, prismatic)");
      if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS && j.type != urdf::Joint::PRISMATIC)
        throw ModelError(where + "unknown joint type");
      Body b;
      b.link = child->name;
      b.parent = it.body;
      b.placement = joint_in_body;
      const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
      if (!(axis.norm() > 1e-9)) throw ModelError(where + "the joint axis is zero");
      b.axis = axis.normalized();
      b.axis_kind = axis_kind(b.axis);
      Joint joint;
      joint.name = j.name;
      joint.type = j.type == urdf::Joint::REVOLUTE     ? JointType::kRevolute
                   : j.type == urdf::Joint::CONTINUOUS ? JointType::kContinuous
                                                       : JointType::kPrismatic;
      joint.body = static_cast<int>(model.bodies.size());
      joint.has_position_limits = joint.type != JointType::kContinuous;
      if (j.limits) {
        joint.lower = j.limits->lower, joint.upper = j.limits->upper;
        joint.velocity_limit = j.limits->velocity, joint.effort_limit = j.limits->effort;
        if (joint.has_position_limits && !(joint.lower <= joint.upper))
          throw ModelError(where + "lower limit " + std::to_string(joint.lower) + " is above the upper limit " +
                           std::to_string(joint.upper));
      } else if (joint.has_position_limits) {
        throw ModelError(where + "a " + std::string(joint.type == JointType::kPrismatic ? "prismatic" : "revolute") +
                         " joint needs <limit lower upper effort velocity>");
      }
      if (j.dynamics) joint.damping = j.dynamics->damping, joint.friction = j.dynamics->friction;
      model.bodies.push_back(b);
      model.joints.push_back(joint);
      stack.push_back({child, joint.body, Pose::identity()});
    }
  }
  if (!without_shape.empty())
    model.notes.push_back("links with mass and no collision geometry: " + without_shape +
                          ": planner, controller checks and simulator let them pass through everything (a joint "
                          "housing inside its neighbours' shapes is harmless; a limb needs a <collision>)");
  for (const auto& b : model.bodies) model.subtree_mass.push_back(b.inertia.mass);
  for (int b = model.num_bodies() - 1; b > 0; --b) model.subtree_mass[model.bodies[b].parent] += model.subtree_mass[b];
  model.total_mass = model.subtree_mass[0];
  if (!(model.total_mass > 0)) throw ModelError(origin + ": the robot has no mass (no link has an <inertial>)");
  return model;
}

}  // namespace

Model load_urdf_string(const std::string& xml, const std::string& origin, const std::string& urdf_dir) {
  check_tree(xml, origin);
  std::string errors;
  const urdf::ModelInterfaceSharedPtr urdf = parse(xml, errors);
  if (!urdf) throw ModelError(origin + ": invalid URDF" + (errors.empty() ? "" : ": " + errors));
  return build(*urdf, origin, urdf_dir);
}

std::string with_absolute_mesh_uris(const std::string& xml, const std::string& urdf_dir, const std::string& origin) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  TiXmlElement* robot = doc.FirstChildElement("robot");
  if (doc.Error() || !robot) return xml;  // load_urdf_string names what is wrong
  bool changed = false;
  for (TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link"))
    for (TiXmlElement* c = l->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
      TiXmlElement* g = c->FirstChildElement("geometry");
      TiXmlElement* mesh = g ? g->FirstChildElement("mesh") : nullptr;
      const char* uri = mesh ? mesh->Attribute("filename") : nullptr;
      if (!uri) continue;
      const char* name = l->Attribute("name");
      try {
        const std::string path = std::filesystem::absolute(resolve_mesh_uri(uri, urdf_dir)).lexically_normal().string();
        mesh->SetAttribute("filename", "file://" + path);
        changed = true;
      } catch (const ModelError& e) {
        throw ModelError(origin + ": link '" + (name ? name : "?") + "': collision " + e.what());
      }
    }
  if (!changed) return xml;
  TiXmlPrinter printer;
  printer.SetIndent("  ");
  doc.Accept(&printer);
  return printer.CStr();
}

Model load_urdf_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open the URDF file");
  std::stringstream text;
  text << in.rdbuf();
  return load_urdf_string(text.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace mc
