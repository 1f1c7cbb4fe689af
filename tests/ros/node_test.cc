// sfrscc_dem_node end to end: a private `rosmaster --core` on a free loopback port with its own
// ROS_HOME, the node on the quick scenario, and subscribers checking what docs/ros.md §2 promises.
// Every wait is bounded; everything started here is stopped here (by PID).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <geometry_msgs/PoseArray.h>
#include <gtest/gtest.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Image.h>
#include <std_srvs/Trigger.h>

#include "process.h"
#include "sfrscc_dem/CastStatus.h"
#include "sfrscc_dem/OrientationField.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using sfrscc::ros_tests::spawn;
using sfrscc::ros_tests::wait_for;
using sfrscc::ros_tests::wait_until;

int free_port() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  if (bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return -1;
  socklen_t len = sizeof a;
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  close(s);
  return ntohs(a.sin_port);
}

void stop(pid_t& pid, int sig) {
  if (pid <= 0) return;
  kill(pid, sig);
  if (wait_for(pid, 10) < 0) {
    kill(pid, SIGKILL);
    wait_for(pid, 5);
  }
  pid = -1;
}

struct Seen {
  std::mutex m;
  std::map<double, size_t> poses;    // stamp -> fibres in the PoseArray
  std::map<double, uint32_t> status; // stamp -> fibre_count
  std::vector<std::string> phases;
  bool done = false;
  double status_time = -1;
  double trace_error = 0;
  int orientations = 0;
  double clock_min = 1e9, clock_max = -1;
  int images = 0, blank_images = 0, wrong_size = 0;
  size_t max_poses = 0;
};

// One master and one roscpp client per process (roscpp cannot be initialised twice); a fresh
// node per test.
class NodeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = fs::temp_directory_path() / ("sfrscc_ros_test_" + std::to_string(getpid()));
    fs::remove_all(tmp_);
    fs::create_directories(tmp_ / "ros_home");
    port_ = free_port();
    if (port_ <= 0) return;
    const std::string uri = "http://127.0.0.1:" + std::to_string(port_);
    setenv("ROS_MASTER_URI", uri.c_str(), 1);
    setenv("ROS_IP", "127.0.0.1", 1);
    setenv("ROS_HOME", (tmp_ / "ros_home").c_str(), 1);
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    unsetenv("ROS_NAMESPACE");
    unsetenv("ROS_LOG_DIR");
    master_ = spawn({"/usr/bin/python3", "/usr/bin/rosmaster", "--core", "-p", std::to_string(port_)});
    if (master_ <= 0) return;
    int argc = 1;
    char name[] = "ros_node_test";
    char* argv[] = {name, nullptr};
    ros::init(argc, argv, "sfrscc_node_test", ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
    master_up_ = wait_until([] { return ros::master::check(); }, 20);
  }
  static void TearDownTestSuite() {
    if (ros::isStarted()) ros::shutdown();
    stop(master_, SIGTERM);
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
  void SetUp() override {
    ASSERT_GT(master_, 0) << "rosmaster could not be started";
    ASSERT_TRUE(master_up_) << "rosmaster did not answer on port " << port_;
  }
  void TearDown() override { stop(node_, SIGINT); }

  // One thread: ctest -j2 runs another multi-threaded test beside this one, and on a 2-core
  // machine a two-thread node then waits at every barrier for a descheduled thread (the quick
  // cast, about 4 s alone, had 27,040 of its 30,856 steps done after 78 s). The engine's threads
  // are the engine tests' subject, not this suite's.
  pid_t start_node(const fs::path& out, double image_period, const std::string& scenario = SFRSCC_QUICK_SCENARIO,
                   const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{SFRSCC_NODE_EXE, "__name:=sfrscc_dem_node",
                                  "_scenario:=" + scenario, "_output_dir:=" + out.string(),
                                  "_publish_period:=0.01", "_image_period:=" + std::to_string(image_period), "_publish_clock:=true",
                                  "_threads:=1", "_linger:=3.0"};
    args.insert(args.end(), extra.begin(), extra.end());
    return spawn(args);
  }

  static inline fs::path tmp_;
  static inline int port_ = 0;
  static inline pid_t master_ = -1;
  static inline bool master_up_ = false;
  pid_t node_ = -1;
};

TEST_F(NodeTest, PublishesTheCastAndEndsWithDone) {
  Seen seen;
  ros::NodeHandle nh;
  const std::string ns = "/sfrscc_dem_node/";
  auto s_poses = nh.subscribe<geometry_msgs::PoseArray>(ns + "fibres/poses", 100, [&](const geometry_msgs::PoseArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(seen.m);
    seen.poses[m->header.stamp.toSec()] = m->poses.size();
    seen.max_poses = std::max(seen.max_poses, m->poses.size());
    EXPECT_EQ(m->header.frame_id, "formwork");
  });
  auto s_status = nh.subscribe<sfrscc_dem::CastStatus>(ns + "status", 100, [&](const sfrscc_dem::CastStatus::ConstPtr& m) {
    std::lock_guard<std::mutex> l(seen.m);
    seen.status[m->header.stamp.toSec()] = m->fibre_count;
    if (seen.phases.empty() || seen.phases.back() != m->phase) seen.phases.push_back(m->phase);
    seen.status_time = m->sim_time_s;
    if (m->phase == "done") seen.done = true;
  });
  auto s_orient = nh.subscribe<sfrscc_dem::OrientationField>(ns + "orientation", 100, [&](const sfrscc_dem::OrientationField::ConstPtr& m) {
    std::lock_guard<std::mutex> l(seen.m);
    if (m->fibre_count == 0) return;
    ++seen.orientations;
    seen.trace_error = std::max(seen.trace_error, std::abs(m->tensor[0] + m->tensor[4] + m->tensor[8] - 1.0));
    EXPECT_EQ(m->regions.size(), size_t(m->grid[0]) * m->grid[1] * m->grid[2]);
  });
  auto s_clock = nh.subscribe<rosgraph_msgs::Clock>("/clock", 100, [&](const rosgraph_msgs::Clock::ConstPtr& m) {
    std::lock_guard<std::mutex> l(seen.m);
    seen.clock_min = std::min(seen.clock_min, m->clock.toSec());
    seen.clock_max = std::max(seen.clock_max, m->clock.toSec());
  });
  auto s_image = nh.subscribe<sensor_msgs::Image>(ns + "image/top", 10, [&](const sensor_msgs::Image::ConstPtr& m) {
    std::lock_guard<std::mutex> l(seen.m);
    ++seen.images;
    if (m->width != 1024 || m->height != 1024 || m->encoding != "rgba8" || m->step != m->width * 4 ||
        m->data.size() != size_t(m->step) * m->height)
      ++seen.wrong_size;
    bool blank = true;
    for (size_t i = 4; i < m->data.size() && blank; ++i) blank = m->data[i] == m->data[i % 4];
    if (blank) ++seen.blank_images;
  });
  ros::AsyncSpinner spinner(2);
  spinner.start();

  const fs::path out = tmp_ / "out";
  node_ = start_node(out, 0.1);
  ASSERT_GT(node_, 0);

  // Services, once fibres are in the mould.
  ASSERT_TRUE(wait_until([&] { std::lock_guard<std::mutex> l(seen.m); return seen.max_poses > 0 || seen.done; }, 60))
      << "no fibres published";
  for (const char* srv : {"pause", "resume", "snapshot"}) {
    ASSERT_TRUE(ros::service::waitForService(ns + srv, ros::Duration(10))) << srv;
  }
  std_srvs::Trigger t;
  std::string snapshot_h5;
  {
    ASSERT_TRUE(ros::service::call(ns + "pause", t));
    EXPECT_TRUE(t.response.success);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the block and the frame in flight end
    double before;
    {
      std::lock_guard<std::mutex> l(seen.m);
      before = seen.status_time;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    {
      std::lock_guard<std::mutex> l(seen.m);
      if (!seen.done) {
        EXPECT_EQ(seen.status_time, before) << "the cast advanced while paused";
      }
    }
    ASSERT_TRUE(ros::service::call(ns + "snapshot", t));
    EXPECT_TRUE(t.response.success) << t.response.message;
    // The written paths, one per line: the snapshot's cast file, then the three images.
    std::vector<std::string> paths;
    {
      std::istringstream lines(t.response.message);
      for (std::string line; std::getline(lines, line);) paths.push_back(line);
    }
    ASSERT_EQ(paths.size(), 4u) << t.response.message;
    EXPECT_EQ(fs::path(paths[0]).filename(), "cast.h5");
    EXPECT_EQ(fs::path(paths[1]).filename(), "top.png");
    for (const auto& p : paths) {
      EXPECT_TRUE(fs::is_regular_file(p) && fs::file_size(p) > 0) << p;
      EXPECT_EQ(fs::path(p).parent_path(), fs::path(paths[0]).parent_path()) << p;
    }
    snapshot_h5 = paths[0];
    ASSERT_TRUE(ros::service::call(ns + "resume", t));
    EXPECT_TRUE(t.response.success);
  }

  ASSERT_TRUE(wait_until([&] { std::lock_guard<std::mutex> l(seen.m); return seen.done; }, 75)) << "no status \"done\"";
  const int st = wait_for(node_, 15);
  ASSERT_GE(st, 0) << "node still running after done";
  node_ = -1;
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "node exit status " << st;
  spinner.stop();

  std::lock_guard<std::mutex> l(seen.m);
  // Poses and status of the same frame (same stamp) agree on the fibre count.
  int matched = 0, matched_nonzero = 0;
  for (const auto& [stamp, n] : seen.poses) {
    const auto it = seen.status.find(stamp);
    if (it == seen.status.end()) continue;
    EXPECT_EQ(n, it->second) << "at t = " << stamp;
    ++matched;
    if (n > 0) ++matched_nonzero;
  }
  EXPECT_GT(matched, 3);
  EXPECT_GT(matched_nonzero, 0);
  EXPECT_GT(seen.orientations, 0);
  EXPECT_LT(seen.trace_error, 1e-9);
  EXPECT_GT(seen.clock_max, seen.clock_min);
  EXPECT_GT(seen.images, 0);
  EXPECT_EQ(seen.wrong_size, 0);
  EXPECT_EQ(seen.blank_images, 0);
  EXPECT_EQ(seen.phases.back(), "done");
  EXPECT_TRUE(fs::exists(out / "cast.h5"));
  bool snapshot_dir = false;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename().string().rfind("snapshot_t", 0) == 0 && fs::exists(e.path() / "top.png")) snapshot_dir = true;
  EXPECT_TRUE(snapshot_dir) << "snapshot images not written into " << out;
  // The snapshot's cast file is a cast file: HDF5 with one snapshot and a restart state.
  {
    std::ifstream h5(snapshot_h5, std::ios::binary);
    char magic[8] = {};
    h5.read(magic, 8);
    EXPECT_EQ(std::string(magic, 8), std::string("\x89HDF\r\n\x1a\n", 8)) << snapshot_h5;
  }
  std::string phases;
  for (const auto& p : seen.phases) phases += p + " ";
  std::cout << "phases: " << phases << "| frames " << seen.status.size() << ", images " << seen.images << ", clock "
            << seen.clock_min << " .. " << seen.clock_max << " s\n";
}

TEST_F(NodeTest, SigintStopsTheCastAndPublishesDone) {
  std::atomic<bool> done{false};
  std::atomic<int> frames{0};
  ros::NodeHandle nh;
  auto s_status = nh.subscribe<sfrscc_dem::CastStatus>("/sfrscc_dem_node/status", 100,
                                                        [&](const sfrscc_dem::CastStatus::ConstPtr& m) {
                                                          ++frames;
                                                          if (m->phase == "done") done = true;
                                                        });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const fs::path out = tmp_ / "out_sigint";
  node_ = start_node(out, 0, SFRSCC_QUICK_SCENARIO);  // 0.8 s of cast: long enough to interrupt
  ASSERT_GT(node_, 0);
  ASSERT_TRUE(wait_until([&] { return frames >= 3 || done; }, 60));
  EXPECT_FALSE(done) << "the quick cast ended before it could be interrupted";
  kill(node_, SIGINT);
  EXPECT_TRUE(wait_until([&] { return done.load(); }, 20)) << "no status \"done\" after SIGINT";
  const int st = wait_for(node_, 15);
  ASSERT_GE(st, 0);
  node_ = -1;
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << "node exit status " << st;
  EXPECT_TRUE(fs::exists(out / "cast.h5"));
  spinner.stop();
}

// What rviz draws: the formwork frame on /tf_static, the mould's 12 edges, and marker arrays
// whose fibre line lists hold at most ~max_marker_points points each (10 here, so that the quick
// scenario's 20 straight fibres, 2 points each, need 4 markers) and together every fibre of the
// frame, and whose element sphere lists together hold every element of the frame (the status
// of the same frame has the same stamp).
TEST_F(NodeTest, MarkersAreSplitAndCoverEveryFibreAndElement) {
  ros::NodeHandle nh;
  const std::string ns = "/sfrscc_dem_node/";
  std::mutex m;
  bool tf_seen = false, formwork_seen = false;
  size_t formwork_points = 0;
  struct Drawn {
    size_t fibre_markers = 0, fibre_points = 0, max_points = 0, element_points = 0;
    bool colours_match = true;
  };
  std::map<double, Drawn> drawn;                               // stamp -> what the markers hold
  std::map<double, std::pair<uint32_t, uint32_t>> bodies;      // stamp -> fibres, elements
  auto s_tf = nh.subscribe<tf2_msgs::TFMessage>("/tf_static", 1, [&](const tf2_msgs::TFMessage::ConstPtr& t) {
    std::lock_guard<std::mutex> l(m);
    for (const auto& ts : t->transforms)
      if (ts.child_frame_id == "formwork" && ts.header.frame_id == "world" && ts.transform.rotation.w == 1) tf_seen = true;
  });
  auto s_formwork = nh.subscribe<visualization_msgs::Marker>(ns + "formwork", 1, [&](const visualization_msgs::Marker::ConstPtr& mk) {
    std::lock_guard<std::mutex> l(m);
    formwork_seen = mk->header.frame_id == "formwork" && mk->type == visualization_msgs::Marker::LINE_LIST;
    formwork_points = mk->points.size();
  });
  auto s_status = nh.subscribe<sfrscc_dem::CastStatus>(ns + "status", 100, [&](const sfrscc_dem::CastStatus::ConstPtr& st) {
    std::lock_guard<std::mutex> l(m);
    bodies[st->header.stamp.toSec()] = {st->fibre_count, st->element_count};
  });
  auto s_markers = nh.subscribe<visualization_msgs::MarkerArray>(ns + "markers", 100, [&](const visualization_msgs::MarkerArray::ConstPtr& ma) {
    std::lock_guard<std::mutex> l(m);
    Drawn d;
    double stamp = -1;
    for (const auto& mk : ma->markers) {
      if (mk.action != visualization_msgs::Marker::ADD) continue;
      stamp = mk.header.stamp.toSec();
      if (mk.ns == "fibres") {
        ++d.fibre_markers;
        d.fibre_points += mk.points.size();
        d.max_points = std::max(d.max_points, mk.points.size());
        d.colours_match = d.colours_match && mk.colors.size() == mk.points.size();
      } else if (mk.ns == "elements") {
        d.element_points += mk.points.size();
      }
    }
    if (stamp >= 0) drawn[stamp] = d;
  });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  node_ = start_node(tmp_ / "out_markers", 0, SFRSCC_QUICK_SCENARIO, {"_max_marker_points:=10"});
  ASSERT_GT(node_, 0);
  auto full_frames = [&] {
    int n = 0;
    for (const auto& [stamp, b] : bodies)
      if (b.first == 20 && drawn.count(stamp)) ++n;
    return n;
  };
  ASSERT_TRUE(wait_until([&] { std::lock_guard<std::mutex> l(m); return full_frames() >= 3; }, 90))
      << "no marker arrays of frames with all 20 fibres";
  spinner.stop();  // no callback runs any more (one waiting for m would block stop() below the lock)
  std::lock_guard<std::mutex> l(m);
  EXPECT_TRUE(tf_seen) << "no world -> formwork on /tf_static";
  EXPECT_TRUE(formwork_seen);
  EXPECT_EQ(formwork_points, 24u) << "12 edges, 2 points each";
  int matched = 0;
  size_t max_points = 0, most_markers = 0;
  for (const auto& [stamp, d] : drawn) {
    const auto b = bodies.find(stamp);
    if (b == bodies.end()) continue;
    ++matched;
    EXPECT_EQ(d.fibre_points, 2u * b->second.first) << "t = " << stamp;  // straight fibres: one segment each
    EXPECT_EQ(d.element_points, size_t(b->second.second)) << "t = " << stamp;
    EXPECT_EQ(d.fibre_markers, (2u * b->second.first + 9) / 10) << "t = " << stamp;
    EXPECT_TRUE(d.colours_match) << "t = " << stamp;
    max_points = std::max(max_points, d.max_points);
    most_markers = std::max(most_markers, d.fibre_markers);
  }
  EXPECT_LE(max_points, 10u);
  EXPECT_EQ(most_markers, 4u);
  std::cout << matched << " frames matched; at most " << most_markers << " fibre markers, " << max_points
            << " points per marker\n";
}

}  // namespace
