// Checked output files (see gpeio/core/io/output_file.h).
#include "gpeio/core/io/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <streambuf>
#include <vector>

namespace gpeio::io {

OutputError::OutputError(const std::string& path, const std::string& step, int err)
    : std::runtime_error(path + ": " + step + " failed: " + std::strerror(err)),
      path_(path),
      err_(err) {}

namespace {

/// True when GPEIO_TEST_FULL_DISK names this file (see the header).
bool faultHookMatches(const std::string& path) {
  const char* env = std::getenv("GPEIO_TEST_FULL_DISK");
  if (!env || !*env) return false;
  const std::string name = std::filesystem::path(path).filename().string();
  std::string_view list(env);
  while (!list.empty()) {
    const auto comma = list.find(',');
    const std::string_view item = list.substr(0, comma);
    if (item == "*" || item == name) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

void writeAll(int fd, const char* p, std::size_t n, const std::string& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw OutputError(path, "write", errno);
    }
    if (w == 0) throw OutputError(path, "write", EIO);
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

}  // namespace

/// A fixed buffer in front of the file descriptor; a failed write throws OutputError, which
/// the ostream (exceptions(badbit)) passes on unchanged.
class OutputFile::Buffer : public std::streambuf {
 public:
  Buffer(int fd, const std::string& path) : fd_(fd), path_(path), buf_(1 << 16) {
    setp(buf_.data(), buf_.data() + buf_.size());
  }
  void flushAll() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    setp(buf_.data(), buf_.data() + buf_.size());  // dropped even on failure: no retry loop
    writeAll(fd_, buf_.data(), n, path_);
  }

 protected:
  int_type overflow(int_type c) override {
    flushAll();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    const auto room = epptr() - pptr();
    if (n <= room) {
      std::memcpy(pptr(), s, static_cast<std::size_t>(n));
      pbump(static_cast<int>(n));
      return n;
    }
    flushAll();
    if (n >= static_cast<std::streamsize>(buf_.size())) {
      writeAll(fd_, s, static_cast<std::size_t>(n), path_);
    } else {
      std::memcpy(pptr(), s, static_cast<std::size_t>(n));
      pbump(static_cast<int>(n));
    }
    return n;
  }
  int sync() override {
    flushAll();
    return 0;
  }

 private:
  int fd_;
  const std::string& path_;
  std::vector<char> buf_;
};

OutputFile::OutputFile(std::string path, Mode mode) : path_(std::move(path)), mode_(mode) {
  fault_ = faultHookMatches(path_);
  if (mode_ == Mode::Append) {
    fd_ = fault_ ? ::open("/dev/full", O_WRONLY | O_CLOEXEC)
                 : ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputError(path_, "open for appending", errno);
    struct stat st {};
    if (!fault_ && ::fstat(fd_, &st) == 0) append_start_ = st.st_size;
  } else {
    if (mode_ == Mode::Create && std::filesystem::exists(path_))
      throw std::runtime_error(path_ + ": exists (refusing to overwrite; pass overwrite=true)");
    partial_ = path_ + ".partial";
    fd_ = fault_ ? ::open("/dev/full", O_WRONLY | O_CLOEXEC)
                 : ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputError(path_, "create " + partial_, errno);
  }
  buf_ = std::make_unique<Buffer>(fd_, path_);
  os_ = std::make_unique<std::ostream>(buf_.get());
  os_->exceptions(std::ios::badbit);
}

OutputFile::~OutputFile() {
  if (!committed_) abandon();
}

void OutputFile::abandon() noexcept {
  if (fd_ < 0) return;
  if (mode_ == Mode::Append && !fault_) {
    [[maybe_unused]] const int r = ::ftruncate(fd_, append_start_);  // best effort
  }
  ::close(fd_);
  fd_ = -1;
  if (mode_ != Mode::Append && !fault_) ::unlink(partial_.c_str());
}

void OutputFile::write(std::string_view bytes) {
  if (fd_ < 0) throw std::logic_error(path_ + ": write after commit or a failed commit");
  buf_->sputn(bytes.data(), static_cast<std::streamsize>(bytes.size()));  // throws on failure
}

void OutputFile::commit() {
  if (fd_ < 0) throw std::logic_error(path_ + ": commit after commit or a failed commit");
  try {
    buf_->flushAll();
    if (mode_ == Mode::Append && ::fsync(fd_) != 0) throw OutputError(path_, "fsync", errno);
    // /dev/full accepts an empty flush; a full disk would still refuse the new file
    if (fault_) throw OutputError(path_, "write", ENOSPC);
  } catch (...) {
    abandon();
    throw;
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    if (mode_ != Mode::Append) ::unlink(partial_.c_str());
    throw OutputError(path_, "close", err);
  }
  if (mode_ != Mode::Append && ::rename(partial_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(partial_.c_str());
    throw OutputError(path_, "rename from " + partial_, err);
  }
  committed_ = true;
}

void OutputFile::closeAsPartial() {
  if (mode_ == Mode::Append) throw std::logic_error(path_ + ": closeAsPartial on an append");
  if (fd_ < 0) throw std::logic_error(path_ + ": closeAsPartial after commit or a failure");
  try {
    buf_->flushAll();
  } catch (...) {
    abandon();
    throw;
  }
  const int fd = fd_;
  fd_ = -1;
  committed_ = true;  // nothing left for the destructor to remove
  if (::close(fd) != 0) throw OutputError(path_, "close", errno);
}

void commitDirectory(const std::string& partial, const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::exists(dir)) {
    if (::rename(partial.c_str(), dir.c_str()) != 0) throw OutputError(dir, "rename from " + partial, errno);
    return;
  }
  if (::renameat2(AT_FDCWD, partial.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(partial);  // now the previous folder
    return;
  }
  // file systems without RENAME_EXCHANGE: the old folder goes aside first
  const std::string aside = dir + ".replaced";
  fs::remove_all(aside);
  if (::rename(dir.c_str(), aside.c_str()) != 0) throw OutputError(dir, "rename to " + aside, errno);
  if (::rename(partial.c_str(), dir.c_str()) != 0) throw OutputError(dir, "rename from " + partial, errno);
  fs::remove_all(aside);
}

void writeTextFile(const std::string& path, std::string_view text, OutputFile::Mode mode) {
  OutputFile f(path, mode);
  f.write(text);
  f.commit();
}

}  // namespace gpeio::io
