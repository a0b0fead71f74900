// Helpers of the binary-recording tests: whole-file reads, byte surgery, error expectations.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "gpeio/core/io/recording.h"

namespace gpeio::test {

inline std::string readBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

inline std::string writeBytes(const std::string& path, const std::string& bytes) {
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

}  // namespace gpeio::test
