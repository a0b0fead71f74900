// Internal: per-feature state and one worker of the event tracker (features partitioned by id).
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "gpeio/frontend/event_tracker.h"

namespace gpeio::frontend::detail {

constexpr double kPi = 3.14159265358979323846;
/// Angle wrapped to [-pi, pi].
inline double wrapAngle(double a) { return std::remainder(a, 2 * kPi); }

struct BufferedEvent {
  Timestamp t_ns;
  std::int16_t x, y;
  std::int8_t p;
};

struct TrackedFeature {
  std::int64_t id = 0;
  std::shared_ptr<const GradientImage> tmpl;
  Eigen::Vector2d c_ref = Eigen::Vector2d::Zero();  ///< keypoint in the template frame
  Eigen::Vector2d c = Eigen::Vector2d::Zero();      ///< current position (image of c_ref)
  double theta = 0, phi = 0;
  bool bootstrapped = false;
  bool alive = true;
  Timestamp birth_t_ns = 0;
  Eigen::Vector2d birth_px = Eigen::Vector2d::Zero();  ///< detected corner (c_ref at birth)
  Timestamp anchor_t_ns = 0;                           ///< time of tmpl
  Timestamp last_obs_t_ns = 0;
  Eigen::Vector2d last_obs_c = Eigen::Vector2d::Zero();  ///< pixel of the last observation
  Eigen::Vector2d vel = Eigen::Vector2d::Zero();         ///< low-passed track velocity, px/s
  std::uint64_t n_obs = 0;                               ///< observations emitted
  bool first_resolved = false;  ///< the first solve was repeated on a flow-adapted batch
  // Frame verification (tracker_verify.cpp). The birth patch stays the reference (so a track
  // sliding across an occlusion boundary keeps losing NCC); tmpl/c_ref (the event template)
  // may be re-anchored to a later frame.
  std::shared_ptr<const GradientImage> birth_tmpl;        ///< birth frame (with L)
  FrameAlignTemplate falign;                             ///< cached birth patch
  Eigen::Matrix2d A_last = Eigen::Matrix2d::Identity();  ///< birth offset -> image offset
  double theta_last = 0;                                 ///< event theta when A_last was set
  int frames_passed = 0;                                 ///< frame checks it has passed
  float check_ncc = 0, check_quadrant_shift = 0, check_deformation = 0;  ///< of the last passed one
  Eigen::Matrix2d A_anchor = Eigen::Matrix2d::Identity();  ///< A when tmpl was anchored
  std::vector<BufferedEvent> ring;  ///< capacity batch_size
  size_t head = 0;                  ///< next write position
  size_t count = 0;
  int since_update = 0;
  int n_e = 5;
  float quality = 1;
  int cell_x0 = 0, cell_y0 = 0, cell_x1 = -1, cell_y1 = -1;  ///< registered grid range
  LinearPatchModel lin;  ///< cached template model (PatchSolver::Linearized)
  /// thresholdLagAlongFlow of lin at the flow angle of its first emitted update (NaN: not
  /// computed yet; cleared when lin is rebuilt)
  double lag = std::nan("");

  const BufferedEvent& newest(size_t i) const {  ///< i = 0 newest
    const size_t cap = ring.size();
    return ring[(head + cap - 1 - i) % cap];
  }
};

/// A lost track waiting for re-identification (ReidConfig): what reviving it needs.
struct BankedTrack {
  std::int64_t id = 0;
  Timestamp t_ns = 0;                                   ///< when it was lost
  Eigen::Vector2d c = Eigen::Vector2d::Zero();          ///< last position
  Eigen::Vector2d birth_px = Eigen::Vector2d::Zero();
  Timestamp birth_t_ns = 0;
  FrameAlignTemplate falign;  ///< its birth patch (a copy: the birth frame itself is not kept)
  Eigen::Matrix2d A_last = Eigen::Matrix2d::Identity();
  int frames_passed = 0;
  ReidStage stage = ReidStage::NotSearched;  ///< the furthest search step reached so far
};

struct PendingUpdate {
  std::uint64_t event_index;
  TrackUpdate u;
};

class TrackerWorker {
 public:
  TrackerWorker(int width, int height, const TrackerConfig& cfg);

  void addFeature(std::unique_ptr<TrackedFeature> f);
  /// Processes events [0, n) of the chunk; base = global index of events[0].
  void process(const Event* events, size_t n, std::uint64_t base);
  void kill(std::int64_t id, Timestamp t_ns);
  /// Frame verification of every alive feature (FrameVerifyConfig); frame: log image with L.
  /// Adds to the frame_* counts of `stats` and appends every check, in slot order.
  void verifyOnFrame(const std::shared_ptr<const GradientImage>& frame, Timestamp t_ns,
                     TrackerStats* stats, std::vector<FrameCheck>* checks);

  std::vector<PendingUpdate> updates;
  std::vector<LostFeature> lost;
  std::vector<BankedTrack> banked;  ///< lost tracks eligible for re-identification
  std::uint64_t patch_events = 0, n_updates = 0, evaluations = 0;

  template <typename F>
  void forEachAlive(F&& f) const {
    for (const auto& p : slots_)
      if (p && p->alive) f(*p);
  }
  size_t numAlive() const;
  size_t bufferedEvents() const;

 private:
  void regrid(int slot);
  void unregister(int slot);
  void remove(int slot, Timestamp t_ns, LossReason why);
  /// Returns true if the feature moved (needs regrid) or died.
  bool update(int slot, std::uint64_t event_index, Timestamp trigger_t);
  /// t_median: the time of the batch's median event (half of its events are older).
  int buildPatch(const TrackedFeature& f, int n, Timestamp* t_first, Timestamp* t_last,
                 Timestamp* t_median);
  /// The patch pixels around centre c that lie inside the image (PatchRect() if all do).
  PatchRect insideRect(const Eigen::Vector2d& c) const;

  int width_, height_, half_;
  TrackerConfig cfg_;
  int cell_px_, cells_x_, cells_y_;
  std::vector<std::vector<int>> cells_;
  std::vector<int> cell_of_x_, cell_of_y_;  ///< x / cell_px, (y / cell_px) * cells_x
  std::vector<std::unique_ptr<TrackedFeature>> slots_;
  struct Centre {
    double x = 0, y = 0;
  };
  std::vector<Centre> centre_;  ///< slots_[s]->c as of the last regrid (event routing)
  std::vector<int> free_slots_;
  std::vector<float> dE_;            ///< P*P, dense (buildPatch)
  std::vector<int> touched_;
  std::vector<float> hist_;          ///< polarity sum per pixel, (P+1)^2 (buildPatch)
};

/// Whether a patch centred at c, reaching `margin` px from its centre, leaves a width x height
/// image (pixel centres 0 .. width-1): the border test of the tracker, its frame check and
/// re-identification.
inline bool patchLeavesImage(const Eigen::Vector2d& c, double margin, int width, int height) {
  return c.x() < margin || c.y() < margin || c.x() > width - 1 - margin || c.y() > height - 1 - margin;
}

/// Initial batch size before the flow angle is known: d * (2/pi) * sum ||grad L|| / contrast.
int initialBatchSize(const TrackedFeature& f, int half, const TrackerConfig& cfg);

}  // namespace gpeio::frontend::detail
