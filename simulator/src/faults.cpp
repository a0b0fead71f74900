// Recording faults applied to the recorded streams (see faults.h).
#include "gpeio/sim/faults.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace gpeio::sim {

namespace {

struct NamedType {
  FaultType type;
  const char* name;
};
constexpr NamedType kTypes[] = {
    {FaultType::ImuDropout, "imu_dropout"},     {FaultType::ImuDuplicate, "imu_duplicate"},
    {FaultType::ImuOutOfOrder, "imu_out_of_order"}, {FaultType::NanImu, "nan_imu"},
    {FaultType::TimeJump, "time_jump"},         {FaultType::EventBurst, "event_burst"},
    {FaultType::Blackout, "blackout"},          {FaultType::FrozenFrames, "frozen_frames"}};

/// Uniform in [0, 1) from the top 53 bits: the same on every standard library.
double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

/// [first, last) indices of the samples whose (true) stamp is inside the fault's window.
template <class T>
std::pair<size_t, size_t> windowRange(const std::vector<T>& v, const FaultConfig& f) {
  const auto lo = std::lower_bound(v.begin(), v.end(), f.start_ns,
                                   [](const T& s, Timestamp t) { return s.t_ns < t; });
  const auto hi = std::lower_bound(lo, v.end(), f.endNs(),
                                   [](const T& s, Timestamp t) { return s.t_ns < t; });
  return {size_t(lo - v.begin()), size_t(hi - v.begin())};
}

bool inBlackout(const std::vector<FaultConfig>& faults, Timestamp t) {
  for (const FaultConfig& f : faults)
    if (f.type == FaultType::Blackout && f.inWindow(t)) return true;
  return false;
}

}  // namespace

const char* faultTypeName(FaultType type) {
  for (const NamedType& n : kTypes)
    if (n.type == type) return n.name;
  return "unknown";
}

FaultType faultTypeFromName(const std::string& name) {
  std::string all;
  for (const NamedType& n : kTypes) {
    if (name == n.name) return n.type;
    all += std::string(all.empty() ? "" : ", ") + n.name;
  }
  throw std::invalid_argument("unknown fault type '" + name + "' (expected one of " + all + ")");
}

Timestamp recordedTime(const std::vector<FaultConfig>& faults, Timestamp t_ns) {
  Timestamp t = t_ns;
  for (const FaultConfig& f : faults)
    if (f.type == FaultType::TimeJump && t_ns >= f.start_ns) t += f.jump_ns;
  return t;
}

void checkFaultsInRange(const std::vector<FaultConfig>& faults, Timestamp t0, Timestamp t1,
                        const std::string& where) {
  for (size_t i = 0; i < faults.size(); ++i) {
    const FaultConfig& f = faults[i];
    if (f.start_ns < t0 || f.start_ns >= t1 || f.endNs() > t1) {
      std::ostringstream os;
      os << where << ": key 'faults[" << i << "]' (" << faultTypeName(f.type) << "): window ["
         << toSeconds(f.start_ns) << ", " << toSeconds(f.endNs())
         << ") s is not inside the simulated time [" << toSeconds(t0) << ", " << toSeconds(t1)
         << ") s";
      throw std::invalid_argument(os.str());
    }
  }
}

std::vector<ImuSample> applyImuFaults(const std::vector<FaultConfig>& faults,
                                      std::vector<ImuSample> imu) {
  if (faults.empty()) return imu;
  // The windows are on the true clock, so every fault sees true stamps; the jumps come last.
  for (const FaultConfig& f : faults) {
    if (f.type == FaultType::ImuDropout) {
      const auto [a, b] = windowRange(imu, f);
      imu.erase(imu.begin() + a, imu.begin() + b);
    } else if (f.type == FaultType::NanImu) {
      std::mt19937_64 rng(f.seed);
      const double nan = std::numeric_limits<double>::quiet_NaN();
      const auto [a, b] = windowRange(imu, f);
      for (size_t i = a; i < b; ++i)
        if (uniform01(rng) < f.probability) imu[i].accel = imu[i].gyro = Vec3::Constant(nan);
    }
  }
  for (const FaultConfig& f : faults) {
    if (f.type == FaultType::ImuDuplicate) {
      std::mt19937_64 rng(f.seed);
      const auto [a, b] = windowRange(imu, f);
      std::vector<ImuSample> out(imu.begin(), imu.begin() + a);
      out.reserve(imu.size() + (b - a));
      for (size_t i = a; i < b; ++i) {
        out.push_back(imu[i]);
        if (uniform01(rng) < f.probability) out.push_back(imu[i]);
      }
      out.insert(out.end(), imu.begin() + b, imu.end());
      imu.swap(out);
    }
  }
  // Swaps last among the reorderings, so the stream stays sorted for windowRange above.
  for (const FaultConfig& f : faults) {
    if (f.type == FaultType::ImuOutOfOrder) {
      std::mt19937_64 rng(f.seed);
      const auto [a, b] = windowRange(imu, f);
      for (size_t i = a; i + 1 < b;) {
        if (imu[i].t_ns != imu[i + 1].t_ns && uniform01(rng) < f.probability) {
          std::swap(imu[i], imu[i + 1]);
          i += 2;
        } else {
          ++i;
        }
      }
    }
  }
  for (ImuSample& s : imu) s.t_ns = recordedTime(faults, s.t_ns);
  return imu;
}

std::vector<FeatureObservation> applyTrackFaults(const std::vector<FaultConfig>& faults,
                                                 std::vector<FeatureObservation> tracks) {
  if (faults.empty()) return tracks;
  tracks.erase(std::remove_if(tracks.begin(), tracks.end(),
                              [&](const FeatureObservation& o) { return inBlackout(faults, o.t_ns); }),
               tracks.end());
  for (FeatureObservation& o : tracks) o.t_ns = recordedTime(faults, o.t_ns);
  return tracks;
}

EventFaults::EventFaults(const std::vector<FaultConfig>& faults, int width, int height)
    : faults_(faults), width_(width), height_(height) {
  for (const FaultConfig& f : faults_) {
    if (f.type != FaultType::EventBurst) continue;
    Burst b{&f, std::mt19937_64(f.seed), double(f.start_ns)};
    b.next_ns += -std::log1p(-uniform01(b.rng)) * 1e9 / f.rate_hz;
    bursts_.push_back(std::move(b));
  }
}

void EventFaults::apply(Timestamp t_from, Timestamp t_to, std::vector<Event>* batch) {
  if (faults_.empty()) return;
  extra_.clear();
  for (Burst& b : bursts_) {
    // Arrivals in (t_from, t_to] of the window: a Poisson process of rate_hz over the array.
    const double end = double(std::min(t_to, b.fault->endNs() - 1));
    while (b.next_ns <= end) {
      Event e;
      e.t_ns = static_cast<Timestamp>(std::ceil(b.next_ns));
      e.x = static_cast<std::uint16_t>(b.rng() % std::uint64_t(width_));
      e.y = static_cast<std::uint16_t>(b.rng() % std::uint64_t(height_));
      e.polarity = (b.rng() & 1) ? 1 : -1;
      if (e.t_ns > t_from && e.t_ns <= t_to) extra_.push_back(e);
      b.next_ns += -std::log1p(-uniform01(b.rng)) * 1e9 / b.fault->rate_hz;
    }
  }
  if (!extra_.empty()) {
    std::stable_sort(extra_.begin(), extra_.end(),
                     [](const Event& a, const Event& b) { return a.t_ns < b.t_ns; });
    merged_.clear();
    merged_.reserve(batch->size() + extra_.size());
    std::merge(batch->begin(), batch->end(), extra_.begin(), extra_.end(),
               std::back_inserter(merged_),
               [](const Event& a, const Event& b) { return a.t_ns < b.t_ns; });
    batch->swap(merged_);
  }
  batch->erase(std::remove_if(batch->begin(), batch->end(),
                              [&](const Event& e) { return inBlackout(faults_, e.t_ns); }),
               batch->end());
  for (Event& e : *batch) e.t_ns = recordedTime(faults_, e.t_ns);
}

void FrameFaults::apply(ApsFrame* frame) {
  if (faults_.empty()) return;
  bool frozen = false;
  for (const FaultConfig& f : faults_) frozen = frozen || (f.type == FaultType::FrozenFrames && f.inWindow(frame->t_ns));
  if (frozen && have_last_) frame->image = last_written_;
  if (inBlackout(faults_, frame->t_ns)) {
    std::fill(frame->image.data.begin(), frame->image.data.end(), 0.f);
  }
  last_written_ = frame->image;
  have_last_ = true;
  frame->t_ns = recordedTime(faults_, frame->t_ns);
}

std::string faultsTable(const std::vector<FaultConfig>& faults) {
  std::ostringstream os;
  os << "# gpeio faults v1: one injected fault a line. start_s, end_s: its window on the true "
        "(ground-truth) clock; recorded_start_s: the same instant on the clock of the recorded "
        "streams (imu.txt, events.txt, images.txt, tracks_ideal.txt), which every time_jump at "
        "or before it moves by its jump_s\n"
     << "# type start_s end_s recorded_start_s parameters\n";
  os.precision(12);
  for (const FaultConfig& f : faults) {
    os << faultTypeName(f.type) << ' ' << toSeconds(f.start_ns) << ' ' << toSeconds(f.endNs())
       << ' ' << toSeconds(recordedTime(faults, f.start_ns)) << ' ';
    switch (f.type) {
      case FaultType::ImuDuplicate:
      case FaultType::ImuOutOfOrder:
      case FaultType::NanImu:
        os << "probability=" << f.probability;
        break;
      case FaultType::TimeJump:
        os << "jump_s=" << toSeconds(f.jump_ns);
        break;
      case FaultType::EventBurst:
        os << "rate_hz=" << f.rate_hz;
        break;
      default:
        os << '-';
    }
    os << '\n';
  }
  return os.str();
}

}  // namespace gpeio::sim
