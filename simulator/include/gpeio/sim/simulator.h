// The simulation pipeline of one scene: trajectory -> IMU, ground truth, landmarks, ideal
// tracks, and (when rendering) adaptive-rate renders -> events + APS frames.
//
// The library writes no files: measurements that can be large (events, frames) are streamed
// to a SimulationSink as they are produced; the small ones are returned in SimulationOutput.
// Render loop (ESIM-style): render at t0 and reset the event simulator; then repeatedly
// choose dt = proposeSampleInterval(max |dL/dt| of the last interval, predicted max pixel
// flow, min(C_pos, C_neg), sampling config, last dt), render at t + dt and add the sample.
// The predicted flow is a bound of the image motion over a pixel grid from the camera twist
// and the nearest depth of the last render around each grid point (16 px cells from
// Renderer::renderNearest; see FlowBound in simulator.cpp). APS frames are exposed (with
// their own renders) whenever the next frame's mid-exposure time is reached. Everything is deterministic for a given scene and seed.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gpeio/sim/frame_sim.h"
#include "gpeio/sim/ground_truth.h"
#include "gpeio/sim/scene.h"

namespace gpeio::sim {

struct SimulationOptions {
  Timestamp duration_ns = 0;  ///< 0: the scene's duration_s, else the whole trajectory
  bool render = true;         ///< false: IMU + ground truth + landmarks + ideal tracks only
  const std::atomic<bool>* cancel = nullptr;  ///< polled; when it becomes true run() stops
  /// Samples a second thread may render ahead of the event generation (0: everything in the
  /// calling thread). The calling thread then resamples the renders and renders the APS frames
  /// with a second renderer. The outputs do not depend on it. Used only when the scene's
  /// sampling.max_log_change is 0 (otherwise the next sample time needs the last event pass).
  int render_ahead = 4;
};

struct SimulationOutput;

struct SimulationProgress {
  Timestamp t_ns = 0, t_end_ns = 0;  ///< simulated time reached / end
  std::uint64_t events = 0, renders = 0, frames = 0;
  double wall_s = 0;                 ///< since run() started
};

class SimulationSink {
 public:
  virtual ~SimulationSink() = default;
  /// The small outputs (imu, imu_biases, groundtruth, landmarks, tracks; t0_ns, t1_ns), once,
  /// before the first event or frame (a reader of the streams may start with them).
  virtual void onStreams(const SimulationOutput& out) { (void)out; }
  /// Events in time order (each call continues the previous one).
  virtual void onEvents(const std::vector<Event>& events) { (void)events; }
  virtual void onFrame(const ApsFrame& frame) { (void)frame; }
  /// Called about every 0.25 s of wall time and once at the end.
  virtual void onProgress(const SimulationProgress& p) { (void)p; }
};

/// CPU time (s) of one stage, summed over the thread that runs it (CLOCK_THREAD_CPUTIME_ID).
struct SimulationStageCpu {
  double imu_s = 0;          ///< simulateImu + IMU faults
  double groundtruth_s = 0;  ///< sampleGroundTruth
  double tracks_s = 0;       ///< landmarks + ideal tracks (+ track faults)
  double renderer_setup_s = 0;  ///< makeRenderer (context, shaders, textures, mask)
  double render_s = 0;       ///< renders of the event samples
  double events_s = 0;       ///< EventSimulator::addSample + event faults
  double sampling_s = 0;     ///< choosing the next sample time (flow bound)
  double frames_s = 0;       ///< APS frames (their renders included)
  double sink_events_s = 0;  ///< SimulationSink::onEvents (e.g. formatting events.txt)
  double sink_frames_s = 0;  ///< SimulationSink::onFrame (e.g. PNG encoding)
};

/// Time breakdown of the run, for `gpeio bench-sim`. The wall fields use the steady clock;
/// with render_ahead the render side (sample renders, sampling) and the event side (resampling,
/// frames, events, sink) run in two threads, so their wall times overlap and may sum to more
/// than the loop.
struct SimulationTimings {
  double render_s = 0;    ///< Renderer::render for event samples (draw + readback + remap)
  double draw_s = 0, readback_s = 0, remap_s = 0;  ///< its stages (all renders incl. frames)
  double events_s = 0;    ///< EventSimulator::addSample
  double sampling_s = 0;  ///< choosing the next sample time (flow bound)
  double frames_s = 0;    ///< APS frames (their renders included)
  double sink_s = 0;      ///< SimulationSink::onEvents / onFrame (e.g. writing events.txt)
  double wait_s = 0;      ///< event side waiting for the render side (render_ahead only)
  SimulationStageCpu cpu;  ///< CPU time per stage
  /// CPU time of the render loop's two sides (sums of their stages): the render side (sample
  /// times, rasterisation, read-back) and the event side (resolves, frame exposure, events,
  /// sink). With render_ahead they run in two threads, so the larger one bounds the wall time.
  double render_side_cpu_s = 0, event_side_cpu_s = 0;
  bool render_ahead = false;  ///< the render side ran in its own thread
};

struct SimulationOutput {
  Timestamp t0_ns = 0, t1_ns = 0;
  // imu, tracks and the streamed events and frames are as recorded (the scene's faults
  // applied, stamps on the recorded clock); imu_biases and groundtruth keep true time.
  std::vector<ImuSample> imu;
  std::vector<ImuGroundTruth> imu_biases;
  std::vector<GroundTruthRow> groundtruth;
  std::vector<SimLandmark> landmarks;
  std::vector<FeatureObservation> tracks;
  std::uint64_t num_events = 0, num_renders = 0, num_frames = 0;
  bool cancelled = false;
  double wall_s = 0;          ///< whole run
  double render_wall_s = 0;   ///< inside the render loop (renders + events + frames)
  SimulationTimings timings;  ///< breakdown of render_wall_s
  RendererBackend renderer_backend = RendererBackend::Auto;  ///< the one used (Auto: none)
  std::string renderer_info;  ///< Renderer::info() of the renderer used (empty: none)
};

class Simulator {
 public:
  /// Builds the trajectory (fits happen here) and, lazily in run(), the renderer.
  explicit Simulator(SceneConfig scene);
  Simulator(SceneConfig scene, std::shared_ptr<const Trajectory> trajectory);

  const SceneConfig& scene() const { return scene_; }
  const Trajectory& trajectory() const { return *traj_; }
  /// [t0, t1] that run() covers for these options (throws if longer than the trajectory).
  std::pair<Timestamp, Timestamp> timeRange(const SimulationOptions& options) const;

  SimulationOutput run(const SimulationOptions& options, SimulationSink* sink = nullptr);

 private:
  void renderLoop(Timestamp t0, Timestamp t1, const SimulationOptions& options,
                  SimulationSink* sink, SimulationOutput* out);
  SceneConfig scene_;
  std::shared_ptr<const Trajectory> traj_;
};

/// Writer API for tools: an APS frame as an 8-bit grey PNG (quantizeTo8Bit). Throws
/// std::runtime_error naming the path if it exists (unless overwrite) or cannot be written.
void writeFramePng(const std::string& path, const ImageF& image, bool overwrite = false);

}  // namespace gpeio::sim
