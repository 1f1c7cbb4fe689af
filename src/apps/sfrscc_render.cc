// sfrscc_render without ROS: images from an HDF5 cast file, no display needed; --bag is refused
// with "built without ROS" (a build with ROS makes this program from src/ros instead).
#include "apps/render_cli.h"

int main(int argc, char** argv) { return sfrscc::apps::render_main(argc, argv, nullptr); }
