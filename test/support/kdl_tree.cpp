#include "kdl_tree.hpp"

#include <urdf_parser/urdf_parser.h>

#include <stdexcept>

namespace mc::testing {
namespace {

KDL::Frame to_kdl(const urdf::Pose& p) {
  return {KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
          KDL::Vector(p.position.x, p.position.y, p.position.z)};
}

KDL::RigidBodyInertia inertia(const urdf::Link& link) {
  if (!link.inertial) return KDL::RigidBodyInertia();
  const auto& i = *link.inertial;
  const KDL::Frame c = to_kdl(i.origin);
  // inertia about the CoM in the CoM frame, then expressed in the link frame
  const KDL::RotationalInertia I(i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz);
  return c.M * KDL::RigidBodyInertia(i.mass, c.p, KDL::RotationalInertia(0, 0, 0, 0, 0, 0)) +
         KDL::RigidBodyInertia(0, KDL::Vector::Zero(), I).RefPoint(-c.p);
}

void add_children(const urdf::ModelInterface& m, const urdf::Link& link, KDL::Tree& tree) {
  for (const auto& j : link.child_joints) {
    const KDL::Frame origin = to_kdl(j->parent_to_joint_origin_transform);
    const KDL::Vector axis(j->axis.x, j->axis.y, j->axis.z);
    KDL::Joint kj(j->name, KDL::Joint::None);
    if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS)
      kj = KDL::Joint(j->name, origin.p, origin.M * axis, KDL::Joint::RotAxis);
    else if (j->type == urdf::Joint::PRISMATIC)
      kj = KDL::Joint(j->name, origin.p, origin.M * axis, KDL::Joint::TransAxis);
    const auto child = m.getLink(j->child_link_name);
    tree.addSegment(KDL::Segment(child->name, kj, origin, inertia(*child)), link.name);
    add_children(m, *child, tree);
  }
}

}  // namespace

KdlRobot kdl_from_urdf_file(const std::string& path) {
  const urdf::ModelInterfaceSharedPtr m = urdf::parseURDFFile(path);
  if (!m) throw std::runtime_error("cannot parse " + path);
  KdlRobot r{KDL::Tree(m->getRoot()->name), m->getRoot()->name, {}, inertia(*m->getRoot())};
  add_children(*m, *m->getRoot(), r.tree);
  for (const auto& [name, element] : r.tree.getSegments()) {
    const KDL::Joint& j = GetTreeElementSegment(element).getJoint();
    if (j.getType() != KDL::Joint::None) r.q_index[j.getName()] = GetTreeElementQNr(element);
  }
  return r;
}

}  // namespace mc::testing
