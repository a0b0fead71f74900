// Helpers of the binary-recording tests: whole-file reads, byte surgery, error expectations.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "gpeio/core/io/recording.h"
#include "gpeio/core/types.h"

namespace gpeio::test {

inline std::string readBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

inline std::string writeBytes(const std::string& path, const std::string& bytes) {
  std::remove(path.c_str());  // a new file: truncating one in place is slow on some file systems
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << bytes;
  return path;
}

inline std::int32_t int32At(const std::string& b, std::size_t off) {
  std::int32_t v;
  std::memcpy(&v, b.data() + off, 4);
  return v;
}

inline void putInt32(std::string& b, std::size_t off, std::int32_t v) { std::memcpy(&b[off], &v, 4); }

/// Runs fn; true if it returned, false if it threw a RecordError naming `file` whose record
/// contains `record_needle`. Any other exception fails the test.
inline bool returnsOrRecordError(const std::function<void()>& fn, const std::string& file,
                                 const std::string& record_needle = "") {
  try {
    fn();
    return true;
  } catch (const io::RecordError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_NE(e.record().find(record_needle), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(file + ": ", 0), 0u) << e.what();
    return false;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected exception: " << e.what();
    return false;
  }
}

/// Everything a recording reader (Aedat4Reader, RosbagReader) gives, one reader per kind.
struct RecordingContents {
  std::vector<Event> events;
  std::vector<ImuSample> imu;
  std::vector<io::RecordedFrame> frames;
};

template <class Reader>
RecordingContents readRecording(const std::string& path, std::size_t event_batch = 4096) {
  RecordingContents all;
  {
    Reader r(path);
    std::vector<Event> b;
    while (r.nextEvents(b, event_batch)) all.events.insert(all.events.end(), b.begin(), b.end());
  }
  {
    Reader r(path);
    std::vector<ImuSample> b;
    while (r.nextImu(b, 7)) all.imu.insert(all.imu.end(), b.begin(), b.end());
  }
  Reader r(path);
  io::RecordedFrame f;
  while (r.nextFrame(f)) all.frames.push_back(f);
  return all;
}

/// Reads copies of `bytes` with the byte at each of `at` flipped (written to `path`); returns
/// how many gave a RecordError naming `path` (anything else fails the test).
template <class Reader>
std::size_t flippedByteErrors(const std::string& bytes, const std::vector<std::size_t>& at,
                              const std::string& path) {
  std::size_t errors = 0;
  for (std::size_t i : at) {
    SCOPED_TRACE(i);
    std::string b = bytes;
    b[i] = static_cast<char>(b[i] ^ 0x5a);
    writeBytes(path, b);
    errors += !returnsOrRecordError([&] { readRecording<Reader>(path); }, path);
  }
  return errors;
}

}  // namespace gpeio::test
