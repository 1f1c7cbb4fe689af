// Reading the state of a cast back from a rosbag recorded from sfrscc_dem_node (no ROS types in
// this header: sfrscc_render passes read_bag_state to apps::render_main as its bag reader).
//
// What a bag must hold: NS/fibres/poses (geometry_msgs/PoseArray, every fibre's centroid and
// orientation, float64 like the cast file) and NS/scenario (std_msgs/String, latched: the
// resolved scenario, the same text as /scenario of the cast file, which gives the mould, region
// grid, fibre shape, image size, experimental values and title). NS is found from the bag: the
// one prefix of a .../fibres/poses topic.
#pragma once

#include <string>

#include "apps/render_cli.h"

namespace sfrscc::ros_io {

// The last NS/fibres/poses message of the bag, or the last one stamped at or before time_s when
// time_s >= 0 (stamps are simulated time when the node ran with ~publish_clock, as cast.sh runs
// it). Throws std::runtime_error naming the bag (unreadable or unindexed bag, missing topics).
apps::FibreState read_bag_state(const std::string& bag_path, double time_s);

}  // namespace sfrscc::ros_io
