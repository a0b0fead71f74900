// Event-camera (DVS) simulator: turns a sequence of linear-intensity images sampled at
// increasing times into events, ESIM-style (exact per-pixel linear interpolation of the
// log-intensity between samples) with optional v2e-style non-idealities.
//
// Model, per pixel i (all times in seconds inside the arithmetic, int64 ns in the API):
//   L(t)   = log(log_eps + I(t)), I in [0,1] linear irradiance (values > 1 are accepted);
//            between two samples L is linear in t.
//   y(t)   = L(t), or, with cutoff_hz > 0, the output of the photoreceptor low-pass
//            dy/dt = (L - y) / tau_i,  tau_i = 1 / (2 pi cutoff_hz * b(I)),
//            b(I) = (255 I + 20) / 275 (v2e's intensity-dependent bandwidth, b(1) = 1), solved
//            exactly for the piecewise-linear L over each sample interval (first-order hold),
//            with b taken at the newer sample; y is then linear between samples.
//   ref_i  = the pixel's memorised reference level; d = y - ref.
//   Events: an ON event when d reaches +C+_i, an OFF event when d reaches -C-_i; the event time
//            is where the linear d(t) hits that level, and the reference then moves by exactly
//            that threshold (d -> 0), so several crossings in one interval get distinct
//            interpolated times and integrating polarity x threshold rebuilds y (to within C).
//   Threshold mismatch: C+_i ~ N(C_pos, sigma_C), C-_i ~ N(C_neg, sigma_C), clamped >= min_C,
//            drawn ONCE per pixel at construction (fixed pattern, as v2e; unlike ESIM's
//            per-sample redraw). sigma_C_event > 0 additionally redraws the pixel's next
//            thresholds around C+-_i after every event of that pixel (never per sample, so the
//            statistics do not depend on the sampling rate).
//   Refractory period (refractory_ns > 0): after an event at t_e the pixel is held in reset
//            until t_e + refractory_ns: no event of any kind (threshold, leak, shot) is emitted
//            and the reference tracks the input, so at the end of the period the reference
//            equals y(t_e + refractory_ns) (the physical DVS pixel: the reset switch is
//            closed while the event is acknowledged). Changes during the period are lost.
//            This differs from ESIM, which drops the event but keeps advancing the
//            reference by C as if it had fired. The two agree when refractory_ns = 0.
//   Leak (leak_rate_hz > 0): the reference drifts down at leak_rate_i * C+_i per second
//            (v2e), so a static pixel emits ON events at leak_rate_i Hz. leak_rate_i =
//            leak_rate_hz * r_i / E[r], r_i = 10^(leak_rate_sigma_decades * N(0,1)) fixed per
//            pixel (normalised so the mean over pixels is leak_rate_hz). With
//            randomize_leak_phase, reset() starts each pixel at a random point of its leak
//            cycle (ref = y - U(0,1) C+_i) instead of all pixels in step. Leak events are
//            ordinary crossings: they move the reference. (v2e's extra per-frame 10 % jitter
//            of the leak rate is not modelled: it would make the result sampling-dependent.)
//   Shot noise (shot_noise_rate_hz > 0): a Poisson process of total rate
//            shot_noise_rate_hz x pixels over the whole array, independent of the sampling
//            (the process continues across addSample calls), each arrival at a uniformly
//            chosen pixel with polarity +1/-1 with probability 1/2. A shot event resets the
//            pixel's reference to the current y (as v2e) and starts a refractory period; it
//            is dropped if it falls inside one. Intensity dependence of the rate is not
//            modelled.
// Every random stream is a std::mt19937_64 derived from `seed` and a stream id (mismatch,
// per-event threshold, leak, shot). The fixed pattern (thresholds, leak rates) is drawn in
// the constructor; the temporal streams restart at every reset(), so reset + the same
// samples always give the same events.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "gpeio/core/image.h"
#include "gpeio/core/types.h"

namespace gpeio::sim {

struct EventSimConfig {
  double C_pos = 0.5;          ///< nominal ON contrast threshold (log units)
  double C_neg = 0.5;          ///< nominal OFF contrast threshold (log units, positive)
  double sigma_C = 0.03;       ///< per-pixel threshold mismatch (std dev), fixed per pixel
  double sigma_C_event = 0.0;  ///< per-crossing threshold noise (std dev), redrawn after events
  Timestamp refractory_ns = 0; ///< refractory period (see header comment for the semantics)
  double log_eps = 1e-3;       ///< L = log(log_eps + I)
  double leak_rate_hz = 0.1;   ///< mean background leak rate per pixel (ON events), 0 = off
  double shot_noise_rate_hz = 0.0;  ///< shot-noise rate per pixel (both polarities), 0 = off
  double cutoff_hz = 0.0;      ///< photoreceptor 3 dB cutoff at I = 1 (Hz), 0 = no low-pass
  std::uint64_t seed = 1;      ///< seeds every random stream of this simulator
  double min_C = 0.01;         ///< lower clamp of every drawn threshold
  double leak_rate_sigma_decades = 0.1;  ///< per-pixel leak-rate spread (log10 std dev)
  bool randomize_leak_phase = true;      ///< random initial leak phase per pixel (leak only)
};

/// Event-camera simulator for a width x height sensor. Not thread-safe; one instance per
/// camera. Typical use: reset(t0, I0) once, then addSample(t, I, &events) for increasing t.
class EventSimulator {
 public:
  /// Throws std::runtime_error naming the offending EventSimConfig field on bad settings,
  /// or on a size outside [1, 65535].
  EventSimulator(int width, int height, const EventSimConfig& config);

  /// Starts (or restarts) the simulation at time t with intensity image I: every pixel's
  /// reference is set from I (plus the random leak phase, if enabled), no events are made,
  /// the temporal noise streams restart from the seed. Throws on a size mismatch or on a
  /// negative / non-finite intensity.
  void reset(Timestamp t, const ImageF& intensity);

  /// Adds the sample I at time t > lastTime() and APPENDS the events in (lastTime(), t] to
  /// *out, sorted by time; equal times are in pixel order (y, then x), and one pixel's events
  /// in the order they happened. Throws (before changing any state) if reset() was not
  /// called, t <= lastTime(), the size differs, or an intensity is negative / non-finite.
  void addSample(Timestamp t, const ImageF& intensity, std::vector<Event>* out);

  int width() const { return width_; }
  int height() const { return height_; }
  const EventSimConfig& config() const { return config_; }
  bool initialized() const { return initialized_; }
  Timestamp lastTime() const { return t_last_; }
  /// Length of the last addSample interval (0 before the first one).
  Timestamp lastInterval() const { return last_dt_ns_; }
  /// max over pixels of |y(t) - y(t_prev)| / (t - t_prev) of the last addSample (1/s), the
  /// input of the adaptive-sampling rule (see sampling.h). 0 before the first addSample.
  double lastMaxLogRate() const { return last_max_log_rate_; }

  /// Fixed per-pixel thresholds (after mismatch), log units.
  double thresholdPos(int x, int y) const { return C_pos_[index(x, y)]; }
  double thresholdNeg(int x, int y) const { return C_neg_[index(x, y)]; }
  /// The pixel's leak rate in Hz (0 when leak is off).
  double leakRateHz(int x, int y) const;
  /// Current reference level and current (filtered) log-intensity y at lastTime().
  double referenceLevel(int x, int y) const { return ref_[index(x, y)]; }
  double logLevel(int x, int y) const { return y_[index(x, y)]; }

 private:
  struct RawEvent {
    Timestamp t_ns;
    std::uint32_t pixel;
    std::int8_t polarity;
  };
  struct Shot {
    std::uint32_t pixel;
    Timestamp t_ns;
    std::int8_t polarity;
  };

  std::size_t index(int x, int y) const;
  void validateImage(const ImageF& intensity, const char* what) const;
  void drawEventThresholds(std::size_t i);
  void generateShots(Timestamp t0, Timestamp t1);
  /// The per-pixel pass of addSample, specialised per enabled feature; returns max |dy|.
  template <bool kLowpass, bool kLeak, bool kRefractory, bool kEventNoise>
  double eventPass(const float* intensity, Timestamp t0, Timestamp t1);
  using EventPass = double (EventSimulator::*)(const float*, Timestamp, Timestamp);
  template <int kMode>
  static constexpr EventPass passFor();
  static const EventPass kEventPasses[16];
  /// Pixels per block of the event pass: its branch-free stage (log, low-pass, leak, the
  /// threshold test) runs over a block in vectorisable loops, then the few pixels of the block
  /// that may fire (or are in refractory, or get a shot) take the general path.
  static constexpr std::size_t kBlock = 512;
  /// Sorts raw_ by time (stable: ties stay in pixel order) and appends it to *out.
  void emitSorted(Timestamp t0, Timestamp t1, std::vector<Event>* out);
  /// Full event logic for one pixel over (t0, t1]: refractory, shots, leak, crossings.
  void processPixel(std::size_t i, double y0, double y1, Timestamp t0, Timestamp t1,
                    const Shot* shot, const Shot* shot_end);

  int width_ = 0;
  int height_ = 0;
  EventSimConfig config_;
  bool leak_on_ = false, shot_on_ = false, lowpass_on_ = false, refractory_on_ = false,
       event_noise_on_ = false;

  std::vector<float> C_pos_, C_neg_;          // fixed per-pixel thresholds
  std::vector<float> cur_C_pos_, cur_C_neg_;  // thresholds of the next crossing (event noise)
  std::vector<float> leak_slope_;             // reference drift, log units per second
  std::vector<double> ref_;                   // reference level
  std::vector<double> y_;                     // (filtered) log intensity at t_last_
  std::vector<float> u_;                      // unfiltered log intensity at t_last_ (low-pass)
  std::vector<Timestamp> blind_until_;        // end of the refractory period
  std::vector<std::uint8_t> blind_now_;       // blind_until_ > t_last_ (refractory only)

  std::mt19937_64 rng_event_threshold_, rng_leak_, rng_shot_;
  double next_shot_s_ = 0.0;  // seconds since t_reset_ of the next shot-noise arrival
  Timestamp next_shot_ns_ = 0;

  bool initialized_ = false;
  Timestamp t_reset_ = 0, t_last_ = 0, last_dt_ns_ = 0;
  double last_max_log_rate_ = 0.0;

  std::vector<Shot> shots_;     // scratch: shot arrivals of the current interval
  std::vector<RawEvent> raw_;   // scratch: events of the current interval
  std::vector<float> blk_log_;  // scratch (kBlock): log intensity of the block
  std::vector<double> blk_y1_;  // scratch (kBlock): new (filtered) log intensity of the block
  std::vector<double> blk_ref0_;  // scratch (kBlock): reference levels of the block at t0
  std::vector<std::uint8_t> blk_flag_;  // scratch (kBlock): pixel needs the general path
  std::vector<std::uint16_t> blk_flagged_;  // scratch (kBlock): indices of the flagged pixels
  std::vector<std::uint64_t> keys_, keys_tmp_;  // scratch: radix-sort keys
};

/// Result of benchmarkEventStep(). Wall times are inflated on a loaded machine; the thread
/// CPU times (CLOCK_THREAD_CPUTIME_ID) and the ratio to the baseline are the robust figures.
struct EventStepBenchmark {
  int width = 0, height = 0, samples = 0;
  double ms_per_sample = 0.0;               ///< EventSimulator::addSample, mean wall time
  double cpu_ms_per_sample = 0.0;           ///< same, thread CPU time
  double baseline_ms_per_sample = 0.0;      ///< one pass of log(eps + I) over the image, wall
  double baseline_cpu_ms_per_sample = 0.0;  ///< same, thread CPU time
  double events_per_sample = 0.0;
  double events_per_cpu_second = 0.0;       ///< events generated per CPU second of addSample
};

/// Times addSample on a synthetic moving smooth texture (a translating sum of sinusoids,
/// advancing 0.25 px per 1 ms sample), excluding the time spent making the images, and a
/// baseline pass (log of every pixel) in the same process so the ratio is machine-independent.
/// Single-threaded. Intended for `gpeio bench-sim` and tests/sim_events/bench_event_step.
EventStepBenchmark benchmarkEventStep(int width, int height, int samples,
                                      const EventSimConfig& config);

}  // namespace gpeio::sim
