// See frontend_stream.h.
#include "frontend_stream.h"

#if GPEIO_HAVE_FRONTEND
#include <time.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "gpeio/frontend/image_io.h"

namespace gpeio::tools {

namespace {
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
}  // namespace

FrontendStreamStats streamFrontend(const io::EcdFolder& folder, const CameraModel& camera,
                                   const frontend::PipelineConfig& cfg, Timestamp t_end_ns,
                                   const std::atomic<bool>& stop, const ObservationSink& sink) {
  namespace fs = std::filesystem;
  if (folder.images.empty())
    throw std::runtime_error(
        (fs::path(folder.root) / "images.txt").string() +
        ": missing; the front-end needs intensity frames for corner detection (give --tracks "
        "to run the back-end on a feature-track file instead)");
  const auto stamps = io::readEcdImages(folder.images, true);
  if (stamps.empty()) throw std::runtime_error(folder.images + ": no frames listed");
  const fs::path root(folder.root);
  const double cpu0 = threadCpuSeconds();
  FrontendStreamStats st;
  frontend::Pipeline fe(camera, cfg);
  io::EventReaderConfig rc;
  rc.batch_size = 10000;
  rc.width = camera.width;
  rc.height = camera.height;
  io::EventReader reader(folder.events, rc);

  std::vector<FeatureObservation> pending;
  auto deliver = [&](Timestamp bound) {
    auto obs = fe.takeObservations();
    pending.insert(pending.end(), obs.begin(), obs.end());
    auto mid = std::partition(pending.begin(), pending.end(),
                              [&](const FeatureObservation& o) { return o.t_ns < bound; });
    std::vector<FeatureObservation> ready(pending.begin(), mid);
    pending.erase(pending.begin(), mid);
    std::stable_sort(ready.begin(), ready.end(), [](const auto& a, const auto& b) {
      return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.feature_id < b.feature_id;
    });
    st.observations += ready.size();
    sink(std::move(ready), bound);
  };
  auto timed = [&](auto&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    st.busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

  std::size_t next_frame = 0;
  std::vector<Event> batch;
  bool done = false;
  while (!done && !stop.load() && reader.next(batch)) {
    std::size_t a = 0;
    if (st.events == 0 && !batch.empty()) st.t_first_ns = batch.front().t_ns;
    while (a < batch.size()) {
      if (batch[a].t_ns >= t_end_ns) {
        done = true;
        break;
      }
      const Timestamp tf = next_frame < stamps.size() ? stamps[next_frame].t_ns
                                                      : std::numeric_limits<Timestamp>::max();
      std::size_t b = a;
      while (b < batch.size() && batch[b].t_ns < tf && batch[b].t_ns < t_end_ns) ++b;
      if (b > a) {
        timed([&] { fe.addEvents(batch.data() + a, b - a); });
        st.events += b - a;
        st.t_last_ns = batch[b - 1].t_ns;
        a = b;
      }
      if (a < batch.size() && batch[a].t_ns >= tf && tf < t_end_ns) {
        const ImageF img = frontend::readIntensityImage((root / stamps[next_frame].path).string());
        timed([&] { fe.addFrame(tf, img); });
        ++next_frame;
        ++st.frames;
      }
    }
    deliver(fe.outputTimeBound());
  }
  timed([&] { fe.finish(); });
  deliver(std::numeric_limits<Timestamp>::max());
  st.cpu_s = threadCpuSeconds() - cpu0;
  return st;
}

}  // namespace gpeio::tools
#endif
