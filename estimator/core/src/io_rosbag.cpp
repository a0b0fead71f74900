#include "gpeio/core/io/rosbag.h"

#include <bzlib.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <roslz4/lz4s.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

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
    rc = roslz4_buffToBuffDecompress(reinterpret_cast<char*>(stored.data()),
                                     static_cast<unsigned int>(stored.size()),
                                     reinterpret_cast<char*>(out->data()), &got);
    if (rc != ROSLZ4_OK) { *why = "lz4 chunk data is corrupt (roslz4 error " + std::to_string(rc) + ")"; return false; }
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

struct RosbagReader::Impl {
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
  if (index_pos >= 0 && index_pos < size && !record_starts.count(index_pos))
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
    case Kind::Events: types[0] = &kEventArray; break;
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
          if ((width && e.x >= width) || (height && e.y >= height))
            throw Malformed{"event " + std::to_string(i) + " pixel (" + std::to_string(e.x) + ", " + std::to_string(e.y) +
                            ") outside the " + std::to_string(width) + "x" + std::to_string(height) + " sensor"};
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

}  // namespace gpeio::io
