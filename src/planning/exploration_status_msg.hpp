#pragma once
// ExplorationStatus -> exploration_status_t (EXPLORATION_STATUS). The enums carry the message's numbers.
#include <lcmtypes/exploration_status_t.hpp>

#include "planning/exploration.hpp"

namespace botlab {

inline exploration_status_t exploration_status_to_msg(const ExplorationStatus& s, int32_t team_number = 0) {
  exploration_status_t m;
  m.utime = s.utime;
  m.team_number = team_number;
  m.state = static_cast<int8_t>(s.state);
  m.status = static_cast<int8_t>(s.status);
  m.has_target = s.has_target;
  m.target_x = static_cast<float>(s.target_x);
  m.target_y = static_cast<float>(s.target_y);
  return m;
}

}  // namespace botlab
