// sfrscc_render with ROS: images from an HDF5 cast file or (--bag) from a rosbag recorded from
// sfrscc_dem_node; no display, no master needed. The pipeline is apps::render_main's; only the
// bag reader is ROS.
#include "apps/render_cli.h"
#include "ros/bag_state.h"

int main(int argc, char** argv) { return sfrscc::apps::render_main(argc, argv, sfrscc::ros_io::read_bag_state); }
