// sfrscc_dem_node: runs one cast (apps::run_cast in the main thread) and publishes it live.
//
// The simulation never waits for ROS: at every ~publish_period of simulated time the main thread
// copies the state into a single-slot mailbox (the latest frame wins, an unread frame is
// replaced, so memory stays bounded whatever the subscribers do). A publisher thread takes the
// frame, runs the orientation analysis, fills and publishes the messages and renders the images
// with its own render::Renderer (created and used in that one thread only).
//
// Frame "formwork": z up, origin at the bottom corner (x, y, z) = 0 of the mould.
// Private parameters: ~scenario (path), ~output_dir, ~publish_period (sim s, 0.01),
// ~image_period (sim s, 0 = no images), ~image_size (px, default the scenario's),
// ~threads (0 = the scenario's), ~seed (overrides the scenario's), ~publish_clock (false),
// ~linger (wall s to stay up after the final "done", 1.0).
// Topics (private): fibres/poses, fibres/states, orientation, status, concrete, markers,
// image/{top,side,fibres}, scenario (std_msgs/String, latched: the resolved scenario YAML), and
// /clock with ~publish_clock.
#include <omp.h>

#include <atomic>
#include <chrono>
#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <csignal>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Dense>
#include <geometry_msgs/PoseArray.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <visualization_msgs/MarkerArray.h>

#include "analysis/report.h"
#include "apps/cast.h"
#include "io/scenario.h"
#include "render/renderer.h"
#include "render/views.h"
#include "sfrscc_dem/CastStatus.h"
#include "sfrscc_dem/FibreStates.h"
#include "sfrscc_dem/OrientationField.h"

namespace {

using namespace sfrscc;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// Everything one publication needs, copied out of the simulation.
struct Frame {
  apps::CastProgress progress;
  bool final = false;
  bool want_image = false;
  double real_time_factor = 0, eta_s = -1;
  analysis::FibreSet fibres;
  std::vector<Eigen::Quaterniond> fibre_orientation;
  std::vector<Eigen::Vector3f> element_position_m;
  std::vector<float> element_radius_m;
};

// Single slot, latest wins; snapshot requests are tickets served by the publisher thread.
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
    }
    cv_.notify_all();
  }
  // Blocks until a frame, a snapshot request or close. False when closed and nothing is left.
  bool take(std::shared_ptr<Frame>& f, uint64_t& snapshot_ticket) {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return slot_ || closed_ || requested_ > served_; });
    f = std::move(slot_);
    slot_.reset();
    snapshot_ticket = requested_ > served_ ? requested_ : 0;
    return f || snapshot_ticket || !closed_;
  }
  // Called by a service thread: waits (bounded) for the publisher to serve the request.
  bool request_snapshot(std::string& message, double timeout_s) {
    std::unique_lock<std::mutex> l(m_);
    if (closed_) {
      message = "the cast has ended";
      return false;
    }
    const uint64_t ticket = ++requested_;
    cv_.notify_all();
    if (!cv_.wait_for(l, std::chrono::duration<double>(timeout_s), [&] { return served_ >= ticket; })) {
      message = "timed out";
      return false;
    }
    message = last_message_;
    return last_ok_;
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
  void fail_pending(const std::string& message) {
    std::lock_guard<std::mutex> l(m_);
    if (requested_ > served_) {
      served_ = requested_;
      last_ok_ = false;
      last_message_ = message;
    }
    cv_.notify_all();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::shared_ptr<Frame> slot_;
  bool closed_ = false;
  uint64_t requested_ = 0, served_ = 0;
  bool last_ok_ = false;
  std::string last_message_;
};

const char* phase_string(const Frame& f) { return f.final ? "done" : apps::phase_name(f.progress.phase); }

class Publisher {
 public:
  Publisher(ros::NodeHandle& pn, const apps::Cast& cast, const std::string& out_dir, int image_size, bool publish_clock,
            bool use_sim_stamps, Mailbox& box, std::mutex& render_mutex)
      : options_(cast.analysis_options()),
        title_(cast.scenario().name),
        out_dir_(out_dir),
        image_size_(image_size),
        publish_clock_(publish_clock),
        sim_stamps_(use_sim_stamps),
        box_(box),
        render_mutex_(render_mutex) {
    if (cast.scenario().output.experimental) {
      const auto& e = *cast.scenario().output.experimental;
      experimental_ = Eigen::Vector3d(e.eta_x, e.eta_y, e.eta_z);
    }
    poses_ = pn.advertise<geometry_msgs::PoseArray>("fibres/poses", 2);
    states_ = pn.advertise<sfrscc_dem::FibreStates>("fibres/states", 2);
    orientation_ = pn.advertise<sfrscc_dem::OrientationField>("orientation", 2, true);
    status_ = pn.advertise<sfrscc_dem::CastStatus>("status", 10, true);
    concrete_ = pn.advertise<sensor_msgs::PointCloud2>("concrete", 2);
    markers_ = pn.advertise<visualization_msgs::MarkerArray>("markers", 2);
    img_top_ = pn.advertise<sensor_msgs::Image>("image/top", 2, true);
    img_side_ = pn.advertise<sensor_msgs::Image>("image/side", 2, true);
    img_fibres_ = pn.advertise<sensor_msgs::Image>("image/fibres", 2, true);
    if (publish_clock_) clock_ = pn.advertise<rosgraph_msgs::Clock>("/clock", 10);
  }

  void run() {
    std::shared_ptr<Frame> f;
    uint64_t ticket = 0;
    while (box_.take(f, ticket)) {
      try {
        if (f) publish(*f);
        if (ticket) snapshot(ticket);
      } catch (const std::exception& e) {
        ROS_ERROR("sfrscc_dem_node: publishing failed: %s", e.what());
        if (ticket) box_.served(ticket, false, e.what());
      }
    }
    box_.fail_pending("the cast has ended");
    renderer_.reset();  // destroyed in the thread that made it
  }

 private:
  render::Renderer& renderer() {
    if (!renderer_) renderer_ = std::make_unique<render::Renderer>(image_size_, image_size_);
    return *renderer_;
  }

  void snapshot(uint64_t ticket) {
    if (!last_ || last_->fibres.size() == 0) {
      box_.served(ticket, false, "no fibres in the mould yet");
      return;
    }
    std::ostringstream name;
    name << "snapshot_t" << std::fixed << std::setprecision(4) << last_->progress.time_s;
    const std::filesystem::path dir = std::filesystem::path(out_dir_) / name.str();
    std::lock_guard<std::mutex> l(render_mutex_);
    const render::ViewPaths v =
        render::write_views(renderer(), dir, last_->fibres, options_.box, options_.field.grid, experimental_, title_);
    box_.served(ticket, true, v.top.string() + " " + v.side.string() + " " + v.fibres.string());
  }

  void publish(const Frame& f) {
    const auto frame = std::make_shared<const Frame>(f);
    last_ = frame;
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
    if (report) {
      const analysis::OrientationSummary s = analysis::summarise(*report);
      sfrscc_dem::OrientationField o;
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
      if (markers_.getNumSubscribers() > 0) publish_markers(h, f, o);
    }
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
    visualization_msgs::Marker lines;
    lines.header = h;
    lines.ns = "fibres";
    lines.id = 0;
    lines.type = visualization_msgs::Marker::LINE_LIST;
    lines.action = visualization_msgs::Marker::ADD;
    lines.pose.orientation.w = 1;
    lines.scale.x = 0.75e-3;
    lines.color.a = 1;
    for (size_t i = 0; i < f.fibres.size(); ++i) {
      const std::vector<Eigen::Vector3d> pl = analysis::fibre_polyline(f.fibres, i);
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
    if (lines.points.empty()) lines.action = visualization_msgs::Marker::DELETE;
    ma.markers.push_back(lines);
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
  std::shared_ptr<const Frame> last_;
  ros::Publisher poses_, states_, orientation_, status_, concrete_, markers_, img_top_, img_side_, img_fibres_, clock_;
};

std::shared_ptr<Frame> copy_state(const apps::Cast& cast) {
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
  double publish_period = 0.01, image_period = 0, linger = 1.0;
  int threads = 0, seed = -1, image_size = 0;
  bool publish_clock = false;
  pn.param<std::string>("scenario", scenario_path, "");
  pn.param<std::string>("output_dir", out_dir, "sfrscc_output");
  pn.param("publish_period", publish_period, 0.01);
  pn.param("image_period", image_period, 0.0);
  pn.param("image_size", image_size, 0);
  pn.param("threads", threads, 0);
  pn.param("seed", seed, -1);
  pn.param("publish_clock", publish_clock, false);
  pn.param("linger", linger, 1.0);
  if (scenario_path.empty()) {
    ROS_FATAL("sfrscc_dem_node: set ~scenario to a scenario YAML file");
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
    apps::Cast cast(scenario, yaml);
    ROS_INFO("sfrscc_dem_node: scenario %s, %zu elements, %d fibres, dt %g s, %d threads, output %s",
             scenario.name.c_str(), cast.element_set().size(), cast.fibre_count_total(), cast.time_step_s(),
             omp_get_max_threads(), out_dir.c_str());

    // The resolved scenario, latched: what a bag needs besides the fibre poses to render and
    // analyse a state (mould, grid, fibre shape, experimental values), as /scenario of the cast file.
    ros::Publisher scenario_pub = pn.advertise<std_msgs::String>("scenario", 1, true);
    std_msgs::String scenario_msg;
    scenario_msg.data = yaml;
    scenario_pub.publish(scenario_msg);

    Mailbox box;
    std::mutex render_mutex;
    Publisher publisher(pn, cast, out_dir, image_size, publish_clock, publish_clock, box, render_mutex);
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
    std::thread pub_thread([&] { publisher.run(); });

    const auto wall0 = std::chrono::steady_clock::now();
    const double sim0 = cast.progress().time_s;
    double next_publish = sim0, next_image = image_period > 0 ? sim0 : -1;
    std::unique_lock<std::mutex> render_lock(render_mutex, std::defer_lock);
    auto rates = [&](Frame& f) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      f.real_time_factor = wall > 0 ? (f.progress.time_s - sim0) / wall : 0;
      f.eta_s = f.real_time_factor > 0 ? std::max(0.0, cast.end_time_s() - f.progress.time_s) / f.real_time_factor : -1;
    };
    apps::RunOptions opt;
    opt.out_dir = out_dir;
    opt.block_s = std::min(publish_period, 0.005);
    opt.on_step_block = [&](const apps::Cast& c) {
      if (!ros::ok()) g_stop = true;
      const double t = c.progress().time_s;
      if (t + 1e-12 >= next_publish || c.done()) {
        auto f = copy_state(c);
        rates(*f);
        if (next_image >= 0 && t + 1e-12 >= next_image) {
          f->want_image = true;
          while (next_image <= t + 1e-12) next_image += image_period;
        }
        while (next_publish <= t + 1e-12) next_publish += publish_period;
        box.put(std::move(f));
      }
      // run_cast renders the final images in this thread next: keep the publisher's renderer idle.
      if (c.done() && !render_lock.owns_lock()) render_lock.lock();
      while (paused && !g_stop && ros::ok()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    };
    apps::RunResult result;
    try {
      result = apps::run_cast(cast, opt, &g_stop);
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
    box.close();
    pub_thread.join();
    ROS_INFO("sfrscc_dem_node: cast %s after %lld steps in %.1f s; cast file %s", result.interrupted ? "interrupted" : "done",
             static_cast<long long>(result.steps), result.wall_time_s, result.h5_path.c_str());
    for (const auto& im : result.images) ROS_INFO("sfrscc_dem_node: image %s", im.c_str());
    if (!result.interrupted && cast.world().fibres().size() > 0)
      ROS_INFO_STREAM("sfrscc_dem_node: final state\n"
                      << apps::orientation_table(analysis::analyse_orientation(cast.fibre_set(), cast.analysis_options()),
                                                 cast.scenario().output.experimental));
    // Let latched subscribers get the final status before the node goes away.
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(linger);
    // A Ctrl-C after a complete cast ends the wait early.
    while (std::chrono::steady_clock::now() < until && !(g_stop && !result.interrupted))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    spinner.stop();
  } catch (const std::exception& e) {
    ROS_FATAL("sfrscc_dem_node: %s", e.what());
    rc = 1;
  }
  ros::shutdown();
  return rc;
}
