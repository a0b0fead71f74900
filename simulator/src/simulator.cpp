// The simulation pipeline (see simulator.h).
#include "gpeio/sim/simulator.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gpeio/sim/event_sim.h"
#include "gpeio/sim/renderer.h"
#include "gpeio/sim/sampling.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace gpeio::sim {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// Bound of the image motion (px/s) of a static scene seen by a camera with twist (w_c, v_c)
/// whose nearest visible depth is z_min (per grid point: the nearest depth of the 16 px cells
/// within one grid step of it, see the NearestDepthGrid overload). At a pixel with undistorted normalised coordinates
/// x = (x, y) and depth z, the point p = z (x, y, 1) moves as p' = -w_c x p - v_c, so
///   x' = A(x) w_c + B(x) v_c / z,   u' = K J_d(x) x'
/// (J_d the distortion Jacobian, K = diag(fx, fy)). The rotational part does not depend on
/// depth; |u'| is convex in 1/z, so over all z >= z_min it is at most
/// max(|K J_d A w_c|, |K J_d (A w_c + B v_c / z_min)|). That is evaluated exactly on a grid of
/// pixels (every kStep px and the whole border), and the maximum over the grid, times 1.05 for
/// the smooth variation between grid points, is the bound. It replaces the closed-form
/// f (|w_c| (1 + r_max^2) + |v_c| / z_min), which ignores the direction of w_c and the
/// compression of the distortion and was 1.5-2.5x larger on the ECD camera (so 1.5-2.5x more
/// renders than the 1 px per sample the scenes ask for).
class FlowBound {
 public:
  static constexpr int kStep = 16;  // grid spacing (px) = the nearest-depth cell size

  explicit FlowBound(const CameraModel& cam) {
    std::vector<int> xs, ys;
    for (int x = 0; x < cam.width; x += kStep) xs.push_back(x);
    if (xs.back() != cam.width - 1) xs.push_back(cam.width - 1);
    for (int y = 0; y < cam.height; y += kStep) ys.push_back(y);
    if (ys.back() != cam.height - 1) ys.push_back(cam.height - 1);
    for (int y : ys) {
      for (int x : xs) {
        Point pt;
        try {
          pt.xn = cam.undistortToNormalized(Eigen::Vector2d(x, y));
        } catch (const std::exception&) {
          continue;  // outside the invertible part of the lens model: no ray there
        }
        Eigen::Matrix2d J = Eigen::Matrix2d::Identity();
        if (cam.distortion != Distortion::None) cam.distortNormalized(pt.xn, &J);
        J.row(0) *= cam.fx;
        J.row(1) *= cam.fy;
        pt.J = J;
        // Depth cells of every pixel within one grid step of the point (the grid squares
        // around it): their nearest depth bounds the depth anywhere in those squares.
        pt.cx0 = std::max(0, (x - kStep) / kStep);
        pt.cx1 = std::min((cam.width - 1) / kStep, (x + kStep) / kStep);
        pt.cy0 = std::max(0, (y - kStep) / kStep);
        pt.cy1 = std::min((cam.height - 1) / kStep, (y + kStep) / kStep);
        points_.push_back(pt);
      }
    }
    if (points_.empty()) throw std::runtime_error("Simulator: no invertible pixel in the camera");
  }

  /// Bound with the nearest depth of the whole image, z_min (0 = no geometry).
  double operator()(const Vec3& w_c, const Vec3& v_c, double z_min) const {
    return evaluate(w_c, v_c, [&](const Point&) { return z_min; });
  }

  /// Bound with the nearest depth around each grid point (cells of kStep px, from
  /// Renderer::renderNearest): the rotational flow does not depend on depth, the translational
  /// part of a point only on the depths near it, so far parts of the scene (or where the
  /// rotational flow is largest) are not charged with the nearest depth of the whole image.
  double operator()(const Vec3& w_c, const Vec3& v_c, const NearestDepthGrid& near) const {
    if (near.cell != kStep) throw std::logic_error("FlowBound: nearest-depth cells must be kStep px");
    return evaluate(w_c, v_c, [&](const Point& pt) {
      float z = 0;
      for (int cy = pt.cy0; cy <= pt.cy1; ++cy)
        for (int cx = pt.cx0; cx <= pt.cx1; ++cx) {
          const float zc = near.at(cx, cy);
          if (zc > 0 && (z == 0 || zc < z)) z = zc;
        }
      return double(z);
    });
  }

 private:
  struct Point {
    Eigen::Vector2d xn;
    Eigen::Matrix2d J;
    int cx0 = 0, cx1 = 0, cy0 = 0, cy1 = 0;  // nearest-depth cells around the point
  };

  template <class ZminOf>
  double evaluate(const Vec3& w_c, const Vec3& v_c, const ZminOf& zmin_of) const {
    double best = 0;
    for (const Point& pt : points_) {
      const double z_min = zmin_of(pt);
      const double inv_z = z_min > 0 ? 1.0 / z_min : 0.0;
      const Vec3 p(pt.xn.x(), pt.xn.y(), 1.0);
      const Vec3 pr = -w_c.cross(p);  // rotational p' at z = 1
      const Eigen::Vector2d rot(pr.x() - p.x() * pr.z(), pr.y() - p.y() * pr.z());
      const Eigen::Vector2d trans(-v_c.x() + p.x() * v_c.z(), -v_c.y() + p.y() * v_c.z());
      const double a = (pt.J * rot).squaredNorm();
      const double b = (pt.J * (rot + inv_z * trans)).squaredNorm();
      best = std::max(best, std::max(a, b));
    }
    return 1.05 * std::sqrt(best);
  }

  std::vector<Point> points_;
};
}  // namespace

Simulator::Simulator(SceneConfig scene) : scene_(std::move(scene)) {
  traj_ = makeTrajectory(scene_);
}

Simulator::Simulator(SceneConfig scene, std::shared_ptr<const Trajectory> trajectory)
    : scene_(std::move(scene)), traj_(std::move(trajectory)) {
  if (!traj_) throw std::invalid_argument("Simulator: null trajectory");
}

std::pair<Timestamp, Timestamp> Simulator::timeRange(const SimulationOptions& o) const {
  const Timestamp t0 = traj_->startTime();
  Timestamp dur = o.duration_ns;
  if (dur <= 0 && scene_.duration_s > 0) dur = fromSeconds(scene_.duration_s);
  if (dur <= 0) dur = traj_->endTime() - t0;
  if (t0 + dur > traj_->endTime()) {
    std::ostringstream os;
    os << scene_.path << ": requested duration " << toSeconds(dur)
       << " s is longer than the trajectory (" << toSeconds(traj_->endTime() - t0) << " s)";
    throw std::invalid_argument(os.str());
  }
  return {t0, t0 + dur};
}

SimulationOutput Simulator::run(const SimulationOptions& options, SimulationSink* sink) {
  const Clock::time_point start = Clock::now();
  SimulationOutput out;
  std::tie(out.t0_ns, out.t1_ns) = timeRange(options);
  const Timestamp t0 = out.t0_ns, t1 = out.t1_ns;
  checkFaultsInRange(scene_.faults, t0, t1, scene_.path);
  out.imu = simulateImu(*traj_, scene_.imu, t0, t1, &out.imu_biases);
  out.groundtruth = sampleGroundTruth(*traj_, scene_.groundtruth_rate_hz, t0, t1, out.imu_biases);
  {
    const RayCaster geometry(scene_.meshes);
    out.landmarks = sampleLandmarks(*traj_, scene_.calib, geometry, scene_.tracks, t0, t1);
    out.tracks = generateIdealTracks(*traj_, scene_.calib, geometry, out.landmarks, scene_.tracks,
                                     t0, t1);
  }
  // Faults change what is recorded, after the ground truth has been taken from the clean data.
  out.imu = applyImuFaults(scene_.faults, std::move(out.imu));
  out.tracks = applyTrackFaults(scene_.faults, std::move(out.tracks));
  if (sink) sink->onStreams(out);
  if (options.render) {
    const Clock::time_point r0 = Clock::now();
    renderLoop(t0, t1, options, sink, &out);
    out.render_wall_s = since(r0);
  }
  out.wall_s = since(start);
  if (sink) {
    SimulationProgress p;
    p.t_ns = out.cancelled ? p.t_ns : t1;
    p.t_end_ns = t1;
    p.events = out.num_events;
    p.renders = out.num_renders;
    p.frames = out.num_frames;
    p.wall_s = out.wall_s;
    sink->onProgress(p);
  }
  return out;
}

void Simulator::renderLoop(Timestamp t0, Timestamp t1, const SimulationOptions& options,
                           SimulationSink* sink, SimulationOutput* out) {
  const CameraModel& cam = scene_.calib.camera;
  const Clock::time_point start = Clock::now();
  // One renderer (one back-end) for event samples and APS frames alike.
  std::unique_ptr<Renderer> renderer;
  const RendererBackend backend = selectRendererBackend(scene_.meshes, scene_.renderer);
  try {
    RendererConfig rc = scene_.renderer;
    rc.backend = backend;
    renderer = makeRenderer(scene_.meshes, cam, rc);
  } catch (const std::exception& e) {
    if (backend != RendererBackend::CpuPlanar) throw;
    throw std::runtime_error(scene_.path + ": key 'renderer.backend' (cpu_planar): " + e.what());
  }
  out->renderer_backend = backend;
  out->renderer_info = renderer->info();
  EventSimulator events(cam.width, cam.height, scene_.events);
  EventFaults event_faults(scene_.faults, cam.width, cam.height);
  FrameFaults frame_faults(scene_.faults);
  std::unique_ptr<FrameSimulator> frames;
  if (scene_.frames_enabled) {
    frames = std::make_unique<FrameSimulator>(cam.width, cam.height, scene_.frames, t0);
  }
  ImageF intensity, frame_depth;
  NearestDepthGrid near;  // nearest depth per FlowBound cell of the last event sample
  near.cell = FlowBound::kStep;
  auto renderAt = [&](Timestamp t, ImageF& img) {
    renderer->renderNearest(traj_->sample(t).T_w_b * scene_.calib.T_b_c, img, &near);
    ++out->num_renders;
  };
  const RenderFn frame_render = [&](Timestamp t, ImageF& img) {
    const Timestamp tc = std::clamp(t, traj_->startTime(), traj_->endTime());
    renderer->render(traj_->sample(tc).T_w_b * scene_.calib.T_b_c, img, frame_depth);
    ++out->num_renders;
  };
  const FlowBound flow_bound(cam);
  const double C = std::min(scene_.events.C_pos, scene_.events.C_neg);
  const Mat3 R_c_b = scene_.calib.T_b_c.so3().inverse().matrix();
  auto maxFlow = [&](Timestamp t) {
    const TrajectorySample s = traj_->sample(t);
    const Vec3 w_c = R_c_b * s.omega_b;
    // camera-centre velocity in the camera frame: R_c_b (R_b_w v_w + omega_b x p_b_c)
    const Vec3 v_c = R_c_b * (s.T_w_b.so3().inverse() * s.v_w +
                              s.omega_b.cross(scene_.calib.T_b_c.translation()));
    return flow_bound(w_c, v_c, near);
  };

  SimulationTimings& tm = out->timings;
  renderAt(t0, intensity);
  events.reset(t0, intensity);
  std::vector<Event> batch;
  Timestamp t = t0, last_dt = 0;
  Clock::time_point last_report = Clock::now();
  while (t < t1) {
    if (options.cancel && options.cancel->load()) {
      out->cancelled = true;
      break;
    }
    Clock::time_point c0 = Clock::now();
    Timestamp dt = proposeSampleInterval(events.lastMaxLogRate(), maxFlow(t), C, scene_.sampling,
                                         last_dt);
    const Timestamp t_next = std::min(t1, t + dt);
    Clock::time_point c1 = Clock::now();
    tm.sampling_s += std::chrono::duration<double>(c1 - c0).count();
    // APS frames whose mid-exposure time falls in (t, t_next] and whose exposure ends by t1;
    // they are rendered separately, so the event samples are unaffected.
    while (frames && frames->nextFrameTime() <= t_next &&
           frames->nextFrameTime() + frames->config().exposure_ns / 2 <= t1) {
      ApsFrame fr = frames->captureNext(frame_render);
      frame_faults.apply(&fr);
      ++out->num_frames;
      const Clock::time_point f0 = Clock::now();
      tm.frames_s += std::chrono::duration<double>(f0 - c1).count();
      if (sink) sink->onFrame(fr);
      c1 = Clock::now();
      tm.sink_s += std::chrono::duration<double>(c1 - f0).count();
    }
    renderAt(t_next, intensity);
    const Clock::time_point c2 = Clock::now();
    batch.clear();
    events.addSample(t_next, intensity, &batch);
    event_faults.apply(t, t_next, &batch);
    const Clock::time_point c3 = Clock::now();
    out->num_events += batch.size();
    if (sink && !batch.empty()) sink->onEvents(batch);
    const Clock::time_point c4 = Clock::now();
    tm.render_s += std::chrono::duration<double>(c2 - c1).count();
    tm.events_s += std::chrono::duration<double>(c3 - c2).count();
    tm.sink_s += std::chrono::duration<double>(c4 - c3).count();
    last_dt = t_next - t;
    t = t_next;
    if (sink && since(last_report) > 0.25) {
      last_report = Clock::now();
      SimulationProgress p;
      p.t_ns = t;
      p.t_end_ns = t1;
      p.events = out->num_events;
      p.renders = out->num_renders;
      p.frames = out->num_frames;
      p.wall_s = since(start);
      sink->onProgress(p);
    }
  }
  const RenderTimings rt = renderer->timings();
  tm.draw_s = rt.draw_s;
  tm.readback_s = rt.readback_s;
  tm.remap_s = rt.remap_s;
}

void writeFramePng(const std::string& path, const ImageF& image, bool overwrite) {
  if (!overwrite && std::filesystem::exists(path)) {
    throw std::runtime_error(path + ": exists (refusing to overwrite)");
  }
  std::vector<std::uint8_t> px = quantizeTo8Bit(image);
  const cv::Mat m(image.height, image.width, CV_8UC1, px.data());
  if (!cv::imwrite(path, m)) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace gpeio::sim
