// Recording faults (scene key `faults:`): what a real recording does wrong, applied to the
// recorded streams (imu.txt, events.txt, images, tracks_ideal.txt) and never to the ground
// truth. Each fault has a type, a window [start, start + duration) on the true clock and
// type-specific parameters (simulator/README.md section 8):
//   imu_dropout      no IMU samples in the window (50 ms to 2 s)
//   imu_duplicate    each sample in the window written twice (same stamp) with `probability`
//   imu_out_of_order consecutive pairs in the window written swapped with `probability`
//   nan_imu          each sample in the window written as NaN with `probability`
//   time_jump        every stamp of every stream at or after start is written jump_s later
//                    (no duration: the clock stays stepped; ground truth keeps true time)
//   event_burst      extra noise events at rate_hz (Poisson, uniform pixel and polarity)
//   blackout         no events, black frames and no ideal-track observations
//   frozen_frames    every frame in the window repeats the last frame written before it
// Randomness: each fault draws from its own std::mt19937_64 seeded by FaultConfig::seed
// (derived from the scene seed and the fault's index), and only for samples in its window, so
// nothing outside a window changes and appending a fault does not change the others' draws.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "gpeio/core/types.h"
#include "gpeio/sim/frame_sim.h"

namespace gpeio::sim {

enum class FaultType {
  ImuDropout,
  ImuDuplicate,
  ImuOutOfOrder,
  NanImu,
  TimeJump,
  EventBurst,
  Blackout,
  FrozenFrames
};

/// The scene-file name of a fault type ("imu_dropout", ...).
const char* faultTypeName(FaultType type);
/// Inverse of faultTypeName; throws std::invalid_argument listing the names.
FaultType faultTypeFromName(const std::string& name);

/// One entry of a scene's faults: list (times on the true, ground-truth clock).
struct FaultConfig {
  FaultType type = FaultType::ImuDropout;  ///< what goes wrong
  Timestamp start_ns = 0;      ///< true time the window starts
  Timestamp duration_ns = 0;   ///< window length (time_jump: 0, the step lasts to the end)
  double probability = 1.0;    ///< imu_duplicate / imu_out_of_order / nan_imu: chance per sample (pair)
  Timestamp jump_ns = 0;       ///< time_jump: added to every stamp at or after start_ns (> 0)
  double rate_hz = 0;          ///< event_burst: extra events per second over the whole array
  std::uint64_t seed = 1;      ///< this fault's random stream (applySeed derives it)

  Timestamp endNs() const { return start_ns + duration_ns; }
  bool inWindow(Timestamp t_ns) const { return t_ns >= start_ns && t_ns < endNs(); }
};

/// The recorded stamp of true time t_ns: t_ns plus every time_jump that started at or before it.
Timestamp recordedTime(const std::vector<FaultConfig>& faults, Timestamp t_ns);

/// Throws std::invalid_argument naming `where`, the fault's index and type if a fault starts
/// outside [t0, t1) or its window ends after t1.
void checkFaultsInRange(const std::vector<FaultConfig>& faults, Timestamp t0, Timestamp t1,
                        const std::string& where);

/// The IMU stream as recorded (dropouts removed, NaN, duplicates, swaps, time jumps).
std::vector<ImuSample> applyImuFaults(const std::vector<FaultConfig>& faults,
                                      std::vector<ImuSample> imu);

/// Ideal tracks as recorded: no observation during a blackout, stamps after a time jump moved.
std::vector<FeatureObservation> applyTrackFaults(const std::vector<FaultConfig>& faults,
                                                 std::vector<FeatureObservation> tracks);

/// The event stream's faults, applied batch by batch in time order.
class EventFaults {
 public:
  EventFaults(const std::vector<FaultConfig>& faults, int width, int height);
  /// batch holds the (sorted) events of (t_from, t_to]; adds burst events, removes those in a
  /// blackout, moves stamps after a time jump; the result stays sorted.
  void apply(Timestamp t_from, Timestamp t_to, std::vector<Event>* batch);

 private:
  struct Burst {
    const FaultConfig* fault;
    std::mt19937_64 rng;
    double next_ns;  // next arrival of the Poisson process (true time)
  };
  const std::vector<FaultConfig>& faults_;
  int width_, height_;
  std::vector<Burst> bursts_;
  std::vector<Event> extra_, merged_;
};

/// The frame stream's faults, applied frame by frame in time order.
class FrameFaults {
 public:
  explicit FrameFaults(const std::vector<FaultConfig>& faults) : faults_(faults) {}
  /// Freezes or blacks out the image and moves the stamp after a time jump.
  void apply(ApsFrame* frame);

 private:
  const std::vector<FaultConfig>& faults_;
  ImageF last_written_;  // image of the previous frame as written
  bool have_last_ = false;
};

/// faults.txt: one fault a line with its true and recorded start (see simulator/README.md).
std::string faultsTable(const std::vector<FaultConfig>& faults);

}  // namespace gpeio::sim
