// The estimator's id memories (first-observation drop, gated observations per track) on their
// own: bounded on a long run of fresh ids, while every id heard within the memory is kept.
#include <cstdint>
#include <unordered_map>

#include "silent_ids.h"
#include <gtest/gtest.h>

namespace gpeio::backend {
namespace {

struct Gated {
  int gated = 0;
  Timestamp last_t_ns = 0;
};

// A front-end's ids: a fresh one every 10 ms, each gated twice (at birth and 50 ms later), then
// silent for good; the map is pruned after every gating, as after each solve.
TEST(SilentIds, TheGatedCountsStayBoundedOnALongRunAndKeepEveryRecentId) {
  std::unordered_map<std::int64_t, Gated> ids;
  const Timestamp dt = 10'000'000, memory = 60'000'000'000;
  const std::size_t min_prune = 1 << 14;
  std::size_t prune_at = min_prune, most = 0;
  const std::int64_t n = 200'000;  // 2000 s
  const auto gate = [&](std::int64_t id, Timestamp t) {
    Gated& g = ids[id];
    ++g.gated;
    g.last_t_ns = t;
    forgetSilentIds(ids, t, memory, min_prune, &prune_at, [](const Gated& x) { return x.last_t_ns; });
    most = std::max(most, ids.size());
  };
  for (std::int64_t k = 0; k < n; ++k) {
    gate(k, k * dt);
    if (k >= 5) gate(k - 5, k * dt);
  }
  const std::size_t in_memory = std::size_t(memory / dt);  // 6000 ids heard within 60 s
  EXPECT_LE(most, 2 * std::max(min_prune, in_memory) + 1);
  EXPECT_LT(most, std::size_t(n) / 10) << "the memory grew with the run";
  const Timestamp now = (n - 1) * dt;
  for (std::int64_t k = n - 1; k >= 0 && now - k * dt <= memory - 5 * dt; --k) {
    const auto it = ids.find(k);
    ASSERT_NE(it, ids.end()) << "id " << k << " was gated within the memory";
    EXPECT_EQ(it->second.gated, k >= n - 5 ? 1 : 2) << "id " << k;
  }
  EXPECT_EQ(ids.count(0), 0u) << "an id silent for 2000 s is forgotten";
}

TEST(SilentIds, NothingIsForgottenBelowThePruningSize) {
  std::unordered_map<std::int64_t, Timestamp> ids;
  std::size_t prune_at = 100;
  for (std::int64_t k = 0; k < 100; ++k) ids[k] = 0;
  forgetSilentIds(ids, 1'000'000'000'000, 1, 100, &prune_at, [](Timestamp t) { return t; });
  EXPECT_EQ(ids.size(), 100u);
  ids[100] = 1'000'000'000'000;
  forgetSilentIds(ids, 1'000'000'000'000, 1, 100, &prune_at, [](Timestamp t) { return t; });
  EXPECT_EQ(ids.size(), 1u) << "past the pruning size the silent ids go, the fresh one stays";
  EXPECT_EQ(prune_at, 100u) << "the next pruning waits for at least min_prune ids";
}

}  // namespace
}  // namespace gpeio::backend
