// How far the contact rows built from link bases (contact_rows.cpp) are from Bullet's own rows
// for the same contacts, when SimConfig::check_contact_rows has every row built both ways.
#pragma once

#include <string>

namespace mc {

struct ContactRowCheck {
  long rows = 0;     // rows compared
  double worst = 0;  // largest difference, relative to each quantity's magnitude
  std::string what;  // the quantity it was in
};

}  // namespace mc
