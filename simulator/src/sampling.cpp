// Adaptive sampling helpers: see gpeio/sim/sampling.h.
#include "gpeio/sim/sampling.h"

#include "event_sim_math.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gpeio::sim {
namespace {

[[noreturn]] void fail(const std::string& msg) {
  throw std::runtime_error("adaptive sampling: " + msg);
}

}  // namespace

ImageF toLogImage(const ImageF& intensity, double log_eps) {
  if (!(log_eps > 0.0) || !std::isfinite(log_eps)) fail("toLogImage: log_eps must be > 0");
  ImageF out(intensity.width, intensity.height);
  const float eps = float(log_eps);
  for (std::size_t i = 0; i < intensity.data.size(); ++i) {
    const float v = intensity.data[i];
    if (!(v >= 0.f) || !std::isfinite(v)) {
      std::ostringstream os;
      os << "toLogImage: intensity " << v << " at index " << i << " (must be finite and >= 0)";
      fail(os.str());
    }
    out.data[i] = event_math::fastLog(eps + v);  // the event simulator's log
  }
  return out;
}

double maxAbsLogRate(const ImageF& log_prev, Timestamp t_prev, const ImageF& log_last,
                     Timestamp t_last) {
  if (log_prev.empty() || log_prev.width != log_last.width ||
      log_prev.height != log_last.height || log_prev.data.size() != log_last.data.size()) {
    std::ostringstream os;
    os << "maxAbsLogRate: images " << log_prev.width << "x" << log_prev.height << " and "
       << log_last.width << "x" << log_last.height << " must be equal and non-empty";
    fail(os.str());
  }
  if (t_last <= t_prev) fail("maxAbsLogRate: t_last must be after t_prev");
  float m = 0.f;
  for (std::size_t i = 0; i < log_prev.data.size(); ++i) {
    m = std::max(m, std::abs(log_last.data[i] - log_prev.data[i]));
  }
  return double(m) / (double(t_last - t_prev) * 1e-9);
}

Timestamp proposeSampleInterval(double max_log_rate_per_s, double max_flow_px_per_s,
                                double contrast_threshold, const AdaptiveSamplingConfig& config,
                                Timestamp last_dt_ns) {
  if (!(max_log_rate_per_s >= 0.0) || !std::isfinite(max_log_rate_per_s))
    fail("max_log_rate_per_s must be finite and >= 0");
  if (!(max_flow_px_per_s >= 0.0) || !std::isfinite(max_flow_px_per_s))
    fail("max_flow_px_per_s must be finite and >= 0");
  if (!(contrast_threshold > 0.0)) fail("contrast_threshold must be > 0");
  if (config.min_dt_ns < 1 || config.max_dt_ns < config.min_dt_ns)
    fail("AdaptiveSamplingConfig needs 1 <= min_dt_ns <= max_dt_ns");

  double dt_s = double(config.max_dt_ns) * 1e-9;
  if (config.max_log_change > 0.0 && max_log_rate_per_s > 0.0) {
    dt_s = std::min(dt_s, config.max_log_change * contrast_threshold / max_log_rate_per_s);
  }
  if (config.max_pixel_flow > 0.0 && max_flow_px_per_s > 0.0) {
    dt_s = std::min(dt_s, config.max_pixel_flow / max_flow_px_per_s);
  }
  if (config.max_growth > 0.0 && last_dt_ns > 0) {
    dt_s = std::min(dt_s, config.max_growth * double(last_dt_ns) * 1e-9);
  }
  const Timestamp dt = Timestamp(std::floor(dt_s * 1e9));
  return std::clamp(dt, config.min_dt_ns, config.max_dt_ns);
}

Timestamp nextSampleTime(const ImageF& log_prev, Timestamp t_prev, const ImageF& log_last,
                         Timestamp t_last, double contrast_threshold, double max_flow_px_per_s,
                         const AdaptiveSamplingConfig& config) {
  const double rate = maxAbsLogRate(log_prev, t_prev, log_last, t_last);
  return t_last + proposeSampleInterval(rate, max_flow_px_per_s, contrast_threshold, config,
                                        t_last - t_prev);
}

}  // namespace gpeio::sim
