// sfrscc_dem_node: runs one cast (sim::run_cast in the main thread) and publishes it live.
//
// The simulation never waits for ROS: at every ~publish_period of simulated time the main thread
// copies the state into a single-slot mailbox (the latest frame wins, an unread frame is
// replaced, so memory stays bounded whatever the subscribers do). A publisher thread takes the
// frame, runs the orientation analysis, fills and publishes the messages and renders the images
// with its own render::Renderer (created and used in that one thread only).
//
// Frame "formwork": z up, origin at the bottom corner (x, y, z) = 0 of the mould, broadcast as a
// static transform (latched /tf_static) from ~world_frame, identity: rviz and tf2 resolve it.
// Private parameters: ~scenario (path), ~output_dir, ~publish_period (sim s, 0.01),
// ~image_period (sim s, 0 = no images), ~image_size (px, default the scenario's),
// ~threads (0 = the scenario's), ~seed (overrides the scenario's), ~publish_clock (false),
// ~linger (wall s to stay up after the final "done", 1.0), ~world_frame ("world"),
// ~wait_for_subscribers (wall s, 0: before the first step, wait at most this long until every
// subscriber the master already lists for the node's topics is connected, and let the
// publisher take the first frame before the cast goes on, so that a recorder started first
// holds the cast from its first frame; cast.sh --record sets it),
// ~max_marker_points (kMaxMarkerPoints: points per fibre line list at most).
// Topics (private): fibres/poses, fibres/states, orientation, status, concrete, markers,
// formwork (visualization_msgs/Marker, latched: the mould's edges), image/{top,side,fibres},
// scenario (std_msgs/String, latched: the resolved scenario YAML), and /clock with ~publish_clock.
// ~markers holds the namespaces "fibres" (line lists coloured by |p|, split so that no marker has
// more than ~max_marker_points points, default kMaxMarkerPoints), "elements" (sphere lists, one per 1 mm class of outer
// diameter) and "orientation" (one ellipsoid per region).
// Pour commands (docs/ros.md §2a): ~inlet/command (sfrscc_dem/InletCommand) changes the inlet's
// rate, position or valve; the main thread applies what has arrived at every step block, no
// longer than one pour check of the cast (Cast::pour_every_steps: the inlet is read there and
// nowhere else), through Cast::command_inlet, and publishes each command as applied, stamped with
// the sim time from which it holds, on ~inlet/applied. ~inlet_commands (a CSV schedule or a bag
// holding .../inlet/applied) gives the whole record before the first step: commands held in
// the record at their sim times replay a cast exactly, whatever the wall clock does.
// Services (std_srvs/Trigger): ~pause, ~resume, ~snapshot. ~snapshot writes, at the next step
// block, OUTPUT_DIR/snapshot_t<sim s>/cast.h5 (a cast file of that moment: scenario, metadata,
// the snapshot, the inlet commands and the restart state, so `sfrscc_cast --restart` continues
// from it) and, once fibres are in the mould, top.png, side.png and fibres.png beside it; the
// response message lists the written paths, one per line, the cast file first.
#include <omp.h>

#include <atomic>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <csignal>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <mutex>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Dense>
#include <geometry_msgs/PoseArray.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include "analysis/report.h"
#include "sim/cast.h"
#include "io/cast_file.h"
#include "io/scenario.h"
#include "render/renderer.h"
#include "render/views.h"
#include "sfrscc_dem/CastStatus.h"
#include "sfrscc_dem/FibreStates.h"
#include "sfrscc_dem/InletCommand.h"
#include "sfrscc_dem/OrientationField.h"

namespace {

using namespace sfrscc;

// Points per line-list marker at most. rviz draws line markers as Ogre billboard chains of at
// most 16,384 elements; markers above that count (and at exact multiples of it) have crashed
// rviz, and 8,192 points has been reported as a limit for line strips on some versions. 8,000 stays
// below both, and is even (a LINE_LIST takes points in pairs). C3's 1,946 hooked fibres (7 segments,
// 14 points each, about 27,000 points) then go into 4 markers.
constexpr size_t kMaxMarkerPoints = 8000;
// Element spheres are grouped by outer diameter in classes of this width (a SPHERE_LIST has one
// size): each drawn sphere is within half a class (0.5 mm) of the element's diameter.
constexpr double kElementClass_m = 1e-3;
// Publisher queue of the small per-publish topics (status, /clock): at the quick cast's rate of
// about 40 publishes per wall second, 1,000 hold 25 s of them, a few hundred kB.
constexpr uint32_t kSmallMessageQueue = 1000;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// Everything one publication needs, copied out of the simulation.
struct Frame {
  sim::CastProgress progress;
  bool final = false;
  bool want_image = false;
  double real_time_factor = 0, eta_s = -1;
  analysis::FibreSet fibres;
  std::vector<Eigen::Quaterniond> fibre_orientation;
  std::vector<Eigen::Vector3f> element_position_m;
  std::vector<float> element_radius_m;
};

// A snapshot the main thread has written to its cast file, for the publisher to add the images.
struct SnapshotJob {
  uint64_t ticket = 0;
  std::filesystem::path dir, h5;
  std::shared_ptr<Frame> frame;
};

// Single slot, latest wins, for frames. Snapshot requests are tickets: a service thread asks
// (request_snapshot), the main thread takes the request at its next step block and writes the
// cast file (take_snapshot_request, add_job), the publisher thread writes the images and answers
// (served).
class Mailbox {
 public:
  void put(std::shared_ptr<Frame> f) {
    {
      std::lock_guard<std::mutex> l(m_);
      if (slot_ && slot_->want_image) f->want_image = true;  // an image still due is not lost
      slot_ = std::move(f);
    }
    cv_.notify_all();
  }
  void close() {
    {
      std::lock_guard<std::mutex> l(m_);
      closed_ = true;
      if (requested_ > taken_) {  // asked for but never written: the cast has ended
        served_ = std::max(served_, requested_);
        taken_ = requested_;
        last_ok_ = false;
        last_message_ = "the cast has ended";
      }
    }
    cv_.notify_all();
  }
  // Publisher thread: blocks until a frame, a snapshot job or close. False when closed and
  // nothing is left.
  bool take(std::shared_ptr<Frame>& f, std::vector<SnapshotJob>& jobs) {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return slot_ || closed_ || !jobs_.empty(); });
    f = std::move(slot_);
    slot_.reset();
    jobs.swap(jobs_);
    jobs_.clear();
    cv_.notify_all();  // wait_taken
    return f || !jobs.empty() || !closed_;
  }
  // Main thread: waits (bounded) until the publisher thread has taken the frame in the slot,
  // so that a later put cannot replace it.
  void wait_taken(double timeout_s) {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait_for(l, std::chrono::duration<double>(timeout_s), [&] { return !slot_ || closed_; });
  }
  // Service thread: waits (bounded) for the snapshot to be written.
  bool request_snapshot(std::string& message, double timeout_s) {
    std::unique_lock<std::mutex> l(m_);
    if (closed_) {
      message = "the cast has ended";
      return false;
    }
    const uint64_t ticket = ++requested_;
    if (!cv_.wait_for(l, std::chrono::duration<double>(timeout_s), [&] { return served_ >= ticket; })) {
      message = "timed out";
      return false;
    }
    message = last_message_;
    return last_ok_;
  }
  // Main thread: the newest ticket asked for and not yet taken (one write serves all of them), or 0.
  uint64_t take_snapshot_request() {
    std::lock_guard<std::mutex> l(m_);
    if (requested_ <= taken_) return 0;
    taken_ = requested_;
    return taken_;
  }
  void add_job(SnapshotJob job) {
    {
      std::lock_guard<std::mutex> l(m_);
      jobs_.push_back(std::move(job));
    }
    cv_.notify_all();
  }
  void served(uint64_t ticket, bool ok, const std::string& message) {
    {
      std::lock_guard<std::mutex> l(m_);
      served_ = std::max(served_, ticket);
      last_ok_ = ok;
      last_message_ = message;
    }
    cv_.notify_all();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::shared_ptr<Frame> slot_;
  std::vector<SnapshotJob> jobs_;
  bool closed_ = false;
  uint64_t requested_ = 0, taken_ = 0, served_ = 0;
  bool last_ok_ = false;
  std::string last_message_;
};

const char* phase_string(const Frame& f) { return f.final ? "done" : sim::phase_name(f.progress.phase); }

class Publisher {
 public:
  Publisher(ros::NodeHandle& pn, const sim::Cast& cast, const std::string& out_dir, int image_size, bool publish_clock,
            bool use_sim_stamps, const std::string& world_frame, size_t max_marker_points, Mailbox& box,
            std::mutex& render_mutex)
      : options_(cast.analysis_options()),
        title_(cast.scenario().name),
        out_dir_(out_dir),
        image_size_(image_size),
        publish_clock_(publish_clock),
        sim_stamps_(use_sim_stamps),
        box_(box),
        render_mutex_(render_mutex),
        max_marker_points_(max_marker_points) {
    if (cast.scenario().output.experimental) {
      const auto& e = *cast.scenario().output.experimental;
      experimental_ = Eigen::Vector3d(e.eta_x, e.eta_y, e.eta_z);
    }
    poses_ = pn.advertise<geometry_msgs::PoseArray>("fibres/poses", 2);
    states_ = pn.advertise<sfrscc_dem::FibreStates>("fibres/states", 2);
    orientation_ = pn.advertise<sfrscc_dem::OrientationField>("orientation", 2, true);
    // Small messages, one per publish: a queue that holds minutes of them, so that a subscriber
    // (rosbag record) that gets no CPU for a while loses none (roscpp drops the oldest of a full
    // queue; with 10, a recorder starved for a quarter of a second missed the cast's start).
    status_ = pn.advertise<sfrscc_dem::CastStatus>("status", kSmallMessageQueue, true);
    concrete_ = pn.advertise<sensor_msgs::PointCloud2>("concrete", 2);
    markers_ = pn.advertise<visualization_msgs::MarkerArray>("markers", 2);
    img_top_ = pn.advertise<sensor_msgs::Image>("image/top", 2, true);
    img_side_ = pn.advertise<sensor_msgs::Image>("image/side", 2, true);
    img_fibres_ = pn.advertise<sensor_msgs::Image>("image/fibres", 2, true);
    if (publish_clock_) clock_ = pn.advertise<rosgraph_msgs::Clock>("/clock", kSmallMessageQueue);
    const ros::Time t0 = sim_stamps_ ? ros::Time(cast.progress().time_s) : ros::Time::now();
    // The formwork frame, as tf2_ros's static broadcaster would send it (latched /tf_static).
    tf_static_ = pn.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped ts;
    ts.header.stamp = t0;
    ts.header.frame_id = world_frame;
    ts.child_frame_id = "formwork";
    ts.transform.rotation.w = 1;
    tf.transforms.push_back(ts);
    tf_static_.publish(tf);
    formwork_ = pn.advertise<visualization_msgs::Marker>("formwork", 1, true);
    formwork_.publish(formwork_marker(options_, t0));
  }

  // True once every topic has at least as many connected subscribers as `expected` names.
  bool connected(const std::map<std::string, int>& expected) const {
    for (const ros::Publisher* p : {&poses_, &states_, &orientation_, &status_, &concrete_, &markers_, &img_top_, &img_side_,
                                    &img_fibres_, &clock_, &tf_static_, &formwork_}) {
      if (!*p) continue;
      const auto it = expected.find(p->getTopic());
      if (it != expected.end() && int(p->getNumSubscribers()) < it->second) return false;
    }
    return true;
  }

  void run() {
    std::shared_ptr<Frame> f;
    std::vector<SnapshotJob> jobs;
    while (box_.take(f, jobs)) {
      try {
        if (f) publish(*f);
      } catch (const std::exception& e) {
        ROS_ERROR("sfrscc_dem_node: publishing failed: %s", e.what());
      }
      for (const SnapshotJob& j : jobs) {
        try {
          snapshot_images(j);
        } catch (const std::exception& e) {
          box_.served(j.ticket, false, j.h5.string() + " written; images failed: " + e.what());
        }
      }
    }
    renderer_.reset();  // destroyed in the thread that made it
  }

 private:
  render::Renderer& renderer() {
    if (!renderer_) renderer_ = std::make_unique<render::Renderer>(image_size_, image_size_);
    return *renderer_;
  }

  // The images of a snapshot whose cast file the main thread has written; answers the request.
  void snapshot_images(const SnapshotJob& j) {
    std::string paths = j.h5.string();
    const Frame& f = *j.frame;
    if (f.fibres.size() == 0) {
      box_.served(j.ticket, true, paths);  // no fibres in the mould yet: nothing to draw
      return;
    }
    std::lock_guard<std::mutex> l(render_mutex_);
    const render::ViewPaths v =
        render::write_views(renderer(), j.dir, f.fibres, options_.box, options_.field.grid, experimental_, title_);
    for (const auto& p : {v.top, v.side, v.fibres}) paths += "\n" + p.string();
    box_.served(j.ticket, true, paths);
  }

  // The mould's 12 edges (a cylinder: its floor and rim circles, four generatrices), and each
  // bar as four lines along its surface.
  static visualization_msgs::Marker formwork_marker(const analysis::AnalysisOptions& o, const ros::Time& stamp) {
    const analysis::Box& b = o.box;
    visualization_msgs::Marker m;
    m.header.stamp = stamp;
    m.header.frame_id = "formwork";
    m.ns = "formwork";
    m.id = 0;
    m.type = visualization_msgs::Marker::LINE_LIST;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1;
    m.scale.x = 1e-3;
    m.color.r = m.color.g = m.color.b = 0.35f;
    m.color.a = 1;
    auto point = [](const Eigen::Vector3d& x) {
      geometry_msgs::Point p;
      p.x = x.x();
      p.y = x.y();
      p.z = x.z();
      return p;
    };
    auto line = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& c) {
      m.points.push_back(point(a));
      m.points.push_back(point(c));
    };
    if (b.cylindrical) {
      const Eigen::Vector3d c = b.centre_m();
      const double r = b.cylinder_radius_m();
      auto at = [&](int k, double z) {
        const double phi = 2.0 * M_PI * k / 64;
        return Eigen::Vector3d(c.x() + r * std::cos(phi), c.y() + r * std::sin(phi), z);
      };
      for (const double z : {b.min_m.z(), b.max_m.z()})
        for (int k = 0; k < 64; ++k) line(at(k, z), at(k + 1, z));
      for (int k = 0; k < 64; k += 16) line(at(k, b.min_m.z()), at(k, b.max_m.z()));
    } else {
      auto corner = [&](int i) {
        return Eigen::Vector3d((i & 1) ? b.max_m.x() : b.min_m.x(), (i & 2) ? b.max_m.y() : b.min_m.y(),
                               (i & 4) ? b.max_m.z() : b.min_m.z());
      };
      for (int i = 0; i < 8; ++i)
        for (int bit : {1, 2, 4})
          if (!(i & bit)) line(corner(i), corner(i | bit));  // each edge once: from the corner with the bit clear
    }
    for (const analysis::BarGeometry& bar : o.bars) {
      const Eigen::Vector3d u = (bar.end_m - bar.start_m).normalized();
      const Eigen::Vector3d e1 = u.cross(std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).normalized();
      const Eigen::Vector3d e2 = u.cross(e1);
      for (const Eigen::Vector3d& offset : {e1, e2, Eigen::Vector3d(-e1), Eigen::Vector3d(-e2)})
        line(bar.start_m + bar.radius_m * offset, bar.end_m + bar.radius_m * offset);
    }
    return m;
  }

  void publish(const Frame& f) {
    const ros::Time stamp = sim_stamps_ ? ros::Time(f.progress.time_s) : ros::Time::now();
    std_msgs::Header h;
    h.stamp = stamp;
    h.frame_id = "formwork";
    if (publish_clock_) {
      rosgraph_msgs::Clock c;
      c.clock = ros::Time(f.progress.time_s);
      clock_.publish(c);
    }
    const size_t nf = f.fibres.size();
    std::optional<analysis::OrientationReport> report;
    std::vector<int32_t> region(nf, -1);
    if (nf > 0) {
      report = analysis::analyse_orientation(f.fibres, options_);
      for (size_t i = 0; i < nf; ++i)
        region[i] = options_.field.grid.index(analysis::region_cell(options_.box, options_.field.grid, f.fibres.centroid_m[i]));
    }
    // Poses and states.
    geometry_msgs::PoseArray pa;
    pa.header = h;
    sfrscc_dem::FibreStates st;
    st.header = h;
    for (size_t i = 0; i < nf; ++i) {
      geometry_msgs::Pose p;
      p.position.x = f.fibres.centroid_m[i].x();
      p.position.y = f.fibres.centroid_m[i].y();
      p.position.z = f.fibres.centroid_m[i].z();
      // As the engine holds it (unit, renormalised every step) and as the cast file stores it:
      // a bag then renders the same pixels as the cast file (sfrscc_render --bag).
      const Eigen::Quaterniond& q = f.fibre_orientation[i];
      p.orientation.w = q.w();
      p.orientation.x = q.x();
      p.orientation.y = q.y();
      p.orientation.z = q.z();
      pa.poses.push_back(p);
      st.id.push_back(uint32_t(i));
      st.centroid.push_back(p.position);
      geometry_msgs::Vector3 d;
      d.x = f.fibres.direction[i].x();
      d.y = f.fibres.direction[i].y();
      d.z = f.fibres.direction[i].z();
      st.direction.push_back(d);
      st.region.push_back(region[i]);
    }
    poses_.publish(pa);
    states_.publish(st);
    // Orientation.
    sfrscc_dem::OrientationField o;
    if (report) {
      const analysis::OrientationSummary s = analysis::summarise(*report);
      o.header = h;
      o.fibre_count = uint32_t(s.fibre_count);
      for (int k = 0; k < 9; ++k) o.tensor[k] = s.tensor[k];
      for (int k = 0; k < 3; ++k) {
        o.eta_direct[k] = s.eta_direct[k];
        o.alpha_inductive[k] = s.alpha_inductive[k];
        o.eta_inductive[k] = s.eta_inductive[k];
        o.grid[k] = uint32_t(s.grid[k]);
      }
      const size_t R = s.region_fibre_count.size();
      for (size_t r = 0; r < R; ++r) {
        sfrscc_dem::RegionOrientation ro;
        ro.min_corner.x = s.region_bounds_m[6 * r + 0];
        ro.min_corner.y = s.region_bounds_m[6 * r + 1];
        ro.min_corner.z = s.region_bounds_m[6 * r + 2];
        ro.max_corner.x = s.region_bounds_m[6 * r + 3];
        ro.max_corner.y = s.region_bounds_m[6 * r + 4];
        ro.max_corner.z = s.region_bounds_m[6 * r + 5];
        ro.fibre_count = s.region_fibre_count[r];
        for (int k = 0; k < 9; ++k) {
          ro.tensor[k] = s.region_tensor[9 * r + k];
          ro.eigenvectors[k] = s.region_eigenvectors[9 * r + k];
        }
        for (int k = 0; k < 3; ++k) {
          ro.eigenvalues[k] = s.region_eigenvalues[3 * r + k];
          ro.eta[k] = s.region_eta[3 * r + k];
        }
        o.regions.push_back(ro);
      }
      orientation_.publish(o);
    }
    if (markers_.getNumSubscribers() > 0) publish_markers(h, f, o);
    // Concrete: x, y, z, radius (float32).
    if (concrete_.getNumSubscribers() > 0) publish_cloud(h, f);
    // Status.
    sfrscc_dem::CastStatus cs;
    cs.header = h;
    cs.sim_time_s = f.progress.time_s;
    cs.step = f.progress.step;
    cs.phase = phase_string(f);
    cs.poured_fraction = f.progress.poured_fraction;
    cs.kinetic_energy_J = f.progress.kinetic_energy_J;
    cs.max_speed_m_per_s = f.progress.max_speed_m_per_s;
    cs.contact_count = uint32_t(f.progress.contacts);
    cs.real_time_factor = f.real_time_factor;
    cs.eta_s = f.final ? 0.0 : f.eta_s;
    cs.element_count = uint32_t(f.progress.elements);
    cs.fibre_count = uint32_t(f.progress.fibres);
    // Images before the status, so "done" comes after the last image.
    if (f.want_image && report) {
      std::lock_guard<std::mutex> l(render_mutex_);
      render::Renderer& r = renderer();
      img_top_.publish(to_msg(h, r.render_top(report->field, experimental_, title_)));
      img_side_.publish(to_msg(h, r.render_side(report->field, experimental_, title_)));
      img_fibres_.publish(to_msg(h, r.render_fibres(f.fibres, options_.box, title_)));
    }
    status_.publish(cs);
  }

  static sensor_msgs::Image to_msg(const std_msgs::Header& h, const render::Image& im) {
    sensor_msgs::Image m;
    m.header = h;
    m.width = uint32_t(im.width);
    m.height = uint32_t(im.height);
    m.encoding = "rgba8";
    m.is_bigendian = 0;
    m.step = uint32_t(im.width) * 4;
    m.data = im.rgba;  // first row at the top, as sensor_msgs/Image wants
    return m;
  }

  void publish_cloud(const std_msgs::Header& h, const Frame& f) {
    sensor_msgs::PointCloud2 c;
    c.header = h;
    c.height = 1;
    c.width = uint32_t(f.element_radius_m.size());
    const char* names[4] = {"x", "y", "z", "radius"};
    for (uint32_t k = 0; k < 4; ++k) {
      sensor_msgs::PointField pf;
      pf.name = names[k];
      pf.offset = 4 * k;
      pf.datatype = sensor_msgs::PointField::FLOAT32;
      pf.count = 1;
      c.fields.push_back(pf);
    }
    c.is_bigendian = false;
    c.point_step = 16;
    c.row_step = c.point_step * c.width;
    c.is_dense = true;
    c.data.resize(c.row_step);
    for (size_t i = 0; i < f.element_radius_m.size(); ++i) {
      const float v[4] = {f.element_position_m[i].x(), f.element_position_m[i].y(), f.element_position_m[i].z(),
                          f.element_radius_m[i]};
      std::memcpy(&c.data[16 * i], v, sizeof v);
    }
    concrete_.publish(c);
  }

  void publish_markers(const std_msgs::Header& h, const Frame& f, const sfrscc_dem::OrientationField& o) {
    visualization_msgs::MarkerArray ma;
    // Fibres: whole polylines into line lists of at most max_marker_points_ points each (a
    // fibre longer than that still gets a marker of its own).
    auto new_lines = [&](int id) {
      visualization_msgs::Marker lines;
      lines.header = h;
      lines.ns = "fibres";
      lines.id = id;
      lines.type = visualization_msgs::Marker::LINE_LIST;
      lines.action = visualization_msgs::Marker::ADD;
      lines.pose.orientation.w = 1;
      lines.scale.x = 0.75e-3;
      lines.color.a = 1;
      return lines;
    };
    std::vector<visualization_msgs::Marker> chunks;
    for (size_t i = 0; i < f.fibres.size(); ++i) {
      const std::vector<Eigen::Vector3d> pl = analysis::fibre_polyline(f.fibres, i);
      const size_t n = 2 * (pl.size() - 1);
      if (chunks.empty() || (!chunks.back().points.empty() && chunks.back().points.size() + n > max_marker_points_))
        chunks.push_back(new_lines(int(chunks.size())));
      visualization_msgs::Marker& lines = chunks.back();
      const Eigen::Vector3d c = f.fibres.direction[i].cwiseAbs();
      std_msgs::ColorRGBA col;
      col.r = float(c.x());
      col.g = float(c.y());
      col.b = float(c.z());
      col.a = 1;
      for (size_t k = 1; k < pl.size(); ++k)
        for (const auto* q : {&pl[k - 1], &pl[k]}) {
          geometry_msgs::Point p;
          p.x = q->x();
          p.y = q->y();
          p.z = q->z();
          lines.points.push_back(p);
          lines.colors.push_back(col);
        }
    }
    for (auto& c : chunks) ma.markers.push_back(std::move(c));
    for (int id = int(chunks.size()); id < fibre_markers_; ++id) {  // fewer chunks than last time
      visualization_msgs::Marker d = new_lines(id);
      d.action = visualization_msgs::Marker::DELETE;
      ma.markers.push_back(d);
    }
    fibre_markers_ = int(chunks.size());
    // Elements: one sphere list per class of outer diameter.
    std::map<int, visualization_msgs::Marker> classes;
    for (size_t i = 0; i < f.element_radius_m.size(); ++i) {
      const int k = int(std::floor(2 * f.element_radius_m[i] / kElementClass_m));
      auto [it, fresh] = classes.try_emplace(k);
      visualization_msgs::Marker& m = it->second;
      if (fresh) {
        m.header = h;
        m.ns = "elements";
        m.id = k;
        m.type = visualization_msgs::Marker::SPHERE_LIST;
        m.action = visualization_msgs::Marker::ADD;
        m.pose.orientation.w = 1;
        m.scale.x = m.scale.y = m.scale.z = (k + 0.5) * kElementClass_m;
        m.color.r = 0.62f;
        m.color.g = 0.60f;
        m.color.b = 0.56f;
        m.color.a = 0.35f;
      }
      geometry_msgs::Point p;
      p.x = f.element_position_m[i].x();
      p.y = f.element_position_m[i].y();
      p.z = f.element_position_m[i].z();
      m.points.push_back(p);
    }
    std::set<int> ids;
    for (auto& [k, m] : classes) {
      ids.insert(k);
      ma.markers.push_back(std::move(m));
    }
    for (int k : element_classes_)
      if (!ids.count(k)) {
        visualization_msgs::Marker d;
        d.header = h;
        d.ns = "elements";
        d.id = k;
        d.action = visualization_msgs::Marker::DELETE;
        d.pose.orientation.w = 1;
        ma.markers.push_back(d);
      }
    element_classes_ = std::move(ids);
    for (size_t r = 0; r < o.regions.size(); ++r) {
      const auto& ro = o.regions[r];
      visualization_msgs::Marker m;
      m.header = h;
      m.ns = "orientation";
      m.id = int(r);
      m.type = visualization_msgs::Marker::SPHERE;
      m.pose.position.x = 0.5 * (ro.min_corner.x + ro.max_corner.x);
      m.pose.position.y = 0.5 * (ro.min_corner.y + ro.max_corner.y);
      m.pose.position.z = 0.5 * (ro.min_corner.z + ro.max_corner.z);
      const double side = std::min({ro.max_corner.x - ro.min_corner.x, ro.max_corner.y - ro.min_corner.y,
                                    ro.max_corner.z - ro.min_corner.z});
      const double lmax = ro.eigenvalues[0];
      if (ro.fibre_count == 0 || !(lmax > 0)) {
        m.action = visualization_msgs::Marker::DELETE;
        m.pose.orientation.w = 1;
        ma.markers.push_back(m);
        continue;
      }
      m.action = visualization_msgs::Marker::ADD;
      Eigen::Matrix3d V;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) V(i, k) = ro.eigenvectors[3 * i + k];
      if (V.determinant() < 0) V.col(2) = -V.col(2);
      const Eigen::Quaterniond q(V);
      m.pose.orientation.w = q.w();
      m.pose.orientation.x = q.x();
      m.pose.orientation.y = q.y();
      m.pose.orientation.z = q.z();
      const double d = 2 * render::kEllipseSemiMajorFraction * side / lmax;  // diameter per eigenvalue
      m.scale.x = std::max(1e-4, d * ro.eigenvalues[0]);
      m.scale.y = std::max(1e-4, d * ro.eigenvalues[1]);
      m.scale.z = std::max(1e-4, d * ro.eigenvalues[2]);
      m.color.r = 0.9f;
      m.color.g = 0.1f;
      m.color.b = 0.1f;
      m.color.a = 0.5f;
      ma.markers.push_back(m);
    }
    markers_.publish(ma);
  }

  analysis::AnalysisOptions options_;
  std::string title_, out_dir_;
  int image_size_;
  bool publish_clock_, sim_stamps_;
  std::optional<Eigen::Vector3d> experimental_;
  Mailbox& box_;
  std::mutex& render_mutex_;
  std::unique_ptr<render::Renderer> renderer_;
  size_t max_marker_points_ = kMaxMarkerPoints;
  int fibre_markers_ = 0;         // fibre line lists in the last marker array
  std::set<int> element_classes_;  // element sphere lists in the last marker array
  ros::Publisher poses_, states_, orientation_, status_, concrete_, markers_, img_top_, img_side_, img_fibres_, clock_,
      tf_static_, formwork_;
};

std::shared_ptr<Frame> copy_state(const sim::Cast& cast);

sim::InletCommand from_message(const sfrscc_dem::InletCommand& m) {
  sim::InletCommand c;
  // < 0, "now": Cast::command_inlet applies a time already past at the current time. NaN stays
  // NaN and is refused there.
  c.time_s = m.time_s < 0 ? 0.0 : m.time_s;
  if (m.set_flow_rate) c.flow_rate_m3_per_s = m.flow_rate_m3_per_s;
  if (m.set_centre) c.centre_m = Eigen::Vector2d(m.x_m, m.y_m);
  if (m.set_velocity) c.velocity_m_per_s = Eigen::Vector2d(m.vx_m_per_s, m.vy_m_per_s);
  if (m.set_pouring) c.pouring = m.pouring;
  return c;
}

sfrscc_dem::InletCommand to_message(const sim::InletCommand& c) {
  sfrscc_dem::InletCommand m;
  m.header.stamp = ros::Time(c.time_s);
  m.header.frame_id = "formwork";
  m.time_s = c.time_s;
  m.set_flow_rate = c.flow_rate_m3_per_s.has_value();
  m.flow_rate_m3_per_s = c.flow_rate_m3_per_s.value_or(0.0);
  m.set_centre = c.centre_m.has_value();
  if (c.centre_m) {
    m.x_m = c.centre_m->x();
    m.y_m = c.centre_m->y();
  }
  m.set_velocity = c.velocity_m_per_s.has_value();
  if (c.velocity_m_per_s) {
    m.vx_m_per_s = c.velocity_m_per_s->x();
    m.vy_m_per_s = c.velocity_m_per_s->y();
  }
  m.set_pouring = c.pouring.has_value();
  m.pouring = c.pouring.value_or(false);
  return m;
}

// ~inlet_commands: the record of a pour to replay. A .csv file is a pour schedule
// (sim::read_command_csv); a bag gives the commands a cast applied (its one .../inlet/applied
// topic), each at the sim time it was applied; a bag of commands as sent (.../inlet/command)
// only when each carries its time (time_s >= 0), since "now" has no time to replay.
std::vector<sim::InletCommand> read_command_record(const std::string& path) {
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0) return sim::read_command_csv(path);
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::invalid_argument("~inlet_commands = " + path + ": not a CSV schedule (.csv) nor a bag: " + e.what());
  }
  std::string applied, sent;
  {
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      if (c->datatype != "sfrscc_dem/InletCommand") continue;
      const std::string& t = c->topic;
      auto ends = [&](const std::string& tail) { return t.size() >= tail.size() && t.compare(t.size() - tail.size(), tail.size(), tail) == 0; };
      if (!ends("/inlet/applied") && !ends("/inlet/command")) continue;
      std::string& slot = ends("/inlet/applied") ? applied : sent;
      if (!slot.empty() && slot != t)
        throw std::invalid_argument("~inlet_commands = " + path + ": two topics of inlet commands (" + slot + ", " + t +
                                    "): replay one cast's");
      slot = t;
    }
  }
  const std::string topic = applied.empty() ? sent : applied;
  if (topic.empty())
    throw std::invalid_argument("~inlet_commands = " + path + ": the bag holds no .../inlet/applied or .../inlet/command topic");
  std::vector<sim::InletCommand> out;
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  for (const rosbag::MessageInstance& mi : view) {
    const auto m = mi.instantiate<sfrscc_dem::InletCommand>();
    if (!m) continue;
    if (!(m->time_s >= 0))
      throw std::invalid_argument("~inlet_commands = " + path + ": a command on " + topic + " has time_s = " +
                                  std::to_string(m->time_s) + " (\"now\"): only commands with their sim time replay");
    out.push_back(from_message(*m));
  }
  return out;
}

// Commands from ~inlet/command, taken by the main thread between step blocks.
class CommandQueue {
 public:
  void push(const sfrscc_dem::InletCommand& m) {
    std::lock_guard<std::mutex> l(m_);
    q_.push_back(m);
  }
  std::vector<sfrscc_dem::InletCommand> take() {
    std::lock_guard<std::mutex> l(m_);
    std::vector<sfrscc_dem::InletCommand> out;
    out.swap(q_);
    return out;
  }

 private:
  std::mutex m_;
  std::vector<sfrscc_dem::InletCommand> q_;
};

// Subscribers per topic as the master lists them now (other nodes only), for ~wait_for_subscribers.
std::map<std::string, int> subscribers_on_master() {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  std::map<std::string, int> count;
  if (!ros::master::execute("getSystemState", args, result, payload, false) || payload.size() < 2) return count;
  XmlRpc::XmlRpcValue& subs = payload[1];
  for (int i = 0; i < subs.size(); ++i) {
    int n = 0;
    for (int k = 0; k < subs[i][1].size(); ++k)
      if (std::string(subs[i][1][k]) != ros::this_node::getName()) ++n;
    count[std::string(subs[i][0])] = n;
  }
  return count;
}

// Main thread, between step blocks: the cast file of this moment (the world is not stepping),
// then the images by the publisher thread, which answers the request.
void write_snapshot(const sim::Cast& c, const std::string& out_dir, uint64_t ticket, Mailbox& box) {
  namespace fs = std::filesystem;
  std::ostringstream name;
  name << "snapshot_t" << std::fixed << std::setprecision(4) << c.progress().time_s;
  fs::path dir = fs::path(out_dir) / name.str();
  for (int k = 2; fs::exists(dir); ++k) dir = fs::path(out_dir) / (name.str() + "_" + std::to_string(k));
  try {
    fs::create_directories(dir);
    const fs::path h5 = dir / "cast.h5";
    io::CastFileWriter w(h5.string(), c.scenario_yaml(), c.metadata());
    w.append_snapshot(c.snapshot());
    w.write_inlet_commands(sim::live_command_table(c.inlet()), sim::kInletCommandColumns);
    w.write_restart(c.restart_state());
    w.close();
    box.add_job(SnapshotJob{ticket, dir, h5, copy_state(c)});
  } catch (const std::exception& e) {
    box.served(ticket, false, std::string("snapshot failed: ") + e.what());
  }
}

std::shared_ptr<Frame> copy_state(const sim::Cast& cast) {
  auto f = std::make_shared<Frame>();
  f->progress = cast.progress();
  f->fibres = cast.fibre_set();
  const auto& F = cast.world().fibres();
  f->fibre_orientation.assign(F.orientation.begin(), F.orientation.begin() + std::ptrdiff_t(f->fibres.size()));
  const auto& E = cast.world().elements();
  const size_t ne = E.position_m.size();
  f->element_position_m.resize(ne);
  f->element_radius_m.resize(ne);
  for (size_t i = 0; i < ne; ++i) {
    f->element_position_m[i] = E.position_m[i].cast<float>();
    f->element_radius_m[i] = float(E.outer_radius_m[i]);
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "sfrscc_dem_node", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  ros::NodeHandle pn("~");
  std::string scenario_path, out_dir;
  double publish_period = 0.01, image_period = 0, linger = 1.0, wait_for_subscribers_s = 0;
  int threads = 0, seed = -1, image_size = 0;
  bool publish_clock = false;
  std::string world_frame;
  pn.param<std::string>("scenario", scenario_path, "");
  pn.param<std::string>("world_frame", world_frame, "world");
  pn.param<std::string>("output_dir", out_dir, "sfrscc_output");
  pn.param("publish_period", publish_period, 0.01);
  pn.param("image_period", image_period, 0.0);
  pn.param("image_size", image_size, 0);
  pn.param("threads", threads, 0);
  pn.param("seed", seed, -1);
  pn.param("publish_clock", publish_clock, false);
  pn.param("linger", linger, 1.0);
  pn.param("wait_for_subscribers", wait_for_subscribers_s, 0.0);
  bool force = false;  // replace an existing cast file in ~output_dir (refused without it)
  pn.param("force", force, false);
  std::string inlet_commands_path;  // a record of commands to replay (CSV schedule or bag)
  pn.param<std::string>("inlet_commands", inlet_commands_path, "");
  int max_marker_points = int(kMaxMarkerPoints);
  pn.param("max_marker_points", max_marker_points, int(kMaxMarkerPoints));
  if (scenario_path.empty()) {
    ROS_FATAL("sfrscc_dem_node: set ~scenario to a scenario YAML file");
    return 2;
  }
  if (max_marker_points < 2 || max_marker_points % 2 != 0) {
    ROS_FATAL("sfrscc_dem_node: ~max_marker_points must be an even integer >= 2 (a line list takes points in pairs), got %d",
              max_marker_points);
    return 2;
  }
  if (!(publish_period > 0)) {
    ROS_FATAL("sfrscc_dem_node: ~publish_period must be > 0 (sim s), got %g", publish_period);
    return 2;
  }
  int rc = 0;
  try {
    io::Scenario scenario = io::load_scenario(scenario_path);
    if (seed >= 0) scenario.seed = decltype(scenario.seed)(seed);
    if (threads <= 0) threads = scenario.threads;
    if (threads > 0) omp_set_num_threads(threads);
    if (image_size <= 0) image_size = scenario.output.image_size_px;
    const std::string yaml = io::to_yaml(scenario);
    sim::Cast cast(scenario, yaml);
    ROS_INFO("sfrscc_dem_node: scenario %s, %zu elements, %d fibres, dt %g s, %d threads, output %s",
             scenario.name.c_str(), cast.element_set().size(), cast.fibre_count_total(), cast.time_step_s(),
             omp_get_max_threads(), out_dir.c_str());

    // The resolved scenario, latched: what a bag needs besides the fibre poses to render and
    // analyse a state (mould, grid, fibre shape, experimental values), as /scenario of the cast file.
    ros::Publisher scenario_pub = pn.advertise<std_msgs::String>("scenario", 1, true);
    std_msgs::String scenario_msg;
    scenario_msg.data = yaml;
    scenario_pub.publish(scenario_msg);

    // Pour commands: the record to replay first (each at its own sim time), then live ones.
    ros::Publisher applied_pub = pn.advertise<sfrscc_dem::InletCommand>("inlet/applied", 1000, false);
    CommandQueue commands;
    ros::Subscriber command_sub = pn.subscribe<sfrscc_dem::InletCommand>(
        "inlet/command", 1000, [&](const sfrscc_dem::InletCommand::ConstPtr& m) { commands.push(*m); });
    std::vector<sim::InletCommand> replayed;
    if (!inlet_commands_path.empty()) {
      replayed = read_command_record(inlet_commands_path);
      for (size_t k = 0; k < replayed.size(); ++k) {
        try {
          cast.command_inlet(replayed[k]);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument("~inlet_commands = " + inlet_commands_path + ", command " + std::to_string(k + 1) +
                                      ": " + e.what());
        }
      }
      ROS_INFO("sfrscc_dem_node: %zu inlet commands from %s", replayed.size(), inlet_commands_path.c_str());
    }
    auto apply_commands = [&](sim::Cast& c) {
      for (const sfrscc_dem::InletCommand& m : commands.take()) {
        try {
          c.command_inlet(from_message(m));
          applied_pub.publish(to_message(c.inlet().commands().back()));
        } catch (const std::invalid_argument& e) {
          ROS_ERROR("sfrscc_dem_node: ~inlet/command refused: %s", e.what());
        }
      }
    };

    Mailbox box;
    std::mutex render_mutex;
    Publisher publisher(pn, cast, out_dir, image_size, publish_clock, publish_clock, world_frame, size_t(max_marker_points), box,
                        render_mutex);
    std::atomic<bool> paused{false};
    ros::ServiceServer pause_srv = pn.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        "pause", [&](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          paused = true;
          res.success = true;
          res.message = "paused";
          return true;
        });
    ros::ServiceServer resume_srv = pn.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        "resume", [&](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          paused = false;
          res.success = true;
          res.message = "resumed";
          return true;
        });
    ros::ServiceServer snapshot_srv = pn.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        "snapshot", [&](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          res.success = box.request_snapshot(res.message, 60.0);
          return true;
        });
    ros::AsyncSpinner spinner(2);
    spinner.start();
    if (wait_for_subscribers_s > 0) {
      const std::map<std::string, int> expected = subscribers_on_master();
      const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_for_subscribers_s);
      // ~inlet/applied is the main thread's publisher: a recorder of it must be connected too,
      // or the commands applied in the first steps miss the bag.
      const auto applied_it = expected.find(applied_pub.getTopic());
      const auto all_connected = [&] {
        return publisher.connected(expected) &&
               (applied_it == expected.end() || int(applied_pub.getNumSubscribers()) >= applied_it->second);
      };
      while (!all_connected() && std::chrono::steady_clock::now() < until && !g_stop)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!all_connected())
        ROS_WARN("sfrscc_dem_node: not every subscriber connected within %g s; the cast starts anyway", wait_for_subscribers_s);
    }
    // The replayed record, as applied, goes into the bag too (after the wait: a recorder is connected).
    for (size_t k = cast.inlet().scenario_commands(); k < cast.inlet().commands().size(); ++k)
      applied_pub.publish(to_message(cast.inlet().commands()[k]));
    std::thread pub_thread([&] { publisher.run(); });

    const auto wall0 = std::chrono::steady_clock::now();
    const double sim0 = cast.progress().time_s;
    double next_publish = sim0, next_image = image_period > 0 ? sim0 : -1;
    // The first tick sim0 + k period after t, in closed form: adding a period at a time never
    // passes t when the period is below t's rounding (a ~publish_period of 1e-20 hung here).
    const auto next_tick = [](double start, double period, double t) {
      return start + period * (std::floor((t + 1e-12 - start) / period) + 1.0);
    };
    std::unique_lock<std::mutex> render_lock(render_mutex, std::defer_lock);
    auto rates = [&](Frame& f) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      f.real_time_factor = wall > 0 ? (f.progress.time_s - sim0) / wall : 0;
      f.eta_s = f.real_time_factor > 0 ? std::max(0.0, cast.end_time_s() - f.progress.time_s) / f.real_time_factor : -1;
    };
    sim::RunOptions opt;
    opt.out_dir = out_dir;
    opt.force = force;
    // A block never spans more than one pour check, so a command is in force at the next one.
    opt.block_s = std::min({publish_period, 0.005, double(cast.pour_every_steps()) * cast.time_step_s()});
    bool first_frame = true;
    opt.on_step_block = [&](const sim::Cast& c) {
      apply_commands(cast);
      if (!ros::ok()) g_stop = true;
      const double t = c.progress().time_s;
      if (t + 1e-12 >= next_publish || c.done()) {
        auto f = copy_state(c);
        rates(*f);
        if (next_image >= 0 && t + 1e-12 >= next_image) {
          f->want_image = true;
          next_image = next_tick(sim0, image_period, t);
        }
        next_publish = next_tick(sim0, publish_period, t);
        box.put(std::move(f));
        // A frame still in the slot is replaced by the next (the cast never waits for ROS), but
        // a recorder waited for (~wait_for_subscribers) gets the cast's first frame: on a busy
        // machine the publisher thread may not run before the next block ends.
        if (first_frame && wait_for_subscribers_s > 0) box.wait_taken(wait_for_subscribers_s);
        first_frame = false;
      }
      // run_cast renders the final images in this thread next: keep the publisher's renderer idle.
      if (c.done() && !render_lock.owns_lock()) render_lock.lock();
      if (const uint64_t ticket = box.take_snapshot_request()) write_snapshot(c, out_dir, ticket, box);
      while (paused && !g_stop && ros::ok()) {
        apply_commands(cast);
        if (const uint64_t ticket = box.take_snapshot_request()) write_snapshot(c, out_dir, ticket, box);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    };
    sim::RunResult result;
    try {
      result = sim::run_cast(cast, opt, &g_stop);
    } catch (...) {
      if (render_lock.owns_lock()) render_lock.unlock();
      try {  // the cast has ended (with an error): still say "done"
        auto last = copy_state(cast);
        rates(*last);
        last->final = true;
        box.put(std::move(last));
      } catch (...) {
      }
      box.close();
      pub_thread.join();
      throw;
    }
    if (render_lock.owns_lock()) render_lock.unlock();
    auto f = copy_state(cast);
    rates(*f);
    f->final = true;
    f->want_image = image_period > 0;
    box.put(std::move(f));
    ROS_INFO("sfrscc_dem_node: cast %s after %lld steps in %.1f s; cast file %s", result.interrupted ? "interrupted" : "done",
             static_cast<long long>(result.steps), result.wall_time_s, result.h5_path.c_str());
    for (const auto& im : result.images) ROS_INFO("sfrscc_dem_node: image %s", im.c_str());
    if (!result.interrupted && cast.world().fibres().size() > 0)
      ROS_INFO_STREAM("sfrscc_dem_node: final state\n"
                      << sim::orientation_table(analysis::analyse_orientation(cast.fibre_set(), cast.analysis_options()),
                                                 cast.scenario().output.experimental));
    // Let latched subscribers get the final status before the node goes away; a snapshot asked
    // for meanwhile is of the final state. A Ctrl-C after a complete cast ends the wait early.
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(linger);
    while (std::chrono::steady_clock::now() < until && !(g_stop && !result.interrupted)) {
      if (const uint64_t ticket = box.take_snapshot_request()) write_snapshot(cast, out_dir, ticket, box);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    box.close();
    pub_thread.join();
    spinner.stop();
  } catch (const std::exception& e) {
    ROS_FATAL("sfrscc_dem_node: %s", e.what());
    rc = 1;
  }
  ros::shutdown();
  return rc;
}
