#pragma once
// One assembled revolution as botlab's lidar_t: thetas clockwise in radians (the RPLIDAR's own angle
// sense), ranges in metres with 0 for no return, each beam's time, utime = the first beam's time (the
// start of the revolution: what slam_main's scan import assumes by default, --scan-start-offset 0).
#include <lcmtypes/lidar_t.hpp>

#include "robot/rplidar_protocol.hpp"

namespace botlab::rplidar {

lidar_t revolution_to_msg(const Revolution& rev);

}  // namespace botlab::rplidar
