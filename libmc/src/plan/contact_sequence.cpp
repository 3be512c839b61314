#include "mc/plan/contact_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mc {
namespace {

bool same(const Contact& a, const Contact& b) {
  return a.end_effector == b.end_effector && a.label == b.label;
}

bool contains(const ContactSet& s, const Contact& c) {
  return std::any_of(s.begin(), s.end(), [&](const Contact& x) { return same(x, c); });
}

ContactSet without(const ContactSet& s, const std::string& end_effector) {
  ContactSet out;
  for (const auto& c : s)
    if (c.end_effector != end_effector) out.push_back(c);
  return out;
}

const Contact* find(const ContactSet& s, const std::string& end_effector) {
  for (const auto& c : s)
    if (c.end_effector == end_effector) return &c;
  return nullptr;
}

double horizontal_distance(const Vec3& a, const Vec3& b) {
  return (a - b).head<2>().norm();
}

}  // namespace

std::string describe(const ContactSet& set) {
  // feet first, then hands, each by label: the paper's notation
  std::vector<std::pair<int, std::string>> items;
  for (const auto& c : set)
    items.emplace_back(c.type == Contact::Type::kBilateral, c.label.empty() ? c.end_effector : c.label);
  std::sort(items.begin(), items.end());
  std::string s = "[";
  for (size_t i = 0; i < items.size(); ++i) s += (i ? "," : "") + items[i].second;
  return s + "]";
}

std::string check_sequence(const ContactSequence& sequence) {
  for (size_t k = 1; k < sequence.size(); ++k) {
    const ContactSet& a = sequence[k - 1];
    const ContactSet& b = sequence[k];
    int added = 0, removed = 0;
    for (const auto& c : b) added += !contains(a, c);
    for (const auto& c : a) removed += !contains(b, c);
    if (added + removed != 1)
      return "sets " + std::to_string(k - 1) + " " + describe(a) + " and " + std::to_string(k) + " " + describe(b) +
             " differ by " + std::to_string(added) + " attach(es) and " + std::to_string(removed) + " detach(es)";
  }
  return "";
}

void end_on_the_feet(ContactSequence& sequence) {
  if (sequence.empty()) return;
  ContactSet feet;
  for (const Contact& c : sequence.back())
    if (c.type == Contact::Type::kUnilateral) feet.push_back(c);
  if (feet.size() < sequence.back().size()) sequence.push_back(feet);
}

ContactSequence build_contact_sequence(const ContactSet& initial, const std::vector<Contact>& footsteps,
                                       const std::vector<Contact>& hands, const SequenceOptions& options) {
  ContactSequence seq{initial};
  auto push = [&](const ContactSet& s) { seq.push_back(s); };
  for (const auto& step : footsteps) {
    const ContactSet& now = seq.back();
    const Contact* moving = find(now, step.end_effector);
    if (!moving)
      throw std::invalid_argument("footstep " + step.label + ": " + step.end_effector + " is not in contact");
    // The stance after this step: the feet that stay, plus the new footstep.
    Vec3 mid = step.pose.p;
    int feet = 1;
    for (const auto& c : now)
      if (c.type == Contact::Type::kUnilateral && c.end_effector != step.end_effector) mid += c.pose.p, ++feet;
    mid /= feet;
    const Contact* held = nullptr;
    for (const auto& c : now)
      if (c.type == Contact::Type::kBilateral) held = &c;
    // The hand goes to the most forward candidate within reach of both the current and the
    // new stance (it may stay where it is).
    const Contact* want = nullptr;
    if (options.use_hands) {
      Vec3 current_mid = Vec3::Zero();
      int n = 0;
      for (const auto& c : now)
        if (c.type == Contact::Type::kUnilateral) current_mid += c.pose.p, ++n;
      current_mid /= std::max(n, 1);
      const Vec3 forward = (step.pose.p - moving->pose.p).normalized();
      double best = -1e300;
      for (const auto& h : hands) {
        if (horizontal_distance(h.pose.p, mid) > options.hand_reach ||
            horizontal_distance(h.pose.p, current_mid) > options.hand_reach)
          continue;
        const double ahead = (h.pose.p - current_mid).dot(forward);
        if (ahead > best) best = ahead, want = &h;
      }
    }
    // Regrasp in double support: release the old hand, then take the new one.
    if (held && (!want || !same(*held, *want))) push(without(seq.back(), held->end_effector));
    if (want && !contains(seq.back(), *want)) {
      ContactSet s = seq.back();
      s.push_back(*want);
      push(s);
    }
    // The step: lift the foot, then place it.
    push(without(seq.back(), step.end_effector));
    ContactSet placed = seq.back();
    placed.push_back(step);
    // keep feet first, then hands, in a stable order
    std::stable_sort(placed.begin(), placed.end(), [](const Contact& a, const Contact& b) {
      return a.type == Contact::Type::kUnilateral && b.type == Contact::Type::kBilateral;
    });
    push(placed);
  }
  return seq;
}

std::vector<Contact> rail_grasps(const Vec3& a, const Vec3& b, const std::string& hand, double spacing,
                                 double end_margin, int first_label) {
  std::vector<Contact> out;
  const double length = (b - a).norm();
  if (spacing <= 0 || length < 2 * end_margin) return out;
  const Vec3 axis = (b - a) / length;
  // the candidates' span, centred between the margins
  const int n = static_cast<int>(std::floor((length - 2 * end_margin) / spacing + 1e-9)) + 1;
  const double first = 0.5 * (length - (n - 1) * spacing);
  for (int k = 0; k < n; ++k) {
    Contact c;
    c.end_effector = hand, c.type = Contact::Type::kBilateral;
    c.label = "H" + std::to_string(first_label + k);
    c.pose.p = a + (first + k * spacing) * axis;
    out.push_back(c);
  }
  return out;
}

}  // namespace mc
