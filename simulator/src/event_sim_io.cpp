// EventSimulator's input validation and output ordering (see gpeio/sim/event_sim.h):
// validateImage (before any state changes) and emitSorted (the time-sorted event batch).
#include <algorithm>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "gpeio/sim/event_sim.h"

namespace gpeio::sim {
namespace {

[[noreturn]] void fail(const std::string& msg) {
  throw std::runtime_error("EventSimulator: " + msg);
}

}  // namespace

void EventSimulator::validateImage(const ImageF& intensity, const char* what) const {
  if (intensity.width != width_ || intensity.height != height_ ||
      intensity.data.size() != std::size_t(width_) * std::size_t(height_)) {
    std::ostringstream os;
    os << what << ": image is " << intensity.width << "x" << intensity.height << " ("
       << intensity.data.size() << " values), sensor is " << width_ << "x" << height_;
    fail(os.str());
  }
  const float* p = intensity.data.data();
  const std::size_t n = intensity.data.size();
  // Finite and >= 0 (NaN fails) on the bits: +0 .. FLT_MAX are the patterns below
  // 0x7F800000, plus -0 (0x80000000). Integer tests keep the loop vectorised.
  std::uint32_t bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t b;
    std::memcpy(&b, p + i, sizeof b);
    bad |= std::uint32_t(b >= 0x7F800000u) & std::uint32_t(b != 0x80000000u);
  }
  const bool ok = bad == 0;
  if (!ok) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!(p[i] >= 0.f && p[i] <= std::numeric_limits<float>::max())) {
        std::ostringstream os;
        os << what << ": intensity at pixel (" << i % std::size_t(width_) << ", "
           << i / std::size_t(width_) << ") is " << p[i] << " (must be finite and >= 0)";
        fail(os.str());
      }
    }
  }
}

void EventSimulator::emitSorted(Timestamp t0, Timestamp t1, std::vector<Event>* out) {
  // Order: time, then generation order, which is pixel index (y * width + x) and, within a
  // pixel, crossing order. For intervals below 2^32 ns this is a stable LSD radix sort on the
  // time offset (11-bit digits: 2 passes for a 1 ms interval) of keys (t - t0) << 32 | j.
  const std::uint32_t w = std::uint32_t(width_);
  const std::size_t m = raw_.size();
  const std::size_t base = out->size();
  out->resize(base + m);
  Event* dst = out->data() + base;
  const auto toEvent = [w](const RawEvent& e) {
    return Event{e.t_ns, std::uint16_t(e.pixel % w), std::uint16_t(e.pixel / w), e.polarity};
  };
  if (t1 - t0 >= (Timestamp(1) << 32)) {
    std::stable_sort(raw_.begin(), raw_.end(),
                     [](const RawEvent& a, const RawEvent& b) { return a.t_ns < b.t_ns; });
    for (std::size_t j = 0; j < m; ++j) dst[j] = toEvent(raw_[j]);
    return;
  }
  keys_.resize(m);
  keys_tmp_.resize(m);
  for (std::size_t j = 0; j < m; ++j) keys_[j] = (std::uint64_t(raw_[j].t_ns - t0) << 32) | j;
  int bits = 1;
  while (bits < 32 && (std::uint64_t(t1 - t0) >> bits) != 0) ++bits;
  constexpr int kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t(1) << kDigit;
  std::size_t count[kBuckets];
  for (int shift = 32; shift < 32 + bits; shift += kDigit) {
    std::fill(count, count + kBuckets, std::size_t(0));
    for (std::size_t j = 0; j < m; ++j) ++count[(keys_[j] >> shift) & (kBuckets - 1)];
    std::size_t sum = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
      const std::size_t c = count[b];
      count[b] = sum;
      sum += c;
    }
    for (std::size_t j = 0; j < m; ++j) keys_tmp_[count[(keys_[j] >> shift) & (kBuckets - 1)]++] = keys_[j];
    keys_.swap(keys_tmp_);
  }
  for (std::size_t j = 0; j < m; ++j) dst[j] = toEvent(raw_[keys_[j] & 0xFFFFFFFFu]);
}

}  // namespace gpeio::sim
