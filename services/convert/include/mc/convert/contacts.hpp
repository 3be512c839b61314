// contact_t / contact_sequence_t <-> libmc's Contact / ContactSequence.
#pragma once

#include <string>

#include "mc/contact_sequence_t.hpp"
#include "mc/model/model.hpp"
#include "mc/plan/contact_sequence.hpp"

namespace mc::convert {

Contact to_contact(const contact_t& m);
contact_t to_msg(const Contact& c);
ContactSequence to_sequence(const contact_sequence_t& m);
contact_sequence_t to_msg(const ContactSequence& s);

// "" when every end effector of the sequence is a frame of the model, and each contact's
// rectangle and friction make sense; else what is wrong and where.
std::string check_contacts(const Model& model, const ContactSequence& s);

}  // namespace mc::convert
