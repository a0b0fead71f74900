// What leaves the sliding window, and when: the marginalization policy. The Marginalizer
// (marginalization.h) does the Schur algebra of whatever the policy chose.
//
// When the window holds more than window_knots knots, the oldest ones leave. The factors that
// touch a leaving knot k0 are the prior of the previous marginalization, the motion factors of
// [k0, k1] and the projection factors of observations inside [k0, k1]. Every landmark in the
// problem with an observation in a leaving interval is marginalized together with the knots,
// with ALL its observations: the vision information that ties the old trajectory to the
// current window is kept in the prior (without it the window's orientation would drift like the
// gyro alone). The prior therefore couples the knots that observed those landmarks, while the
// landmark block of the Hessian stays block-diagonal (each landmark is still eliminated on its
// own by the Schur step). Later observations of a marginalized feature start a new landmark.
// A landmark not in the problem (not triangulated yet) loses its observations of the leaving
// intervals, and is dropped when none is left. The alternatives measured and not adopted (an
// observation horizon, low-parallax landmarks kept out of or in the prior) are in
// reports/backend/what_did_not_work.md.
#pragma once

#include <cstdint>
#include <vector>

#include "gpeio/backend/window_types.h"

namespace gpeio::backend {

/// One marginalization: the oldest `knots` knots (and their intervals) leave.
struct MarginalizationPlan {
  int knots = 0;                     ///< oldest knots that leave (0: nothing to do)
  std::int64_t first_interval = 0;   ///< the leaving intervals are [first_interval, end_interval)
  std::int64_t end_interval = 0;
  std::vector<std::int64_t> into_prior;  ///< landmark keys eliminated into the prior (map order)
  std::vector<std::int64_t> dropped;     ///< landmark keys left without observations (map order)
  /// The observation lies in a leaving interval.
  bool leaves(const Observation& o) const {
    return o.interval >= first_interval && o.interval < end_interval;
  }
};

class MarginalizationPolicy {
 public:
  /// window_knots: the knots the window keeps (BackendConfig::window_knots).
  explicit MarginalizationPolicy(int window_knots) : window_knots_(window_knots) {}
  /// The plan for a window of `knots` knots whose oldest interval is first_interval, with the
  /// window's landmarks. At least one knot always stays.
  MarginalizationPlan plan(int knots, std::int64_t first_interval,
                           const LandmarkMap& landmarks) const;

 private:
  int window_knots_;
};

}  // namespace gpeio::backend
