#include "mc/convert/contacts.hpp"

#include "mc/convert/geometry.hpp"

namespace mc::convert {

Contact to_contact(const contact_t& m) {
  Contact c;
  c.end_effector = m.end_effector;
  c.label = m.label;
  c.pose = to_pose(m.frame);
  c.type = m.type == contact_t::BILATERAL ? Contact::Type::kBilateral : Contact::Type::kUnilateral;
  c.friction = m.friction;
  c.torsional_friction = m.torsional_friction;
  c.min_normal_force = m.min_normal_force;
  c.rect_min = Eigen::Vector2d(m.rect_min[0], m.rect_min[1]);
  c.rect_max = Eigen::Vector2d(m.rect_max[0], m.rect_max[1]);
  c.target = m.target;
  return c;
}

contact_t to_msg(const Contact& c) {
  contact_t m{};
  m.end_effector = c.end_effector;
  m.label = c.label;
  m.frame = to_msg(c.pose);
  m.type = c.type == Contact::Type::kBilateral ? contact_t::BILATERAL : contact_t::UNILATERAL;
  m.friction = c.friction;
  m.torsional_friction = c.torsional_friction;
  m.min_normal_force = c.min_normal_force;
  for (int k = 0; k < 2; ++k) m.rect_min[k] = c.rect_min[k], m.rect_max[k] = c.rect_max[k];
  m.target = c.target;
  return m;
}

ContactSequence to_sequence(const contact_sequence_t& m) {
  ContactSequence s;
  for (const auto& set : m.sets) {
    ContactSet out;
    for (const auto& c : set.contacts) out.push_back(to_contact(c));
    s.push_back(out);
  }
  return s;
}

contact_sequence_t to_msg(const ContactSequence& s) {
  contact_sequence_t m{};
  for (const auto& set : s) {
    contact_set_t out{};
    for (const auto& c : set) out.contacts.push_back(to_msg(c));
    out.num_contacts = static_cast<int32_t>(out.contacts.size());
    m.sets.push_back(out);
  }
  m.num_sets = static_cast<int32_t>(m.sets.size());
  return m;
}

std::string check_contacts(const Model& model, const ContactSequence& s) {
  for (size_t k = 0; k < s.size(); ++k)
    for (const auto& c : s[k]) {
      const std::string where = "set " + std::to_string(k) + " contact '" + c.label + "'";
      if (model.frame_index(c.end_effector) < 0)
        return where + ": unknown end effector '" + c.end_effector + "' (no such frame in " + model.name + ")";
      if (c.friction < 0 || c.torsional_friction < 0 || c.min_normal_force < 0)
        return where + ": negative friction or minimum normal force";
      if (c.type == Contact::Type::kUnilateral && (c.rect_min.array() >= c.rect_max.array()).any())
        return where + ": empty contact rectangle (rect_min must be below rect_max)";
    }
  return "";
}

}  // namespace mc::convert
