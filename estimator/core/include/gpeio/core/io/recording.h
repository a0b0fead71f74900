// Types shared by the binary recording readers (AEDAT4, ROS1 bag), namespace gpeio::io.
// Both readers hand out the project's Event / ImuSample (int64 ns, SI units) and the frame
// below, and report bad input as RecordError naming the file, the record and its byte offset.
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpeio/core/types.h"

namespace gpeio::io {

/// Malformed binary input: "<file>: <record> at byte <offset>: <message>".
class RecordError : public std::runtime_error {
 public:
  RecordError(const std::string& file, const std::string& record, std::int64_t offset,
              const std::string& message);
  const std::string& file() const { return file_; }
  const std::string& record() const { return record_; }  ///< e.g. "packet 5", "header"
  std::int64_t offset() const { return offset_; }         ///< byte offset in the file, -1 unknown
  const std::string& message() const { return message_; }

 private:
  std::string file_, record_, message_;
  std::int64_t offset_;
};

/// One intensity image. pixels are row-major, channels interleaved, stride width * channels.
struct RecordedFrame {
  Timestamp t_ns = 0;        ///< the recording's stamp of the frame (see each reader)
  int width = 0, height = 0;
  int channels = 1;          ///< 1 (mono8), 3 (rgb8 / bgr8) or 4 (bgra8)
  std::string encoding;      ///< "mono8", "rgb8", "bgr8" or "bgra8"
  std::vector<std::uint8_t> pixels;
};

/// Appends to `batch` up to max - batch.size() elements of src from *cursor on (advancing it).
template <class T>
void takeFrom(const std::vector<T>& src, std::size_t* cursor, std::vector<T>& batch, std::size_t max) {
  const std::size_t n = std::min(max - batch.size(), src.size() - *cursor);
  batch.insert(batch.end(), src.begin() + static_cast<std::ptrdiff_t>(*cursor),
               src.begin() + static_cast<std::ptrdiff_t>(*cursor + n));
  *cursor += n;
}

/// Standard gravity (CGPM 1901), used to turn accelerometer readings in g into m/s^2.
constexpr double kStandardGravity = 9.80665;

}  // namespace gpeio::io
