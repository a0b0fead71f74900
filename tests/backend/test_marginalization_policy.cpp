// The MarginalizationPolicy on its own: which knots, landmarks and observations leave a
// window of window_knots + k knots, given landmarks of various spans.
#include <algorithm>
#include <initializer_list>

#include "marginalization_policy.h"
#include <gtest/gtest.h>

namespace gpeio::backend {
namespace {

/// Adds landmark `key` with one observation in each of `intervals`.
void addLandmark(LandmarkMap& m, std::int64_t key, bool in_problem,
                 std::initializer_list<std::int64_t> intervals) {
  Landmark& l = m[key];
  l.id = key;
  l.feature_id = 100 + key;
  l.in_problem = in_problem;
  for (std::int64_t iv : intervals) {
    Observation o;
    o.interval = iv;
    l.obs.push_back(o);
  }
}

TEST(MarginalizationPolicy, AFullWindowKeepsEverything) {
  LandmarkMap lm;
  addLandmark(lm, 0, true, {7, 8});
  const MarginalizationPlan p = MarginalizationPolicy(10).plan(10, 7, lm);
  EXPECT_EQ(p.knots, 0);
  EXPECT_TRUE(p.into_prior.empty());
  EXPECT_TRUE(p.dropped.empty());
}

TEST(MarginalizationPolicy, TheOldestKnotTakesTheLandmarksItsIntervalObserved) {
  // Window of 10 + 1 knots, intervals 7..16: interval 7 leaves.
  LandmarkMap lm;
  addLandmark(lm, 0, true, {7, 9, 12});   // in the problem, seen in the leaving interval
  addLandmark(lm, 1, true, {8, 9});       // in the problem, not seen in it: stays
  addLandmark(lm, 2, false, {7});         // not triangulated, only seen in it: dropped
  addLandmark(lm, 3, false, {7, 7, 10});  // not triangulated, seen later too: stays
  addLandmark(lm, 4, true, {16});         // in the newest interval only: stays
  const MarginalizationPlan p = MarginalizationPolicy(10).plan(11, 7, lm);
  EXPECT_EQ(p.knots, 1);
  EXPECT_EQ(p.first_interval, 7);
  EXPECT_EQ(p.end_interval, 8);
  EXPECT_EQ(p.into_prior, (std::vector<std::int64_t>{0}));
  EXPECT_EQ(p.dropped, (std::vector<std::int64_t>{2}));
  // Landmark 3 keeps only its observation of interval 10.
  const auto& obs3 = lm.at(3).obs;
  EXPECT_EQ(std::count_if(obs3.begin(), obs3.end(), [&](const Observation& o) { return !p.leaves(o); }), 1);
}

TEST(MarginalizationPolicy, SeveralKnotsLeaveAtOnceAfterASkippedSolve) {
  // Window of 10 + 3 knots (solve_every_knots > 1), intervals 20..31: 20, 21 and 22 leave.
  LandmarkMap lm;
  addLandmark(lm, 5, true, {22, 23});      // seen in the last leaving interval: into the prior
  addLandmark(lm, 6, true, {23, 30});      // stays
  addLandmark(lm, 7, false, {20, 21, 22}); // dropped
  addLandmark(lm, 8, false, {21, 23});     // keeps interval 23
  const MarginalizationPlan p = MarginalizationPolicy(10).plan(13, 20, lm);
  EXPECT_EQ(p.knots, 3);
  EXPECT_EQ(p.end_interval, 23);
  EXPECT_EQ(p.into_prior, (std::vector<std::int64_t>{5}));
  EXPECT_EQ(p.dropped, (std::vector<std::int64_t>{7}));
}

TEST(MarginalizationPolicy, AtLeastOneKnotStays) {
  LandmarkMap lm;
  EXPECT_EQ(MarginalizationPolicy(3).plan(1, 0, lm).knots, 0);
  EXPECT_EQ(MarginalizationPolicy(3).plan(0, 0, lm).knots, 0);
  EXPECT_EQ(MarginalizationPolicy(3).plan(5, 0, lm).knots, 2);
}

}  // namespace
}  // namespace gpeio::backend
