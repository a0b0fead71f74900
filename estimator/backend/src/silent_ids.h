// The feature ids the estimator remembers (first-observation drop, gated observations per
// track), kept bounded on a long run.
#pragma once

#include <algorithm>
#include <cstddef>
#include <iterator>

#include "gpeio/core/types.h"

namespace gpeio::backend {

/// Once `ids` holds more than *prune_at entries, forgets those silent for more than memory_ns
/// before now_ns (last_t_ns of the mapped value) and sets the next pruning size to twice the
/// ids left, at least min_prune, so the work per call stays amortised constant.
template <class Map, class LastT>
void forgetSilentIds(Map& ids, Timestamp now_ns, Timestamp memory_ns, std::size_t min_prune,
                     std::size_t* prune_at, LastT last_t_ns) {
  if (ids.size() <= *prune_at) return;
  for (auto it = ids.begin(); it != ids.end();)
    it = now_ns - last_t_ns(it->second) > memory_ns ? ids.erase(it) : std::next(it);
  *prune_at = std::max(min_prune, 2 * ids.size());
}

}  // namespace gpeio::backend
