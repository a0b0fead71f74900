// The dataset binding of in-process runs (see simulated_dataset.h).
#include <filesystem>
#include <map>
#include <mutex>

#include "gpeio/harness/simulated_dataset.h"

namespace gpeio::harness {

namespace {

std::mutex g_bound_mutex;
std::map<std::string, std::shared_ptr<const io::DatasetSource>> g_bound;  // absolute path -> source

namespace fs = std::filesystem;

std::string boundKey(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

}  // namespace

#if GPEIO_HAVE_PIPELINE
void bindDataset(const std::string& path, std::shared_ptr<const io::DatasetSource> source) {
  std::lock_guard<std::mutex> lk(g_bound_mutex);
  g_bound[boundKey(path)] = std::move(source);
}

std::shared_ptr<const io::DatasetSource> takeBoundDataset(const std::string& path) {
  std::lock_guard<std::mutex> lk(g_bound_mutex);
  const auto it = g_bound.find(boundKey(path));
  if (it == g_bound.end()) return nullptr;
  std::shared_ptr<const io::DatasetSource> source = std::move(it->second);
  g_bound.erase(it);
  return source;
}
#endif

}  // namespace gpeio::harness
