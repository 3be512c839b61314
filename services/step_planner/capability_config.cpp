#include "capability_config.hpp"

#include "mc/runtime/config.hpp"

namespace mc {

namespace {

constexpr double kPi = 3.14159265358979323846;

rt::ConfigSchema schema() {
  rt::ConfigSchema s;
  s.add("stance_sole", std::string(), "stance sole frame of the URDF");
  s.add("swing_sole", std::string(), "swing sole frame (the map holds this foot's steps)");
  s.add("singular_joints", std::vector<std::string>{}, "joints whose zero is singular (knees)");
  s.add("max_restarts", int64_t{1}, "restarts of the stance IK from a standing start", 0.0, 100.0);
  s.add("sole.friction", 0.7, "Coulomb friction of a sole", 0.0, 10.0);
  s.add("sole.torsional_friction", 0.02, "[m] torsional friction", 0.0, 1.0);
  s.add("sole.min_normal_force", 10.0, "[N]", 0.0, 1e4);
  s.add("single_support_torque_scale", 1.0,
        "share of each joint's torque limit a stance on one sole may use (contact_planner's)", 0.01, 1.0);
  s.add("sole.rect_min", std::vector<double>{}, "[m] CoP rectangle corner (x, y) in the sole frame", -1.0, 1.0);
  s.add("sole.rect_max", std::vector<double>{}, "[m] the other corner", -1.0, 1.0);
  s.add("grid.resolution", 0.025, "[m] in x, y and z", 0.001, 1.0);
  s.add("grid.x", std::vector<double>{}, "[m] min and max of the swing sole's x", -3.0, 3.0);
  s.add("grid.y", std::vector<double>{}, "[m]", -3.0, 3.0);
  s.add("grid.z", std::vector<double>{}, "[m]", -3.0, 3.0);
  s.add("grid.headings", int64_t{18}, "yaw orientations", 1.0, 360.0);
  s.add("grid.heading_span_deg", 150.0, "[deg] centred on straight ahead", 0.0, 359.0);
  return s;
}

}  // namespace

CapabilityConfig load_capability_config(const std::string& file) {
  const rt::Config c = rt::load_config(schema(), file);
  auto pair = [&](const std::string& key) {
    const std::vector<double>& v = c.get<std::vector<double>>(key);
    if (v.size() != 2) throw rt::ConfigError(file + ": " + key + " needs 2 numbers, not " + std::to_string(v.size()));
    return v;
  };
  CapabilityConfig out;
  out.source = file;
  CapabilityOptions& o = out.options;
  o.stance_sole = c.get<std::string>("stance_sole");
  o.swing_sole = c.get<std::string>("swing_sole");
  if (o.stance_sole.empty() || o.swing_sole.empty())
    throw rt::ConfigError(file + ": stance_sole and swing_sole name the URDF's sole frames");
  o.stance.singular_joints = c.get<std::vector<std::string>>("singular_joints");
  o.stance.max_restarts = static_cast<int>(c.get<int64_t>("max_restarts"));
  o.sole_contact.friction = c.get<double>("sole.friction");
  o.sole_contact.torsional_friction = c.get<double>("sole.torsional_friction");
  o.sole_contact.min_normal_force = c.get<double>("sole.min_normal_force");
  o.stance.force.single_contact_torque_scale = c.get<double>("single_support_torque_scale");
  const auto lo = pair("sole.rect_min"), hi = pair("sole.rect_max");
  if (!(lo[0] < hi[0] && lo[1] < hi[1])) throw rt::ConfigError(file + ": sole.rect_min must be below sole.rect_max");
  o.sole_contact.rect_min = {lo[0], lo[1]};
  o.sole_contact.rect_max = {hi[0], hi[1]};
  CapabilityGrid& g = out.grid;
  g.resolution = c.get<double>("grid.resolution");
  const auto x = pair("grid.x"), y = pair("grid.y"), z = pair("grid.z");
  g.x_min = x[0], g.x_max = x[1], g.y_min = y[0], g.y_max = y[1], g.z_min = z[0], g.z_max = z[1];
  g.headings = static_cast<int>(c.get<int64_t>("grid.headings"));
  g.heading_span = c.get<double>("grid.heading_span_deg") * kPi / 180;
  if (const std::string err = g.check(); !err.empty()) throw rt::ConfigError(file + ": grid: " + err);
  return out;
}

}  // namespace mc
