#include "gpeio/core/io/rosbag.h"

#include <bzlib.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <lz4frame.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <set>

#include <filesystem>

namespace gpeio::io::detail {
/// A message as its type, md5sum, definition and serialized bytes (for rosbag::Bag::write).
struct BagMessage {
  const char* datatype;
  const char* md5;
  const char* definition;
  std::vector<std::uint8_t> bytes;
};
}  // namespace gpeio::io::detail

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<gpeio::io::detail::BagMessage> {
  static const char* value(const gpeio::io::detail::BagMessage& m) { return m.md5; }
  static const char* value() { return "*"; }
};
template <>
struct DataType<gpeio::io::detail::BagMessage> {
  static const char* value(const gpeio::io::detail::BagMessage& m) { return m.datatype; }
  static const char* value() { return "*"; }
};
template <>
struct Definition<gpeio::io::detail::BagMessage> {
  static const char* value(const gpeio::io::detail::BagMessage& m) { return m.definition; }
  static const char* value() { return ""; }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<gpeio::io::detail::BagMessage> {
  template <typename Stream>
  static void write(Stream& s, const gpeio::io::detail::BagMessage& m) {
    if (!m.bytes.empty()) std::memcpy(s.advance(static_cast<std::uint32_t>(m.bytes.size())), m.bytes.data(), m.bytes.size());
  }
  template <typename Stream>
  static void read(Stream&, gpeio::io::detail::BagMessage&) {}
  static std::uint32_t serializedLength(const gpeio::io::detail::BagMessage& m) {
    return static_cast<std::uint32_t>(m.bytes.size());
  }
};
}  // namespace serialization
}  // namespace ros

namespace gpeio::io {

namespace {

constexpr char kBagMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kBagMagicLen = sizeof(kBagMagic) - 1;

// Message types read here, with the md5sum of the definition this decoder follows.
struct KnownType {
  const char* datatype;
  const char* md5;
};
constexpr KnownType kEventArray{"dvs_msgs/EventArray", "5e8beee5a6c107e504c2e78903c224b8"};
// ROS1 definition of event_camera_msgs (msg_ros1/EventPacket.msg); its md5sum computed by the
// ROS1 rule (Header replaced by its md5sum), which gives EventArray's sum above as well.
constexpr KnownType kEventPacket{"event_camera_msgs/EventPacket", "8a6101b351a64529ac77bd8b71074e52"};
constexpr KnownType kImu{"sensor_msgs/Imu", "6a62c6daae103f4ff57a132d6f95cec2"};
constexpr KnownType kImage{"sensor_msgs/Image", "060021388200f6f0f447d0fcd9c64743"};
constexpr KnownType kCameraInfo{"sensor_msgs/CameraInfo", "c9a58c1b0b154e0e6da7578cb991d214"};
constexpr KnownType kPoseStamped{"geometry_msgs/PoseStamped", "d3812c3cbc69362b77dc0b19b345f8f5"};
constexpr KnownType kOdometry{"nav_msgs/Odometry", "cd5e73d190d741a2f92e81eda573aca7"};

struct Malformed {
  std::string what;
};

// Bounds-checked reader of ROS1 serialization: little-endian fixed-width scalars, uint32
// length-prefixed strings and variable arrays, fixed arrays inline.
class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  template <class T>
  T get(const char* field) {
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, p_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  double finite(const char* field) {
    const double v = get<double>(field);
    if (!std::isfinite(v)) throw Malformed{std::string(field) + " is not finite"};
    return v;
  }
  /// Length of a variable array of elem_size-byte elements, checked against the bytes left.
  std::uint32_t arrayLength(std::size_t elem_size, const char* field) {
    const std::uint32_t n = get<std::uint32_t>(field);
    if (elem_size && n > (n_ - pos_) / elem_size)
      throw Malformed{std::string(field) + " declares " + std::to_string(n) + " elements of " +
                      std::to_string(elem_size) + " bytes, only " + std::to_string(n_ - pos_) +
                      " bytes are left in the message"};
    return n;
  }
  std::string string(const char* field) {
    const std::uint32_t n = arrayLength(1, field);
    std::string s(reinterpret_cast<const char*>(p_ + pos_), n);
    pos_ += n;
    return s;
  }
  const std::uint8_t* bytes(std::size_t n, const char* field) {
    need(n, field);
    const std::uint8_t* p = p_ + pos_;
    pos_ += n;
    return p;
  }
  /// ROS time (uint32 sec, uint32 nsec) in ns.
  Timestamp time(const char* field) {
    const std::uint32_t sec = get<std::uint32_t>(field), nsec = get<std::uint32_t>(field);
    if (nsec >= 1000000000u)
      throw Malformed{std::string(field) + " nanoseconds " + std::to_string(nsec) + " not below 1e9"};
    return static_cast<Timestamp>(sec) * kSToNs + nsec;
  }
  /// std_msgs/Header: seq, stamp, frame_id; returns the stamp.
  Timestamp header() {
    get<std::uint32_t>("header.seq");
    const Timestamp t = time("header.stamp");
    string("header.frame_id");
    return t;
  }
  void skip(std::size_t n, const char* field) { bytes(n, field); }
  std::size_t left() const { return n_ - pos_; }

 private:
  void need(std::size_t k, const char* field) const {
    if (k > n_ - pos_)
      throw Malformed{std::string("message ends inside ") + field + " (byte " + std::to_string(pos_) +
                      " of " + std::to_string(n_) + ")"};
  }
  const std::uint8_t* p_;
  std::size_t n_, pos_ = 0;
};

std::string formatStamp(Timestamp t) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%lld.%09lld", static_cast<long long>(t / kSToNs),
                static_cast<long long>(t % kSToNs));
  return buf;
}

// Checks a field list (fields: uint32 length, "name=value"; the layout of record headers and
// of connection records' data) and gives the value of field `name` if asked. librosbag's
// parser trusts the field lengths, so every list it will parse is checked here first.
bool fieldList(const std::uint8_t* h, std::size_t n, const char* what, const std::string& name,
               std::string* value, std::string* why) {
  std::size_t i = 0;
  bool found = false;
  while (i < n) {
    if (n - i < 4) { *why = std::string(what) + " ends inside a field length"; return false; }
    std::uint32_t len;
    std::memcpy(&len, h + i, 4);
    i += 4;
    if (len > n - i) { *why = std::string(what) + " field of " + std::to_string(len) + " bytes overruns it"; return false; }
    const char* f = reinterpret_cast<const char*>(h + i);
    const void* eq = std::memchr(f, '=', len);
    if (!eq) { *why = std::string(what) + " field without '='"; return false; }
    const std::size_t klen = static_cast<std::size_t>(static_cast<const char*>(eq) - f);
    if (value && std::string(f, klen) == name) {
      *value = std::string(f + klen + 1, len - klen - 1);
      found = true;
    }
    i += len;
  }
  if (value && !found) *why = std::string(what) + " has no '" + name + "' field";
  return found || !value;
}

// Value of field `name` in a bag record header.
bool headerField(const std::vector<std::uint8_t>& h, const std::string& name, std::string* value,
                 std::string* why) {
  return fieldList(h.data(), h.size(), "record header", name, value, why);
}

// The uncompressed bytes of a chunk record's data into *out; false with *why set.
bool chunkContents(const std::string& compression, std::vector<std::uint8_t>& stored, std::uint32_t size,
                   std::vector<std::uint8_t>* out, std::string* why) {
  if (compression == "none") {
    if (stored.size() != size) {
      *why = "uncompressed chunk of " + std::to_string(stored.size()) + " bytes declares size " + std::to_string(size);
      return false;
    }
    out->swap(stored);
    return true;
  }
  out->assign(size, 0);
  unsigned int got = size;
  int rc = 0;
  if (compression == "bz2") {
    rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out->data()), &got,
                                    reinterpret_cast<char*>(stored.data()),
                                    static_cast<unsigned int>(stored.size()), 0, 0);
    if (rc != BZ_OK) { *why = "bz2 chunk data is corrupt (bzip2 error " + std::to_string(rc) + ")"; return false; }
  } else if (compression == "lz4") {
    // roslz4 writes LZ4 frames; liblz4 decodes them (with their content checksum) several
    // times faster than roslz4's own decoder, whose checksum dominated reading LZ4 bags.
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
      *why = "cannot create an LZ4 context";
      return false;
    }
    std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> guard(ctx, &LZ4F_freeDecompressionContext);
    std::size_t out_n = out->size(), in_n = stored.size();
    const std::size_t ret = LZ4F_decompress(ctx, out->data(), &out_n, stored.data(), &in_n, nullptr);
    if (LZ4F_isError(ret)) {
      *why = std::string("lz4 chunk data is corrupt (") + LZ4F_getErrorName(ret) + ")";
      return false;
    }
    if (ret != 0) {  // the frame is not complete: more input, or more output than declared
      *why = "lz4 chunk frame is incomplete or decompresses to more than its declared size " + std::to_string(size);
      return false;
    }
    got = static_cast<unsigned int>(out_n);
  } else {
    *why = "chunk compression '" + compression + "' unknown (allowed none, bz2, lz4)";
    return false;
  }
  if (got != size) {
    *why = "chunk decompresses to " + std::to_string(got) + " bytes, declares " + std::to_string(size);
    return false;
  }
  return true;
}

// A 4-byte field of a record header (conn, count, ver, ...) as a uint32.
bool u32Field(const std::uint8_t* h, std::size_t n, const char* name, std::uint32_t* v, std::string* why) {
  std::string s;
  if (!fieldList(h, n, "record header", name, &s, why)) return false;
  if (s.size() != 4) { *why = std::string("record header field ") + name + " of " + std::to_string(s.size()) + " bytes (expected 4)"; return false; }
  std::memcpy(v, s.data(), 4);
  return true;
}

// What the index records of a chunk may point to: its message data records (offset in the
// uncompressed chunk -> connection id), and the connection ids declared anywhere.
struct ChunkIndexTargets {
  std::map<std::uint32_t, std::uint32_t> messages;
  std::set<std::uint32_t>* connections = nullptr;
};

// Checks the records inside an uncompressed chunk as the file's are: lengths within the chunk,
// each header a valid field list with an op, a connection record's data a valid field list;
// notes where its message data records start, for the index records that follow the chunk.
bool chunkRecords(const std::vector<std::uint8_t>& c, ChunkIndexTargets* targets, std::string* why) {
  targets->messages.clear();
  std::size_t pos = 0;
  for (std::size_t rec = 0; pos < c.size(); ++rec) {
    const std::string at = "record " + std::to_string(rec) + " of the chunk (byte " + std::to_string(pos) + "): ";
    std::uint32_t hlen = 0, dlen = 0;
    if (c.size() - pos < 4) { *why = at + "ends inside its header length"; return false; }
    std::memcpy(&hlen, c.data() + pos, 4);
    if (hlen > c.size() - pos - 4 || c.size() - pos - 4 - hlen < 4) { *why = at + "header overruns the chunk"; return false; }
    const std::uint8_t* h = c.data() + pos + 4;
    std::memcpy(&dlen, h + hlen, 4);
    if (dlen > c.size() - pos - 8 - hlen) { *why = at + "data overruns the chunk"; return false; }
    std::string op, w;
    if (!fieldList(h, hlen, "record header", "op", &op, &w)) { *why = at + w; return false; }
    if (op.size() != 1) { *why = at + "op field of " + std::to_string(op.size()) + " bytes (expected 1)"; return false; }
    if (op[0] == 0x07 && !fieldList(h + hlen + 4, dlen, "connection data", "", nullptr, &w)) { *why = at + w; return false; }
    if (op[0] == 0x02 || op[0] == 0x07) {
      std::uint32_t conn = 0;
      if (!u32Field(h, hlen, "conn", &conn, &w)) { *why = at + w; return false; }
      if (op[0] == 0x02) targets->messages[static_cast<std::uint32_t>(pos)] = conn;
      else targets->connections->insert(conn);
    }
    pos += 8 + static_cast<std::size_t>(hlen) + dlen;
  }
  return true;
}

}  // namespace

/// Decoder state of an evt3 stream, kept across the packets of a topic (the format sends a
/// coordinate or time only when it changes, also across packet boundaries).
struct Evt3State {
  bool have_time = false;  ///< an EVT_TIME_HIGH was seen (events before it have no time)
  bool have_y = false;     ///< an EVT_ADDR_Y was seen
  bool have_t0 = false;    ///< the first event fixed the sensor-to-ROS time offset
  std::uint32_t high = 0, low = 0;  ///< 12-bit halves of the 24-bit microsecond time
  std::int64_t wraps = 0;           ///< 2^24 us rollovers of the 24-bit time so far
  std::uint32_t y = 0, base_x = 0;
  int polarity = 1;
  std::int64_t t0_us = 0;  ///< sensor time of the first event
  Timestamp t0_ns = 0;     ///< its ROS time: the header stamp of the packet holding it
};

struct RosbagReader::Impl {
  Evt3State evt3;
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  bool started = false;
  bool done = false;  ///< the iterator reached the end (incrementing it again is undefined)
};

RosbagReader::RosbagReader(const std::string& path, const RosbagReaderConfig& cfg)
    : path_(path), cfg_(cfg) {
  // Record layout (uint32 header length, header, uint32 data length, data), checked before
  // librosbag reads the file: it trusts these lengths when it allocates and parses. Chunks are
  // decompressed here and the records inside them checked the same way (one chunk in memory).
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw RecordError(path, "file", -1, std::string("cannot open: ") + std::strerror(errno));
  fseeko(f.get(), 0, SEEK_END);
  const std::int64_t size = ftello(f.get());
  std::rewind(f.get());
  char magic[kBagMagicLen];
  if (std::fread(magic, 1, kBagMagicLen, f.get()) != kBagMagicLen ||
      std::memcmp(magic, kBagMagic, kBagMagicLen) != 0)
    throw RecordError(path, "header", 0, "not a ROS1 bag of format 2.0 (no '#ROSBAG V2.0' line)");
  std::int64_t pos = kBagMagicLen, index_pos = -1;
  std::vector<std::uint8_t> h, stored, chunk;
  // Cross-references librosbag follows without checking: the index section's position, chunk
  // positions in chunk info records, index entries' offsets into their chunk, connection ids.
  std::set<std::int64_t> record_starts, chunk_starts;
  std::set<std::uint32_t> connections, indexed;
  ChunkIndexTargets targets;
  targets.connections = &connections;
  bool after_chunk = false;  // index data records follow their chunk
  if (cfg_.layout_checked) pos = size;  // checked by another reader: straight to librosbag
  for (std::int64_t rec = 0; pos < size; ++rec) {
    record_starts.insert(pos);
    const std::string name = rec == 0 ? "bag header record" : "record " + std::to_string(rec);
    auto bad = [&](const std::string& what) { throw RecordError(path, name, pos, what); };
    std::uint32_t hlen = 0, dlen = 0;
    if (size - pos < 4) bad("truncated: the file ends inside a record header length");
    fseeko(f.get(), pos, SEEK_SET);
    if (std::fread(&hlen, 4, 1, f.get()) != 1) bad("read error");
    if (hlen > cfg_.max_record_header_bytes) bad("record header length " + std::to_string(hlen) + " exceeds " + std::to_string(cfg_.max_record_header_bytes));
    if (hlen > size - pos - 4) bad("truncated: record header of " + std::to_string(hlen) + " bytes, only " + std::to_string(size - pos - 4) + " left");
    h.resize(hlen);
    if (hlen && std::fread(h.data(), 1, hlen, f.get()) != hlen) bad("read error");
    if (size - pos - 4 - hlen < 4) bad("truncated: the file ends inside a record data length");
    if (std::fread(&dlen, 4, 1, f.get()) != 1) bad("read error");
    if (dlen > cfg_.max_chunk_bytes) bad("record data length " + std::to_string(dlen) + " exceeds " + std::to_string(cfg_.max_chunk_bytes));
    if (dlen > size - pos - 8 - hlen)
      bad("truncated: record data of " + std::to_string(dlen) + " bytes, only " + std::to_string(size - pos - 8 - hlen) + " left");
    std::string op, why;
    if (!headerField(h, "op", &op, &why)) bad(why);
    if (op.size() != 1) bad("op field of " + std::to_string(op.size()) + " bytes (expected 1)");
    if (rec == 0) {
      std::string ip;
      if (op[0] != 0x03) bad("the first record is not the bag header (op " + std::to_string(op[0]) + ")");
      if (!headerField(h, "index_pos", &ip, &why) || ip.size() != 8) bad("bag header without an 8-byte index_pos");
      std::memcpy(&index_pos, ip.data(), 8);
      if (index_pos == 0) bad("the bag is not indexed (it was not closed; 'rosbag reindex' repairs it)");
      if (index_pos < pos || index_pos > size)
        bad("index_pos " + std::to_string(index_pos) + " outside the file of " + std::to_string(size) + " bytes (truncated)");
    } else if (op[0] == 0x05) {
      std::string sz, compression;
      if (!headerField(h, "size", &sz, &why) || sz.size() != 4) bad("chunk without a 4-byte size");
      if (!headerField(h, "compression", &compression, &why)) bad(why);
      std::uint32_t usize;
      std::memcpy(&usize, sz.data(), 4);
      if (usize > cfg_.max_chunk_bytes) bad("chunk of " + std::to_string(usize) + " uncompressed bytes exceeds " + std::to_string(cfg_.max_chunk_bytes));
      stored.resize(dlen);
      if (dlen && std::fread(stored.data(), 1, dlen, f.get()) != dlen) bad("read error");
      if (!chunkContents(compression, stored, usize, &chunk, &why) || !chunkRecords(chunk, &targets, &why)) bad(why);
      chunk_starts.insert(pos);
    } else if (op[0] == 0x07) {
      std::uint32_t conn = 0;
      if (!u32Field(h.data(), h.size(), "conn", &conn, &why)) bad(why);
      connections.insert(conn);
      stored.resize(dlen);
      if (dlen && std::fread(stored.data(), 1, dlen, f.get()) != dlen) bad("read error");
      if (!fieldList(stored.data(), stored.size(), "connection data", "", nullptr, &why)) bad(why);
    } else if (op[0] == 0x04) {
      // Index data (version 1): count entries of (time, uint32 offset of a message record of
      // connection conn in the chunk before).
      std::uint32_t ver = 0, conn = 0, count = 0;
      if (!u32Field(h.data(), h.size(), "ver", &ver, &why) || !u32Field(h.data(), h.size(), "conn", &conn, &why) ||
          !u32Field(h.data(), h.size(), "count", &count, &why))
        bad(why);
      if (ver != 1) bad("index data version " + std::to_string(ver) + " (expected 1)");
      if (!after_chunk) bad("index data record not after a chunk");
      if (static_cast<std::uint64_t>(count) * 12 != dlen)
        bad("index data of " + std::to_string(dlen) + " bytes for " + std::to_string(count) + " entries of 12 bytes");
      stored.resize(dlen);
      if (dlen && std::fread(stored.data(), 1, dlen, f.get()) != dlen) bad("read error");
      for (std::uint32_t i = 0; i < count; ++i) {
        std::uint32_t off;
        std::memcpy(&off, stored.data() + 12 * static_cast<std::size_t>(i) + 8, 4);
        const auto m = targets.messages.find(off);
        if (m == targets.messages.end() || m->second != conn)
          bad("index entry " + std::to_string(i) + " points to chunk offset " + std::to_string(off) +
              ", which is not a message of connection " + std::to_string(conn));
      }
      indexed.insert(conn);
    } else if (op[0] == 0x06) {
      // Chunk info (version 1): the chunk's position, then count (connection, messages) pairs.
      std::uint32_t ver = 0, count = 0;
      std::string cp;
      if (!u32Field(h.data(), h.size(), "ver", &ver, &why) || !u32Field(h.data(), h.size(), "count", &count, &why))
        bad(why);
      if (ver != 1) bad("chunk info version " + std::to_string(ver) + " (expected 1)");
      if (!headerField(h, "chunk_pos", &cp, &why) || cp.size() != 8) bad("chunk info without an 8-byte chunk_pos");
      std::int64_t chunk_pos;
      std::memcpy(&chunk_pos, cp.data(), 8);
      if (!chunk_starts.count(chunk_pos)) bad("chunk info names chunk_pos " + std::to_string(chunk_pos) + ", where no chunk starts");
      if (static_cast<std::uint64_t>(count) * 8 != dlen)
        bad("chunk info data of " + std::to_string(dlen) + " bytes for " + std::to_string(count) + " pairs of 8 bytes");
    }
    after_chunk = op[0] == 0x05 || (after_chunk && op[0] == 0x04);
    pos += 8 + static_cast<std::int64_t>(hlen) + dlen;
  }
  auto badIndex = [&](const std::string& what) { throw RecordError(path, "bag index", index_pos, what); };
  if (!cfg_.layout_checked && index_pos >= 0 && index_pos < size && !record_starts.count(index_pos))
    badIndex("index_pos " + std::to_string(index_pos) + " is not the start of a record");
  for (std::uint32_t c : indexed)
    if (!connections.count(c)) badIndex("messages of connection " + std::to_string(c) + ", which no connection record declares");
  try {
    impl_ = std::make_unique<Impl>();  // after the checks: a Bag loads its encryption plugins
    impl_->bag.open(path, rosbag::bagmode::Read);
    rosbag::View all(impl_->bag);
    std::map<std::string, std::size_t> by_topic;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      if (by_topic.count(c->topic)) continue;
      by_topic[c->topic] = topics_.size();
      topics_.push_back({c->topic, c->datatype, c->md5sum, 0, 0, 0});
    }
    for (auto& t : topics_) {
      rosbag::View v(impl_->bag, rosbag::TopicQuery(t.topic));
      t.messages = v.size();
      if (t.messages) {
        t.first_ns = static_cast<Timestamp>(v.getBeginTime().toNSec());
        t.last_ns = static_cast<Timestamp>(v.getEndTime().toNSec());
      }
    }
  } catch (const std::exception& e) {
    throw RecordError(path, "bag index", index_pos, e.what());
  }
}

RosbagReader::~RosbagReader() = default;

void RosbagReader::select(Kind kind) {
  if (kind_ == kind) return;
  if (kind_ != Kind::None)
    throw std::logic_error(path_ + ": a RosbagReader delivers one kind of record; open another reader");
  // Accepted message types of the kind (Poses: two).
  std::array<const KnownType*, 2> types{};
  switch (kind) {
    case Kind::Events: types = {&kEventArray, &kEventPacket}; break;
    case Kind::Imu: types[0] = &kImu; break;
    case Kind::Frames: types[0] = &kImage; break;
    case Kind::CameraInfo: types[0] = &kCameraInfo; break;
    case Kind::Poses: types = {&kPoseStamped, &kOdometry}; break;
    case Kind::None: break;
  }
  auto typeOf = [&](const RosbagTopic& t) -> const KnownType* {
    for (const KnownType* k : types)
      if (k && t.datatype == k->datatype) return k;
    return nullptr;
  };
  std::vector<const RosbagTopic*> cands;
  for (const auto& t : topics_)
    if (cfg_.topic.empty() ? typeOf(t) != nullptr : t.topic == cfg_.topic) cands.push_back(&t);
  if (!cfg_.topic.empty() && cands.empty())
    throw RecordError(path_, "topic " + cfg_.topic, -1, "no such topic in the bag");
  if (cands.size() > 1 && kind == Kind::Poses) {
    // PoseStamped topics are preferred to Odometry ones.
    std::vector<const RosbagTopic*> stamped;
    for (const auto* t : cands)
      if (t->datatype == kPoseStamped.datatype) stamped.push_back(t);
    if (!stamped.empty()) cands = stamped;
  }
  if (cands.size() > 1) {
    std::string list;
    for (const auto* t : cands) list += " " + t->topic;
    throw RecordError(path_, "topics", -1, "several " + cands[0]->datatype + " topics (" + list.substr(1) +
                                               "): choose one with the topic option");
  }
  kind_ = kind;
  if (cands.empty()) return;  // no such topic: an empty sequence
  const KnownType* k = typeOf(*cands[0]);
  if (!k) {
    std::string allowed;
    for (const KnownType* t : types)
      if (t) allowed += std::string(allowed.empty() ? "" : " or ") + t->datatype;
    throw RecordError(path_, "topic " + cands[0]->topic, -1,
                      "has type " + cands[0]->datatype + ", expected " + allowed);
  }
  if (cands[0]->md5sum != k->md5)
    throw RecordError(path_, "topic " + cands[0]->topic, -1,
                      cands[0]->datatype + " with md5sum " + cands[0]->md5sum + ", expected " + k->md5 +
                          " (a different message definition)");
  selected_ = cands[0];
  try {
    impl_->view = std::make_unique<rosbag::View>(impl_->bag, rosbag::TopicQuery(selected_->topic));
  } catch (const std::exception& e) {
    throw RecordError(path_, "topic " + selected_->topic, -1, e.what());
  }
}

bool RosbagReader::nextMessage() {
  if (!selected_ || impl_->done) return false;
  const std::string rec = "message " + std::to_string(msg_index_ + 1) + " on " + selected_->topic;
  try {
    if (!impl_->started) {
      impl_->it = impl_->view->begin();
      impl_->started = true;
    } else {
      ++impl_->it;
    }
    if (impl_->it == impl_->view->end()) {
      impl_->done = true;
      return false;
    }
    const rosbag::MessageInstance& m = *impl_->it;
    if (m.size() > cfg_.max_message_bytes)
      throw RecordError(path_, rec, -1, "message of " + std::to_string(m.size()) + " bytes exceeds " +
                                            std::to_string(cfg_.max_message_bytes));
    msg_.resize(m.size());
    ros::serialization::OStream s(msg_.data(), static_cast<std::uint32_t>(msg_.size()));
    m.write(s);
  } catch (const RecordError&) {
    throw;
  } catch (const std::exception& e) {
    throw RecordError(path_, rec, -1, e.what());
  }
  ++msg_index_;
  return true;
}

namespace {

// Runs decode on the message bytes, turning a Malformed into a RecordError for the message.
template <class F>
void decode(const std::string& path, const RosbagTopic& topic, std::uint64_t index,
            const std::vector<std::uint8_t>& msg, F&& f) {
  try {
    Cursor c(msg.data(), msg.size());
    f(c);
  } catch (const Malformed& m) {
    throw RecordError(path, "message " + std::to_string(index) + " on " + topic.topic + " (" + topic.datatype + ")",
                      -1, m.what);
  }
}

void checkOrder(Timestamp t, Timestamp* last, bool strict, const char* what) {
  if (t < *last || (strict && t == *last))
    throw Malformed{std::string(what) + " stamp " + formatStamp(t) + " s is " + (strict ? "not after" : "before") +
                    " the previous " + formatStamp(*last) + " s (the topic must be in time order)"};
  *last = t;
}

}  // namespace

namespace {

void checkPixel(const Event& e, std::uint32_t width, std::uint32_t height, std::size_t i) {
  if ((width && e.x >= width) || (height && e.y >= height))
    throw Malformed{"event " + std::to_string(i) + " pixel (" + std::to_string(e.x) + ", " + std::to_string(e.y) +
                    ") outside the " + std::to_string(width) + "x" + std::to_string(height) + " sensor"};
}

// "mono": one little-endian 64-bit word per event: bit 63 polarity (1 = ON), bits 48-62 y,
// 32-47 x, 0-31 dt in ns after the header stamp (the ROS-time estimate of the packet).
void decodeMono(const std::uint8_t* data, std::size_t n, Timestamp stamp, std::uint32_t width,
                std::uint32_t height, Timestamp* last, std::vector<Event>& out) {
  if (n % 8 != 0)
    throw Malformed{"mono events of " + std::to_string(n) + " bytes, not a multiple of 8"};
  for (std::size_t i = 0; i < n / 8; ++i) {
    std::uint64_t w = 0;
    for (int b = 7; b >= 0; --b) w = (w << 8) | data[8 * i + static_cast<std::size_t>(b)];
    Event e;
    e.polarity = (w >> 63) ? 1 : -1;
    e.y = static_cast<std::uint16_t>((w >> 48) & 0x7FFF);
    e.x = static_cast<std::uint16_t>((w >> 32) & 0xFFFF);
    e.t_ns = stamp + static_cast<Timestamp>(w & 0xFFFFFFFFu);
    checkPixel(e, width, height, i);
    checkOrder(e.t_ns, last, false, "event");
    out.push_back(e);
  }
}

// "evt3" (Prophesee EVT 3.0): little-endian 16-bit words, the type in bits 12-15. Coordinates,
// polarity and the 24-bit microsecond time are state, sent when they change; events before
// the stream's first EVT_TIME_HIGH and EVT_ADDR_Y cannot be placed and are skipped. The header
// stamp of the packet holding the first event is that event's ROS time; later events follow
// the sensor clock from it (rollovers of the 24-bit time counted).
void decodeEvt3(const std::uint8_t* data, std::size_t n, Timestamp stamp, std::uint32_t width,
                std::uint32_t height, Evt3State& st, Timestamp* last, std::vector<Event>& out) {
  if (n % 2 != 0)
    throw Malformed{"evt3 events of " + std::to_string(n) + " bytes, not a multiple of 2"};
  auto emit = [&](std::uint32_t x, std::size_t word) {
    if (!st.have_time || !st.have_y) return;
    const std::int64_t t_us = st.wraps * (std::int64_t{1} << 24) + (std::int64_t{st.high} << 12) + st.low;
    if (!st.have_t0) {
      st.have_t0 = true;
      st.t0_us = t_us;
      st.t0_ns = stamp;
    }
    if (x > 0xFFFF) throw Malformed{"evt3 word " + std::to_string(word) + ": x " + std::to_string(x) + " beyond 65535"};
    Event e;
    e.x = static_cast<std::uint16_t>(x);
    e.y = static_cast<std::uint16_t>(st.y);
    e.polarity = st.polarity;
    e.t_ns = st.t0_ns + (t_us - st.t0_us) * 1000;
    checkPixel(e, width, height, out.size());
    checkOrder(e.t_ns, last, false, "event");
    out.push_back(e);
  };
  for (std::size_t i = 0; i < n / 2; ++i) {
    const std::uint32_t w = data[2 * i] | (std::uint32_t{data[2 * i + 1]} << 8);
    const std::uint32_t type = w >> 12, payload = w & 0xFFF;
    switch (type) {
      case 0x0: st.y = payload & 0x7FF; st.have_y = true; break;  // EVT_ADDR_Y (bit 11: system type)
      case 0x2: st.polarity = (payload >> 11) ? 1 : -1; emit(payload & 0x7FF, i); break;  // EVT_ADDR_X
      case 0x3: st.polarity = (payload >> 11) ? 1 : -1; st.base_x = payload & 0x7FF; break;  // VECT_BASE_X
      case 0x4:  // VECT_12: bit k set = an event at base_x + k
      case 0x5: {  // VECT_8
        const std::uint32_t len = type == 0x4 ? 12 : 8;
        for (std::uint32_t k = 0; k < len; ++k)
          if (payload & (1u << k)) emit(st.base_x + k, i);
        st.base_x += len;
        break;
      }
      case 0x6: st.low = payload; break;  // EVT_TIME_LOW
      case 0x8:                            // EVT_TIME_HIGH
        // A drop by more than half the 12-bit range is the 24-bit counter rolling over; a
        // smaller one is time going backwards, refused by the order check of the next event.
        if (st.have_time && payload < st.high && st.high - payload > 2048) ++st.wraps;
        st.high = payload;
        st.low = 0;
        st.have_time = true;
        break;
      case 0x7: case 0x9: case 0xA: case 0xE: case 0xF: break;  // CONTINUED_4, padding, EXT_TRIGGER, OTHERS, CONTINUED_12
      default:
        throw Malformed{"evt3 word " + std::to_string(i) + " (0x" + [&] {
          char b[8];
          std::snprintf(b, sizeof(b), "%04x", w);
          return std::string(b);
        }() + "): unknown EVT 3.0 word type " + std::to_string(type)};
    }
  }
}

}  // namespace

bool RosbagReader::nextEvents(std::vector<Event>& batch, std::size_t max) {
  select(Kind::Events);
  batch.clear();
  if (max == 0) throw std::invalid_argument("nextEvents: max must be positive");
  while (batch.size() < max) {
    if (cursor_ == events_.size()) {
      if (!nextMessage()) break;
      events_.clear();
      cursor_ = 0;
      // dvs_msgs/EventArray: Header, uint32 height, uint32 width, Event[] events with
      // Event = uint16 x, uint16 y, time ts, bool polarity (13 bytes).
      if (selected_->datatype == kEventPacket.datatype) {
        // event_camera_msgs/EventPacket: Header, uint32 height, uint32 width, uint64 seq,
        // uint64 time_base, string encoding, bool is_bigendian, uint8[] events.
        decode(path_, *selected_, msg_index_, msg_, [&](Cursor& c) {
          const Timestamp stamp = c.header();
          const std::uint32_t height = c.get<std::uint32_t>("height"), width = c.get<std::uint32_t>("width");
          c.get<std::uint64_t>("seq");
          c.get<std::uint64_t>("time_base");  // sensor time (mono) or undefined (evt3): not used
          const std::string encoding = c.string("encoding");
          const std::uint8_t big = c.get<std::uint8_t>("is_bigendian");
          const std::uint32_t n = c.arrayLength(1, "events");
          const std::uint8_t* data = c.bytes(n, "events");
          if (big) throw Malformed{"is_bigendian is set: only little-endian packets are read"};
          if (encoding == "mono") decodeMono(data, n, stamp, width, height, &last_t_, events_);
          else if (encoding == "evt3") decodeEvt3(data, n, stamp, width, height, impl_->evt3, &last_t_, events_);
          else throw Malformed{"encoding '" + encoding + "' not supported (allowed: mono, evt3)"};
        });
        continue;
      }
      decode(path_, *selected_, msg_index_, msg_, [&](Cursor& c) {
        c.header();
        const std::uint32_t height = c.get<std::uint32_t>("height"), width = c.get<std::uint32_t>("width");
        const std::uint32_t n = c.arrayLength(13, "events");
        events_.resize(n);
        for (std::uint32_t i = 0; i < n; ++i) {
          Event& e = events_[i];
          e.x = c.get<std::uint16_t>("event.x");
          e.y = c.get<std::uint16_t>("event.y");
          e.t_ns = c.time("event.ts");
          const std::uint8_t p = c.get<std::uint8_t>("event.polarity");
          if (p > 1) throw Malformed{"event " + std::to_string(i) + " polarity " + std::to_string(p) + " is not 0 or 1"};
          e.polarity = p ? 1 : -1;
          checkPixel(e, width, height, i);
          checkOrder(e.t_ns, &last_t_, false, "event");
        }
      });
      continue;
    }
    takeFrom(events_, &cursor_, batch, max);
  }
  return !batch.empty();
}

bool RosbagReader::nextImu(std::vector<ImuSample>& batch, std::size_t max) {
  select(Kind::Imu);
  batch.clear();
  if (max == 0) throw std::invalid_argument("nextImu: max must be positive");
  while (batch.size() < max && nextMessage()) {
    // sensor_msgs/Imu: Header, orientation (4 float64), float64[9] covariance, angular_velocity
    // (3), float64[9], linear_acceleration (3), float64[9].
    decode(path_, *selected_, msg_index_, msg_, [&](Cursor& c) {
      ImuSample m;
      m.t_ns = c.header();
      c.skip(8 * (4 + 9), "orientation");
      for (int k = 0; k < 3; ++k) m.gyro[k] = c.finite("angular_velocity");
      c.skip(8 * 9, "angular_velocity_covariance");
      for (int k = 0; k < 3; ++k) m.accel[k] = c.finite("linear_acceleration");
      c.skip(8 * 9, "linear_acceleration_covariance");
      checkOrder(m.t_ns, &last_t_, true, "IMU");
      batch.push_back(m);
    });
  }
  return !batch.empty();
}

bool RosbagReader::nextFrame(RecordedFrame& frame) {
  select(Kind::Frames);
  if (!nextMessage()) return false;
  // sensor_msgs/Image: Header, uint32 height, uint32 width, string encoding, uint8
  // is_bigendian, uint32 step, uint8[] data (step bytes per row).
  decode(path_, *selected_, msg_index_, msg_, [&](Cursor& c) {
    frame.t_ns = c.header();
    const std::uint32_t h = c.get<std::uint32_t>("height"), w = c.get<std::uint32_t>("width");
    frame.encoding = c.string("encoding");
    c.get<std::uint8_t>("is_bigendian");
    const std::uint32_t step = c.get<std::uint32_t>("step");
    const std::uint32_t n = c.arrayLength(1, "data");
    if (frame.encoding == "mono8") frame.channels = 1;
    else if (frame.encoding == "rgb8" || frame.encoding == "bgr8") frame.channels = 3;
    else throw Malformed{"image encoding '" + frame.encoding + "' not supported (allowed mono8, rgb8, bgr8)"};
    if (w == 0 || h == 0 || w > 65535 || h > 65535)
      throw Malformed{"image size " + std::to_string(w) + "x" + std::to_string(h) + " outside [1, 65535]"};
    const std::uint64_t row = static_cast<std::uint64_t>(w) * frame.channels;
    if (step < row) throw Malformed{"image step " + std::to_string(step) + " below width x channels = " + std::to_string(row)};
    if (static_cast<std::uint64_t>(step) * h != n)
      throw Malformed{"image data of " + std::to_string(n) + " bytes, step x height = " +
                      std::to_string(static_cast<std::uint64_t>(step) * h)};
    checkOrder(frame.t_ns, &last_t_, true, "image");
    frame.width = static_cast<int>(w);
    frame.height = static_cast<int>(h);
    const std::uint8_t* data = c.bytes(n, "data");
    frame.pixels.resize(static_cast<std::size_t>(row) * h);
    for (std::uint32_t y = 0; y < h; ++y)
      std::memcpy(frame.pixels.data() + y * row, data + static_cast<std::size_t>(y) * step, row);
  });
  return true;
}

bool RosbagReader::nextCameraInfo(RosCameraInfo& info) {
  select(Kind::CameraInfo);
  if (!nextMessage()) return false;
  // sensor_msgs/CameraInfo: Header, uint32 height, uint32 width, string distortion_model,
  // float64[] D, float64[9] K, float64[9] R, float64[12] P, binning and ROI (not read).
  decode(path_, *selected_, msg_index_, msg_, [&](Cursor& c) {
    info.t_ns = c.header();
    const std::uint32_t h = c.get<std::uint32_t>("height"), w = c.get<std::uint32_t>("width");
    if (w > 65535 || h > 65535)
      throw Malformed{"camera size " + std::to_string(w) + "x" + std::to_string(h) + " above 65535"};
    info.width = static_cast<int>(w);
    info.height = static_cast<int>(h);
    info.distortion_model = c.string("distortion_model");
    info.D.resize(c.arrayLength(8, "D"));
    for (double& d : info.D) d = c.finite("D");
    for (double& k : info.K) k = c.finite("K");
    for (double& r : info.R) r = c.finite("R");
    for (double& p : info.P) p = c.finite("P");
  });
  return true;
}

bool RosbagReader::nextPoses(std::vector<StampedPose>& batch, std::size_t max) {
  select(Kind::Poses);
  batch.clear();
  if (max == 0) throw std::invalid_argument("nextPoses: max must be positive");
  while (batch.size() < max && nextMessage()) {
    // PoseStamped: Header, Pose. Odometry: Header, string child_frame_id, Pose (+ covariance,
    // twist: not read). Pose = position xyz, orientation xyzw (float64).
    decode(path_, *selected_, msg_index_, msg_, [&](Cursor& c) {
      StampedPose s;
      s.t_ns = c.header();
      if (selected_->datatype == kOdometry.datatype) c.string("child_frame_id");
      Vec3 p;
      for (int k = 0; k < 3; ++k) p[k] = c.finite("pose.position");
      double q[4];
      for (double& v : q) v = c.finite("pose.orientation");
      Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
      const double n = quat.norm();
      if (!(std::abs(n - 1.0) < 1e-2))
        throw Malformed{"orientation norm " + std::to_string(n) + " is not 1 (expected a unit quaternion)"};
      quat.coeffs() /= n;
      s.T_w_b = SE3d(quat, p);
      checkOrder(s.t_ns, &last_t_, true, "pose");
      batch.push_back(s);
    });
  }
  return !batch.empty();
}

// ---- RosbagWriter -------------------------------------------------------------------------

namespace {

// ROS1 message definitions as ROS's tools expect them in a connection header (the type's
// fields, then each nested type after a line of 80 '='); their md5sums are the kKnownType ones.
#define GPEIO_MSG_SEP "================================================================================\n"
constexpr const char* kHeaderDef = GPEIO_MSG_SEP "MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n";
constexpr const char* kQuaternionDef = GPEIO_MSG_SEP "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n";

std::string definition(const char* fields, std::initializer_list<const char*> nested) {
  std::string d = fields;
  for (const char* n : nested) d += n;
  return d;
}

const std::string& eventArrayDef() {
  static const std::string d = definition(
      "Header header\nuint32 height\nuint32 width\nEvent[] events\n",
      {kHeaderDef, GPEIO_MSG_SEP "MSG: dvs_msgs/Event\nuint16 x\nuint16 y\ntime ts\nbool polarity\n"});
  return d;
}
const std::string& imuDef() {
  static const std::string d = definition(
      "Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
      "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
      "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n",
      {kHeaderDef, kQuaternionDef, GPEIO_MSG_SEP "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"});
  return d;
}
const std::string& imageDef() {
  static const std::string d = definition(
      "Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\nuint32 step\nuint8[] data\n",
      {kHeaderDef});
  return d;
}
const std::string& cameraInfoDef() {
  static const std::string d = definition(
      "Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] D\nfloat64[9] K\n"
      "float64[9] R\nfloat64[12] P\nuint32 binning_x\nuint32 binning_y\nRegionOfInterest roi\n",
      {kHeaderDef, GPEIO_MSG_SEP "MSG: sensor_msgs/RegionOfInterest\nuint32 x_offset\nuint32 y_offset\n"
                   "uint32 height\nuint32 width\nbool do_rectify\n"});
  return d;
}
const std::string& poseStampedDef() {
  static const std::string d = definition(
      "Header header\ngeometry_msgs/Pose pose\n",
      {kHeaderDef, GPEIO_MSG_SEP "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n",
       GPEIO_MSG_SEP "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n", kQuaternionDef});
  return d;
}
#undef GPEIO_MSG_SEP

/// ROS1 serialization into a byte vector (little-endian, uint32-prefixed strings and arrays).
class Writer {
 public:
  template <class T>
  Writer& put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
    return *this;
  }
  Writer& str(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
    return *this;
  }
  Writer& time(Timestamp t, const char* what) {
    if (t < 0 || t / kSToNs > 0xFFFFFFFFll)
      throw std::invalid_argument(std::string(what) + " stamp " + std::to_string(t) +
                                  " ns outside ROS time [0, 2^32 s)");
    return put(static_cast<std::uint32_t>(t / kSToNs)).put(static_cast<std::uint32_t>(t % kSToNs));
  }
  Writer& header(Timestamp t, const char* frame, const char* what) {
    return put(std::uint32_t{0}).time(t, what).str(frame);
  }
  std::vector<std::uint8_t> b;
};

ros::Time recordTime(Timestamp t) {
  ros::Time r;
  r.fromNSec(static_cast<std::uint64_t>(std::max<Timestamp>(t, 1)));
  return r;
}

}  // namespace

struct RosbagWriter::Impl {
  rosbag::Bag bag;
  bool open = false;
  void write(const std::string& path, const std::string& topic, Timestamp t, const KnownType& k,
             const std::string& def, std::vector<std::uint8_t>&& bytes) {
    if (!open) throw std::logic_error(path + ": RosbagWriter used after close()");
    try {
      bag.write(topic, recordTime(t), detail::BagMessage{k.datatype, k.md5, def.c_str(), std::move(bytes)});
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": writing " + k.datatype + " on " + topic + " failed: " + e.what());
    }
  }
};

RosbagWriter::RosbagWriter(const std::string& path, bool overwrite, RosbagCompression compression)
    : path_(path), partial_(path + ".partial"), overwrite_(overwrite), impl_(std::make_unique<Impl>()) {
  if (std::filesystem::exists(path) && !overwrite)
    throw std::runtime_error(path + ": exists (refusing to overwrite)");
  std::error_code ec;
  std::filesystem::remove(partial_, ec);
  try {
    impl_->bag.open(partial_, rosbag::bagmode::Write);
    if (compression == RosbagCompression::Lz4) impl_->bag.setCompression(rosbag::compression::LZ4);
  } catch (const std::exception& e) {
    throw std::runtime_error(partial_ + ": cannot create the bag: " + e.what());
  }
  impl_->open = true;
}

RosbagWriter::~RosbagWriter() {
  if (!impl_->open) return;
  try {
    impl_->bag.close();
  } catch (...) {
  }
  std::error_code ec;
  std::filesystem::remove(partial_, ec);  // incomplete: never left looking finished
}

void RosbagWriter::writeEvents(const std::string& topic, Timestamp stamp, int width, int height,
                               const std::vector<Event>& events) {
  Writer w;
  w.header(stamp, "dvs", "EventArray").put(static_cast<std::uint32_t>(height)).put(static_cast<std::uint32_t>(width));
  w.put(static_cast<std::uint32_t>(events.size()));
  for (const Event& e : events) {
    w.put(e.x).put(e.y).time(e.t_ns, "event").put(static_cast<std::uint8_t>(e.polarity > 0));
  }
  impl_->write(path_, topic, stamp, kEventArray, eventArrayDef(), std::move(w.b));
}

void RosbagWriter::writeImu(const std::string& topic, const ImuSample& s) {
  Writer w;
  w.header(s.t_ns, "imu", "Imu");
  for (double q : {0.0, 0.0, 0.0, 1.0}) w.put(q);
  w.put(-1.0);  // orientation unknown (REP 145)
  for (int i = 0; i < 8; ++i) w.put(0.0);
  for (int k = 0; k < 3; ++k) w.put(s.gyro[k]);
  for (int i = 0; i < 9; ++i) w.put(0.0);
  for (int k = 0; k < 3; ++k) w.put(s.accel[k]);
  for (int i = 0; i < 9; ++i) w.put(0.0);
  impl_->write(path_, topic, s.t_ns, kImu, imuDef(), std::move(w.b));
}

void RosbagWriter::writeImage(const std::string& topic, Timestamp stamp, int width, int height,
                              const std::vector<std::uint8_t>& mono8) {
  if (width <= 0 || height <= 0 || mono8.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument(path_ + ": image of " + std::to_string(mono8.size()) + " bytes is not " +
                                std::to_string(width) + "x" + std::to_string(height) + " mono8");
  Writer w;
  w.header(stamp, "dvs", "Image").put(static_cast<std::uint32_t>(height)).put(static_cast<std::uint32_t>(width));
  w.str("mono8").put(std::uint8_t{0}).put(static_cast<std::uint32_t>(width));
  w.put(static_cast<std::uint32_t>(mono8.size()));
  w.b.insert(w.b.end(), mono8.begin(), mono8.end());
  impl_->write(path_, topic, stamp, kImage, imageDef(), std::move(w.b));
}

void RosbagWriter::writeCameraInfo(const std::string& topic, Timestamp stamp, const CameraModel& cam) {
  Writer w;
  w.header(stamp, "dvs", "CameraInfo").put(static_cast<std::uint32_t>(cam.height)).put(static_cast<std::uint32_t>(cam.width));
  std::vector<double> D;
  if (cam.distortion == Distortion::RadTan) {
    w.str("plumb_bob");
    D.assign(cam.dist.begin(), cam.dist.begin() + 5);
  } else if (cam.distortion == Distortion::Equidistant) {
    w.str("equidistant");
    D.assign(cam.dist.begin(), cam.dist.begin() + 4);
  } else {
    w.str("plumb_bob");
    D.assign(5, 0.0);
  }
  w.put(static_cast<std::uint32_t>(D.size()));
  for (double d : D) w.put(d);
  for (double k : {cam.fx, 0.0, cam.cx, 0.0, cam.fy, cam.cy, 0.0, 0.0, 1.0}) w.put(k);
  for (double r : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}) w.put(r);
  for (double p : {cam.fx, 0.0, cam.cx, 0.0, 0.0, cam.fy, cam.cy, 0.0, 0.0, 0.0, 1.0, 0.0}) w.put(p);
  for (int i = 0; i < 6; ++i) w.put(std::uint32_t{0});  // binning_x, binning_y, roi offsets and size
  w.put(std::uint8_t{0});                              // roi.do_rectify
  impl_->write(path_, topic, stamp, kCameraInfo, cameraInfoDef(), std::move(w.b));
}

void RosbagWriter::writePose(const std::string& topic, const StampedPose& p) {
  Writer w;
  w.header(p.t_ns, "world", "PoseStamped");
  const Vec3 t = p.T_w_b.translation();
  const Eigen::Quaterniond q = p.T_w_b.quat();
  for (double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) w.put(v);
  impl_->write(path_, topic, p.t_ns, kPoseStamped, poseStampedDef(), std::move(w.b));
}

void RosbagWriter::close() {
  if (!impl_->open) return;
  impl_->open = false;
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(partial_, ec);
    throw std::runtime_error(partial_ + ": finishing the bag failed: " + e.what());
  }
  std::error_code ec;
  std::filesystem::rename(partial_, path_, ec);
  if (ec) throw std::runtime_error(path_ + ": cannot rename " + partial_ + " to it: " + ec.message());
}

}  // namespace gpeio::io
