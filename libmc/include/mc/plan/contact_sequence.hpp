// Contact sets and sequences (Sec. V intro and V-D): a contact set S_k holds the end effectors
// in contact; consecutive sets of a sequence differ by exactly one attach or detach.
//
// build_contact_sequence() turns a footstep list plus labelled hand-contact candidates (grasp
// points along a handrail) into such a sequence, using a hand where it helps: a hand is on
// the rail during every single-support phase when a candidate is within reach, it goes to the
// most forward candidate within reach of the stances before and after each step, and it moves
// only while both feet are down. On the paper's stairs this gives the
// pattern of Fig. 8: [L1,R1], [L1,R1,H1], [R1,H1], [L2,R1,H1], [L2,H1], [L2,R2,H1], [L2,R2],
// [L2,R2,H2], ...
#pragma once

#include <string>
#include <vector>

#include "mc/contact/contact_model.hpp"

namespace mc {

using ContactSet = std::vector<Contact>;
using ContactSequence = std::vector<ContactSet>;

// "" when every pair of consecutive sets differs by exactly one attach or detach (contacts are
// compared by end effector and label), else which transition breaks it.
std::string check_sequence(const ContactSequence& sequence);

// [L1,R1,H1]: the labels of a set, feet then hands, each sorted: for messages and tests.
std::string describe(const ContactSet& set);

struct SequenceOptions {
  double hand_reach = 0.85;  // [m] horizontal distance from a stance's foot midpoint to a usable candidate
  bool use_hands = true;
};

// initial: the feet in contact at the start (two unilateral contacts). footsteps: the foot
// contacts to make, in order; each replaces the contact of the same end effector. hands:
// candidate hand contacts (bilateral), each with its end effector and label.
ContactSequence build_contact_sequence(const ContactSet& initial, const std::vector<Contact>& footsteps,
                                       const std::vector<Contact>& hands, const SequenceOptions& options = {});

// Appends the feet of the last set alone when a hand still holds on there: a plan from
// footsteps ends so, and the next plan, which starts from the feet where they are, finds no hand
// holding.
void end_on_the_feet(ContactSequence& sequence);

// Hand candidates on a rail's axis from `a` to `b` (any direction and inclination): every
// `spacing` from `end_margin` after `a` to `end_margin` before `b`, bilateral contacts of `hand`
// labelled H<first_label>, H<first_label + 1>, ... Empty when the rail is shorter than twice
// the margin.
std::vector<Contact> rail_grasps(const Vec3& a, const Vec3& b, const std::string& hand, double spacing,
                                 double end_margin, int first_label = 1);

}  // namespace mc
