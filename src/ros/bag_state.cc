#include "ros/bag_state.h"

#include <set>
#include <sstream>
#include <stdexcept>

#include <geometry_msgs/PoseArray.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>

namespace sfrscc::ros_io {

namespace {

constexpr const char* kPosesSuffix = "/fibres/poses";
constexpr const char* kScenarioSuffix = "/scenario";

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The node's namespace: the one prefix of a PoseArray topic named .../fibres/poses.
std::string node_namespace(const rosbag::Bag& bag, const std::string& path) {
  rosbag::View all(bag);
  std::set<std::string> found;
  for (const rosbag::ConnectionInfo* c : all.getConnections())
    if (c->datatype == "geometry_msgs/PoseArray" && ends_with(c->topic, kPosesSuffix))
      found.insert(c->topic.substr(0, c->topic.size() - std::string(kPosesSuffix).size()));
  if (found.empty())
    throw std::runtime_error(path + ": no .../fibres/poses topic (geometry_msgs/PoseArray) of sfrscc_dem_node");
  if (found.size() > 1) {
    std::ostringstream m;
    m << path << ": fibre poses of more than one node:";
    for (const auto& ns : found) m << " " << ns;
    throw std::runtime_error(m.str());
  }
  return *found.begin();
}

}  // namespace

apps::FibreState read_bag_state(const std::string& path, double time_s) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  try {
    const std::string ns = node_namespace(bag, path);
    apps::FibreState st;
    // Latched and published once; the last copy wins should a bag hold several.
    rosbag::View scenario(bag, rosbag::TopicQuery(ns + kScenarioSuffix));
    for (const rosbag::MessageInstance& m : scenario)
      if (const auto s = m.instantiate<std_msgs::String>()) st.scenario_yaml = s->data;
    if (st.scenario_yaml.empty())
      throw std::runtime_error(path + ": no " + ns + kScenarioSuffix +
                               " message (the node's resolved scenario, latched): record it with the fibre topics");
    // The recorder stores messages in arrival order, and the node publishes frames in
    // simulated-time order, so the last one taken is the newest.
    geometry_msgs::PoseArray::ConstPtr chosen;
    rosbag::View poses(bag, rosbag::TopicQuery(ns + kPosesSuffix));
    for (const rosbag::MessageInstance& m : poses) {
      const auto p = m.instantiate<geometry_msgs::PoseArray>();
      if (p && (time_s < 0 || p->header.stamp.toSec() <= time_s)) chosen = p;
    }
    if (!chosen) {
      std::ostringstream m;
      m << path << ": no " << ns << kPosesSuffix << " message";
      if (time_s >= 0) m << " stamped at or before t = " << time_s << " s";
      throw std::runtime_error(m.str());
    }
    std::ostringstream source;
    source << path << ":" << ns << kPosesSuffix;
    st.source = source.str();
    st.time_s = chosen->header.stamp.toSec();
    for (const auto& p : chosen->poses) {
      st.centroid_m.emplace_back(p.position.x, p.position.y, p.position.z);
      st.orientation.emplace_back(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
    }
    bag.close();
    return st;
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace sfrscc::ros_io
