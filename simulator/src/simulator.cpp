// The simulation pipeline (see simulator.h).
#include "gpeio/sim/simulator.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <exception>
#include <thread>
#include <filesystem>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "gpeio/sim/event_sim.h"
#include "gpeio/sim/renderer.h"
#include "gpeio/sim/sampling.h"
#include "sample_ring.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace gpeio::sim {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
/// CPU time of the calling thread (s).
double threadCpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/// One event sample handed from the render side to the event side. The resampling of the
/// renders into the output image (Renderer::resolve) is left to the event side, which has
/// the lighter load, so the render side (the bound of the wall time) is shorter.
struct RenderedSample {
  Timestamp t_prev = 0, t = 0;   // the interval the sample ends (t == t0: the first render)
  DeferredIntensity raw;         // the sample's render, not yet resolved
  ImageF intensity;              // raw resolved (event side)
  std::uint64_t renders = 0;     // event-sample renders up to this one
};

using SampleRing = detail::SampleRing<RenderedSample>;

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
  SimulationStageCpu& cpu = out.timings.cpu;
  double u = threadCpuNow();
  const auto lap = [&](double* stage) {
    const double v = threadCpuNow();
    *stage += v - u;
    u = v;
  };
  out.imu = simulateImu(*traj_, scene_.imu, t0, t1, &out.imu_biases);
  lap(&cpu.imu_s);
  out.groundtruth = sampleGroundTruth(*traj_, scene_.groundtruth_rate_hz, t0, t1, out.imu_biases);
  lap(&cpu.groundtruth_s);
  {
    const RayCaster geometry(scene_.meshes);
    out.landmarks = sampleLandmarks(*traj_, scene_.calib, geometry, scene_.tracks, t0, t1);
    out.tracks = generateIdealTracks(*traj_, scene_.calib, geometry, out.landmarks, scene_.tracks,
                                     t0, t1);
  }
  // Faults change what is recorded, after the ground truth has been taken from the clean data.
  out.imu = applyImuFaults(scene_.faults, std::move(out.imu));
  lap(&cpu.imu_s);
  out.tracks = applyTrackFaults(scene_.faults, std::move(out.tracks));
  lap(&cpu.tracks_s);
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
  // One back-end for event samples and APS frames alike (with render_ahead the event side
  // renders the frames with a second renderer of the same back-end, see below).
  std::unique_ptr<Renderer> renderer;
  const double setup_u0 = threadCpuNow();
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
  const double renderer_setup_s = threadCpuNow() - setup_u0;
  if (options.render_ahead < 0)
    throw std::invalid_argument("SimulationOptions.render_ahead must be >= 0 (got " +
                                std::to_string(options.render_ahead) + ")");
  // The next sample time depends on the last event pass only through max_log_change.
  const bool ahead = options.render_ahead > 0 && !(scene_.sampling.max_log_change > 0.0);
  EventSimulator events(cam.width, cam.height, scene_.events);
  EventFaults event_faults(scene_.faults, cam.width, cam.height);
  FrameFaults frame_faults(scene_.faults);
  std::unique_ptr<FrameSimulator> frames;
  if (scene_.frames_enabled) {
    frames = std::make_unique<FrameSimulator>(cam.width, cam.height, scene_.frames, t0);
  }
  SimulationTimings render_tm, event_tm;  // written by the render side / the event side only

  // Render side: sample times and renders, in sample order.
  NearestDepthGrid near;  // of the last event sample, for the flow bound
  near.cell = FlowBound::kStep;
  std::uint64_t renders = 0;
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
  const auto renderSide = [&](const auto& acquire, const auto& publish, const auto& stopped) {
    Timestamp t = t0, last_dt = 0;
    for (bool first = true; first || t < t1; first = false) {
      if (!first && stopped()) return;
      RenderedSample* slot = acquire();
      if (!slot) return;
      const Clock::time_point c0 = Clock::now();
      const double u0 = threadCpuNow();
      Timestamp t_next = t0;
      Clock::time_point c1 = c0;
      double u1 = u0;
      if (!first) {
        const double rate = ahead ? 0.0 : events.lastMaxLogRate();  // unused when ahead
        const Timestamp dt = proposeSampleInterval(rate, maxFlow(t), C, scene_.sampling, last_dt);
        t_next = std::min(t1, t + dt);
        c1 = Clock::now();
        u1 = threadCpuNow();
        render_tm.sampling_s += seconds(c0, c1);
        render_tm.cpu.sampling_s += u1 - u0;
      }
      renderer->renderDeferred(traj_->sample(t_next).T_w_b * scene_.calib.T_b_c, &slot->raw, &near);
      ++renders;
      if (!first) {
        render_tm.render_s += seconds(c1, Clock::now());
        render_tm.cpu.render_s += threadCpuNow() - u1;
      }
      slot->t_prev = t;
      slot->t = t_next;
      slot->renders = renders;
      publish();
      last_dt = t_next - t;
      t = t_next;
    }
  };

  // Event side: APS frames and events in sample order, to the sink. The frames' times do not
  // depend on the sampling, so with render_ahead they are rendered here, by a second renderer
  // of the same back-end (a renderer is used by one thread only; same scene, camera and
  // config give the same images), which takes them off the render side, the wall-time bound.
  std::unique_ptr<Renderer> own_frame_renderer;
  Renderer* frame_renderer = ahead ? nullptr : renderer.get();
  DeferredIntensity frame_raw;
  std::uint64_t frame_renders = 0, frame_count = 0;
  double frame_renderer_setup_s = 0;
  const RenderFn frame_render = [&](Timestamp t, ImageF& img) {
    const Timestamp tc = std::clamp(t, traj_->startTime(), traj_->endTime());
    // no depth: a frame needs none
    frame_renderer->renderDeferred(traj_->sample(tc).T_w_b * scene_.calib.T_b_c, &frame_raw, nullptr);
    frame_renderer->resolve(&frame_raw, img);
    ++frame_renders;
  };
  std::vector<Event> batch;
  Clock::time_point last_report = Clock::now();
  const auto eventSide = [&](RenderedSample& s) {
    if (s.t == t0) {
      out->num_renders = s.renders;
      renderer->resolve(&s.raw, s.intensity);
      events.reset(t0, s.intensity);
      return;
    }
    // APS frames whose mid-exposure time falls in (t_prev, t] and whose exposure ends by t1
    while (frames && frames->nextFrameTime() <= s.t &&
           frames->nextFrameTime() + frames->config().exposure_ns / 2 <= t1) {
      if (!frame_renderer) {
        const double w0 = threadCpuNow();
        RendererConfig rc = scene_.renderer;
        rc.backend = backend;
        own_frame_renderer = makeRenderer(scene_.meshes, cam, rc);
        frame_renderer = own_frame_renderer.get();
        frame_renderer_setup_s = threadCpuNow() - w0;
      }
      const Clock::time_point e0 = Clock::now();
      const double v0 = threadCpuNow();
      ApsFrame fr = frames->captureNext(frame_render);
      frame_faults.apply(&fr);
      ++frame_count;
      const Clock::time_point f0 = Clock::now();
      const double u0 = threadCpuNow();
      event_tm.frames_s += seconds(e0, f0);
      event_tm.cpu.frames_s += u0 - v0;
      if (sink) sink->onFrame(fr);
      event_tm.sink_s += seconds(f0, Clock::now());
      event_tm.cpu.sink_frames_s += threadCpuNow() - u0;
    }
    out->num_renders = s.renders + frame_renders;
    out->num_frames = frame_count;
    const Clock::time_point r0 = Clock::now();
    const double v0 = threadCpuNow();
    renderer->resolve(&s.raw, s.intensity);
    const Clock::time_point c2 = Clock::now();
    const double u2 = threadCpuNow();
    event_tm.render_s += seconds(r0, c2);
    event_tm.remap_s += seconds(r0, c2);
    event_tm.cpu.render_s += u2 - v0;
    batch.clear();
    events.addSample(s.t, s.intensity, &batch);
    event_faults.apply(s.t_prev, s.t, &batch);
    const Clock::time_point c3 = Clock::now();
    const double u3 = threadCpuNow();
    out->num_events += batch.size();
    if (sink && !batch.empty()) sink->onEvents(batch);
    event_tm.events_s += seconds(c2, c3);
    event_tm.cpu.events_s += u3 - u2;
    event_tm.sink_s += seconds(c3, Clock::now());
    event_tm.cpu.sink_events_s += threadCpuNow() - u3;
    if (sink && since(last_report) > 0.25) {
      last_report = Clock::now();
      SimulationProgress p;
      p.t_ns = s.t;
      p.t_end_ns = t1;
      p.events = out->num_events;
      p.renders = out->num_renders;
      p.frames = out->num_frames;
      p.wall_s = since(start);
      sink->onProgress(p);
    }
  };
  const auto cancelled = [&] { return options.cancel && options.cancel->load(); };

  if (!ahead) {
    RenderedSample slot;
    renderSide([&] { return cancelled() ? nullptr : &slot; }, [&] { eventSide(slot); },
               [&] { return cancelled(); });
    out->cancelled = cancelled();
  } else {
    SampleRing ring(std::size_t(options.render_ahead));
    std::thread worker([&] {
      try {
        renderSide([&] { return ring.beginWrite(); }, [&] { ring.endWrite(); },
                   [&] { return cancelled(); });
        ring.finish(nullptr);
      } catch (...) {
        ring.finish(std::current_exception());
      }
    });
    try {
      while (RenderedSample* s = ring.beginRead(&event_tm.wait_s)) {
        if (cancelled()) break;
        eventSide(*s);
        ring.endRead();
      }
    } catch (...) {
      ring.stop();
      worker.join();
      throw;
    }
    ring.stop();
    worker.join();
    out->cancelled = cancelled();
    if (ring.error() && !out->cancelled) std::rethrow_exception(ring.error());
  }
  SimulationTimings& tm = out->timings;
  const SimulationStageCpu setup = tm.cpu;  // the stages before the render loop
  tm = render_tm;
  tm.cpu.imu_s = setup.imu_s;
  tm.cpu.groundtruth_s = setup.groundtruth_s;
  tm.cpu.tracks_s = setup.tracks_s;
  tm.cpu.renderer_setup_s = renderer_setup_s + frame_renderer_setup_s;
  tm.events_s = event_tm.events_s;
  tm.sink_s = event_tm.sink_s;
  tm.wait_s = event_tm.wait_s;
  tm.cpu.events_s = event_tm.cpu.events_s;
  tm.cpu.sink_events_s = event_tm.cpu.sink_events_s;
  tm.cpu.sink_frames_s = event_tm.cpu.sink_frames_s;
  tm.render_ahead = ahead;
  // the event side's resolves count as render; the frames are all on the event side
  tm.render_s += event_tm.render_s;
  tm.frames_s = event_tm.frames_s;
  tm.render_side_cpu_s = render_tm.cpu.render_s + render_tm.cpu.sampling_s;
  tm.event_side_cpu_s = event_tm.cpu.render_s + event_tm.cpu.frames_s + event_tm.cpu.events_s +
                        event_tm.cpu.sink_events_s + event_tm.cpu.sink_frames_s;
  tm.cpu.render_s += event_tm.cpu.render_s;
  tm.cpu.frames_s = event_tm.cpu.frames_s;
  const RenderTimings rt = renderer->timings();
  const RenderTimings ft = own_frame_renderer ? own_frame_renderer->timings() : RenderTimings();
  tm.draw_s = rt.draw_s + ft.draw_s;
  tm.readback_s = rt.readback_s + ft.readback_s;
  tm.remap_s = rt.remap_s + ft.remap_s + event_tm.remap_s;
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
