// AEDAT4 reader (iniVation DV recordings), namespace gpeio::io. See README.md (section 3) for the layout.
//
// A reader streams one kind of record (events, IMU or frames) out of one stream of the file:
// packets of the other streams are skipped with a seek, without decompressing them, so memory
// stays one packet whatever the file size. Read two kinds by opening two readers.
// Units: timestamps microseconds -> int64 ns; accelerometer g -> m/s^2 (kStandardGravity),
// gyroscope deg/s -> rad/s. Every size read from the file is capped before allocating.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "gpeio/core/io/recording.h"
#include "gpeio/core/types.h"

namespace flatbuffers {
class Table;
class Verifier;
}  // namespace flatbuffers

namespace gpeio::io {

/// One output stream declared in the file header's XML.
struct Aedat4Stream {
  int id = -1;
  std::string type;         ///< 4-character type identifier: EVTS, IMUS, FRME, TRIG, ...
  std::string name;         ///< originalOutputName ("events", "imu", ...)
  std::string compression;  ///< as declared per stream (the file header's value applies)
  std::string source;       ///< camera name, e.g. DAVIS346_00000104
  int width = 0, height = 0;  ///< sensor size (sizeX / sizeY), 0 if not declared
  std::int64_t ts_offset_us = 0;  ///< tsOffset as declared (informational)
};

struct Aedat4ReaderConfig {
  std::size_t max_header_bytes = 16u << 20;        ///< larger IOHeader sizes are rejected
  std::size_t max_packet_bytes = 256u << 20;       ///< larger stored packets are rejected
  std::size_t max_decompressed_bytes = 512u << 20; ///< larger decompressed packets are rejected
  int stream_id = -1;  ///< stream to read; -1 = the only stream of the requested type
};

/// Per-stream totals of a whole-file scan (used by `gpeio inspect`).
struct Aedat4StreamCount {
  Aedat4Stream stream;
  std::uint64_t packets = 0;
  std::uint64_t stored_bytes = 0;
};

class Aedat4Reader {
 public:
  /// Opens and parses the header; throws RecordError on a missing file or a bad header.
  explicit Aedat4Reader(const std::string& path, const Aedat4ReaderConfig& cfg = {});
  ~Aedat4Reader();
  Aedat4Reader(const Aedat4Reader&) = delete;
  Aedat4Reader& operator=(const Aedat4Reader&) = delete;

  const std::vector<Aedat4Stream>& streams() const { return streams_; }
  /// "none", "lz4", "lz4-high", "zstd" or "zstd-high".
  const std::string& compression() const { return compression_name_; }
  std::int64_t dataTablePosition() const { return data_table_pos_; }
  const std::string& path() const { return path_; }

  /// Clears `batch`, fills it with up to max events in time order; false at the end.
  bool nextEvents(std::vector<Event>& batch, std::size_t max);
  /// Clears `batch`, fills it with up to max IMU samples (SI units); false at the end.
  bool nextImu(std::vector<ImuSample>& batch, std::size_t max);
  /// Next frame; false at the end.
  bool nextFrame(RecordedFrame& frame);
  /// The stream this reader delivers (valid after the first next*() call).
  const Aedat4Stream* stream() const { return selected_; }

  /// Walks every packet header (no decompression): packets and bytes per stream.
  std::vector<Aedat4StreamCount> countPackets();

 private:
  enum class Kind { None, Events, Imu, Frames };
  void select(Kind kind);
  std::int64_t packetsEnd() const;  ///< data table position, or the file size if smaller
  void checkEnd(std::int64_t pos, std::int64_t index) const;
  bool loadPacket();  ///< next packet of the selected stream into body_; false at the end
  [[noreturn]] void fail(const std::string& message) const;  ///< throws for the current packet
  /// Verified root table of the packet body with the 4-character identifier.
  const flatbuffers::Table* root(const char* ident, std::unique_ptr<flatbuffers::Verifier>& verifier) const;
  /// Microseconds -> ns, checking range and time order against the previous record.
  Timestamp stampNs(std::int64_t t_us, const char* what, std::uint32_t index, bool strictly_increasing);
  /// Fills batch from src, decoding further packets of the stream as src runs out.
  template <class T>
  bool pull(std::vector<T>& src, std::vector<T>& batch, std::size_t max, void (Aedat4Reader::*decode)());
  void decodeEvents();
  void decodeImu();
  void decodeFrame();

  std::string path_;
  Aedat4ReaderConfig cfg_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f_;
  std::int64_t file_size_ = 0;
  int compression_ = 0;
  std::string compression_name_;
  std::int64_t data_table_pos_ = -1;
  std::int64_t first_packet_pos_ = 0;
  std::vector<Aedat4Stream> streams_;

  Kind kind_ = Kind::None;
  const Aedat4Stream* selected_ = nullptr;
  std::int64_t pos_ = 0;           ///< file offset of the next packet header
  std::int64_t packet_index_ = -1;  ///< index (in file order) of the current packet
  std::int64_t packet_pos_ = 0;     ///< its byte offset
  std::vector<std::uint8_t> stored_, body_;
  std::vector<Event> events_;
  std::vector<ImuSample> imu_;
  std::vector<RecordedFrame> frames_;
  std::size_t cursor_ = 0;  ///< next element of events_/imu_/frames_ to hand out
  Timestamp last_t_ = INT64_MIN;
  bool done_ = false;
};

}  // namespace gpeio::io
