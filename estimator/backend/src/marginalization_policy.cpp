#include "marginalization_policy.h"

#include <algorithm>

namespace gpeio::backend {

MarginalizationPlan MarginalizationPolicy::plan(int knots, std::int64_t first_interval,
                                                const LandmarkMap& landmarks) const {
  MarginalizationPlan p;
  p.knots = std::max(0, std::min(knots - window_knots_, knots - 1));
  if (p.knots == 0) return p;
  p.first_interval = first_interval;
  p.end_interval = first_interval + p.knots;
  const auto leaves = [&p](const Observation& o) { return p.leaves(o); };
  for (const auto& [key, l] : landmarks) {
    if (l.in_problem && std::any_of(l.obs.begin(), l.obs.end(), leaves))
      p.into_prior.push_back(key);
    else if (std::all_of(l.obs.begin(), l.obs.end(), leaves))
      p.dropped.push_back(key);
  }
  return p;
}

}  // namespace gpeio::backend
