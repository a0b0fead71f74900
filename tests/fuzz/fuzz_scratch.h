// Scratch paths of the fuzz targets (their readers take a path, not bytes): one per process
// and name in the temporary folder, gpeio_fuzz_<pid>_<name>, removed with the object that
// owns it (a static of the target, so at exit, libFuzzer's too). A process that did not get
// to exit (a crash, a kill) leaves its paths behind: the next scratch path made removes
// those whose process no longer runs.
#pragma once

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace gpeio::fuzz {

inline constexpr char kScratchPrefix[] = "gpeio_fuzz_";

/// Removes the scratch paths of processes that no longer run (not this one's, nor a live one's).
inline void removeStaleScratch() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string prefix = kScratchPrefix;
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (end == name.c_str() + prefix.size() || *end != '_' || pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) fs::remove_all(e.path(), ec);
  }
}

class ScratchPath {
 public:
  /// name: what follows gpeio_fuzz_<pid>_ (e.g. "io.aedat4"); nothing is created.
  explicit ScratchPath(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              (kScratchPrefix + std::to_string(::getpid()) + "_" + name)) {
    static const bool swept = (removeStaleScratch(), true);
    (void)swept;
  }
  ~ScratchPath() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchPath(const ScratchPath&) = delete;
  ScratchPath& operator=(const ScratchPath&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace gpeio::fuzz
