#include "gpeio/core/io/aedat4.h"

#include <flatbuffers/flatbuffers.h>
#include <lz4frame.h>
#include <zstd.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <map>

namespace gpeio::io {

RecordError::RecordError(const std::string& file, const std::string& record, std::int64_t offset,
                         const std::string& message)
    : std::runtime_error(file + ": " + record +
                         (offset >= 0 ? " at byte " + std::to_string(offset) : std::string()) +
                         ": " + message),
      file_(file),
      record_(record),
      message_(message),
      offset_(offset) {}

namespace {

constexpr char kMagic[] = "#!AER-DAT4.0\r\n";
constexpr std::size_t kMagicLen = sizeof(kMagic) - 1;
constexpr double kDegToRad = M_PI / 180.0;
// Vtable slot of flatbuffer field i.
constexpr flatbuffers::voffset_t slot(int i) { return static_cast<flatbuffers::voffset_t>(4 + 2 * i); }

// Writers' buffers are not always a multiple of 8 long (the fixture's IOHeader is 3108
// bytes), so 8-byte fields may sit off alignment relative to the buffer start: bounds are
// verified, alignment is not (x86-64 and ARMv8 load unaligned scalars).
flatbuffers::Verifier::Options verifierOptions() {
  flatbuffers::Verifier::Options o;
  o.check_alignment = false;
  return o;
}

std::int32_t readI32(const std::uint8_t* p) {
  std::int32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// A verified flatbuffer vector or string at p (a uint32 length, then the elements): its
// length and first element. Read through bytes, not flatbuffers::Vector's members, because
// the vector need not be 4-byte aligned (see verifierOptions).
const std::uint8_t* vectorElements(const std::uint8_t* p, std::uint32_t* n) {
  *n = static_cast<std::uint32_t>(readI32(p));
  return p + 4;
}

// Decodes XML character entities of the header's attribute values.
std::string unescapeXml(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') { out += s[i]; continue; }
    const std::size_t e = s.find(';', i);
    if (e == std::string::npos) { out += s[i]; continue; }
    const std::string ent = s.substr(i + 1, e - i - 1);
    if (ent == "amp") out += '&';
    else if (ent == "lt") out += '<';
    else if (ent == "gt") out += '>';
    else if (ent == "quot") out += '"';
    else if (ent == "apos") out += '\'';
    else { out += s.substr(i, e - i + 1); }
    i = e;
  }
  return out;
}

std::string xmlAttr(const std::string& tag, const std::string& key) {
  const std::string k = key + "=\"";
  const std::size_t a = tag.find(k);
  if (a == std::string::npos) return {};
  const std::size_t b = tag.find('"', a + k.size());
  if (b == std::string::npos) return {};
  return unescapeXml(tag.substr(a + k.size(), b - a - k.size()));
}

bool parseInt64(const std::string& s, std::int64_t* v) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  *v = x;
  return true;
}

// The streams of the infoNode XML: <dv><node name="outInfo"><node name="ID"><attr key=..>V</attr>
// ... <node name="info"><attr key="sizeX">..</attr></node></node></node></dv>.
std::vector<Aedat4Stream> parseStreams(const std::string& xml, const std::string& file) {
  std::vector<Aedat4Stream> out;
  std::vector<std::string> stack;  // node names from the root
  std::size_t i = 0;
  auto bad = [&](const std::string& what) {
    throw RecordError(file, "header XML", -1, what + " (near character " + std::to_string(i) + ")");
  };
  while ((i = xml.find('<', i)) != std::string::npos) {
    const std::size_t close = xml.find('>', i);
    if (close == std::string::npos) bad("unterminated tag");
    const std::string tag = xml.substr(i + 1, close - i - 1);
    if (tag.rfind("node", 0) == 0) {
      if (tag.empty() || tag.back() != '/') stack.push_back(xmlAttr(tag, "name"));
      if (stack.size() == 2 && stack[0] == "outInfo") {
        Aedat4Stream s;
        std::int64_t id = -1;
        if (!parseInt64(stack[1], &id) || id < 0 || id > INT32_MAX)
          bad("stream node name '" + stack[1] + "' is not a non-negative integer");
        s.id = static_cast<int>(id);
        out.push_back(s);
      }
    } else if (tag.rfind("/node", 0) == 0) {
      if (stack.empty()) bad("unbalanced </node>");
      stack.pop_back();
    } else if (tag.rfind("attr", 0) == 0 && tag.back() != '/') {
      const std::size_t end = xml.find("</attr>", close);
      if (end == std::string::npos) bad("unterminated <attr>");
      const std::string key = xmlAttr(tag, "key");
      const std::string value = unescapeXml(xml.substr(close + 1, end - close - 1));
      if (stack.size() >= 2 && stack[0] == "outInfo" && !out.empty()) {
        Aedat4Stream& s = out.back();
        std::int64_t v = 0;
        auto num = [&](int* dst, std::int64_t hi) {
          if (!parseInt64(value, &v) || v < 0 || v > hi)
            bad("stream " + std::to_string(s.id) + " " + key + " = '" + value +
                "' is not an integer in [0, " + std::to_string(hi) + "]");
          *dst = static_cast<int>(v);
        };
        if (stack.size() == 2) {
          if (key == "typeIdentifier") s.type = value;
          else if (key == "originalOutputName") s.name = value;
          else if (key == "compression") s.compression = value;
        } else if (stack.size() == 3 && stack[2] == "info") {
          if (key == "sizeX") num(&s.width, 65535);
          else if (key == "sizeY") num(&s.height, 65535);
          else if (key == "source") s.source = value;
          else if (key == "tsOffset" && parseInt64(value, &v)) s.ts_offset_us = v;
        }
      }
      i = end + 7;
      continue;
    }
    i = close + 1;
  }
  return out;
}

const char* compressionName(int c) {
  switch (c) {
    case 0: return "none";
    case 1: return "lz4";
    case 2: return "lz4-high";
    case 3: return "zstd";
    case 4: return "zstd-high";
  }
  return "?";
}

// Verifies a size-prefixed flatbuffer with the 4-character identifier and returns its root
// table, or nullptr with *why set.
const flatbuffers::Table* sizePrefixedRoot(const std::vector<std::uint8_t>& buf, const char* ident,
                                           flatbuffers::Verifier** verifier_out,
                                           std::unique_ptr<flatbuffers::Verifier>& holder,
                                           std::string* why) {
  if (buf.size() < 12) { *why = "flatbuffer of " + std::to_string(buf.size()) + " bytes is too short"; return nullptr; }
  const std::uint32_t size = static_cast<std::uint32_t>(readI32(buf.data()));
  if (size > buf.size() - 4) {
    *why = "flatbuffer size prefix " + std::to_string(size) + " exceeds the " +
           std::to_string(buf.size() - 4) + " bytes present";
    return nullptr;
  }
  const std::uint8_t* body = buf.data() + 4;
  if (std::memcmp(body + 4, ident, 4) != 0) {
    *why = "flatbuffer identifier is '" + std::string(reinterpret_cast<const char*>(body + 4), 4) +
           "', expected '" + ident + "'";
    return nullptr;
  }
  holder = std::make_unique<flatbuffers::Verifier>(body, size, verifierOptions());
  const std::uint32_t root = static_cast<std::uint32_t>(readI32(body));
  if (root < 8 || root > size - 4) {
    *why = "flatbuffer root offset " + std::to_string(root) + " is outside the buffer";
    return nullptr;
  }
  const auto* t = reinterpret_cast<const flatbuffers::Table*>(body + root);
  if (!t->VerifyTableStart(*holder)) { *why = "flatbuffer root table is malformed"; return nullptr; }
  *verifier_out = holder.get();
  return t;
}

}  // namespace

Aedat4Reader::Aedat4Reader(const std::string& path, const Aedat4ReaderConfig& cfg)
    : path_(path), cfg_(cfg), f_(nullptr, &std::fclose) {
  f_.reset(std::fopen(path.c_str(), "rb"));
  if (!f_) throw RecordError(path, "file", -1, std::string("cannot open: ") + std::strerror(errno));
  if (fseeko(f_.get(), 0, SEEK_END) != 0) throw RecordError(path, "file", -1, "cannot seek");
  file_size_ = ftello(f_.get());
  std::rewind(f_.get());
  std::uint8_t pre[kMagicLen + 4];
  const std::size_t got = std::fread(pre, 1, sizeof(pre), f_.get());
  if (got < kMagicLen || std::memcmp(pre, kMagic, kMagicLen) != 0)
    throw RecordError(path, "header", 0, "not an AEDAT4 file (no '#!AER-DAT4.0' magic in the first " +
                                             std::to_string(kMagicLen) + " bytes)");
  if (got < sizeof(pre))
    throw RecordError(path, "header", kMagicLen, "truncated: the file ends inside the header size");
  const std::int32_t hsize = readI32(pre + kMagicLen);
  if (hsize < 12 || static_cast<std::size_t>(hsize) > cfg_.max_header_bytes)
    throw RecordError(path, "header", kMagicLen,
                      "header size " + std::to_string(hsize) + " outside [12, " +
                          std::to_string(cfg_.max_header_bytes) + "]");
  if (static_cast<std::int64_t>(sizeof(pre)) + hsize > file_size_)
    throw RecordError(path, "header", sizeof(pre),
                      "truncated: header of " + std::to_string(hsize) + " bytes, only " +
                          std::to_string(file_size_ - static_cast<std::int64_t>(sizeof(pre))) +
                          " bytes follow");
  std::vector<std::uint8_t> h(static_cast<std::size_t>(hsize));
  if (std::fread(h.data(), 1, h.size(), f_.get()) != h.size())
    throw RecordError(path, "header", sizeof(pre), "read error");
  first_packet_pos_ = static_cast<std::int64_t>(sizeof(pre)) + hsize;

  // IOHeader: compression (int32 enum, slot 0), dataTablePosition (int64, slot 1, -1 = none),
  // infoNode (string, slot 2); root offset then identifier "IOHE", not size-prefixed.
  auto bad = [&](const std::string& what) { throw RecordError(path, "header", sizeof(pre), what); };
  if (std::memcmp(h.data() + 4, "IOHE", 4) != 0) bad("IOHeader identifier is not 'IOHE'");
  flatbuffers::Verifier v(h.data(), h.size(), verifierOptions());
  const std::uint32_t root = static_cast<std::uint32_t>(readI32(h.data()));
  if (root < 8 || root > h.size() - 4) bad("IOHeader root offset out of range");
  const auto* t = reinterpret_cast<const flatbuffers::Table*>(h.data() + root);
  if (!t->VerifyTableStart(v) || !t->VerifyField<std::int32_t>(v, slot(0), 4) ||
      !t->VerifyField<std::int64_t>(v, slot(1), 8) || !t->VerifyOffset(v, slot(2)) ||
      !v.VerifyString(t->GetPointer<const flatbuffers::String*>(slot(2))))
    bad("IOHeader flatbuffer is malformed");
  compression_ = t->GetField<std::int32_t>(slot(0), 0);
  if (compression_ < 0 || compression_ > 4)
    bad("compression " + std::to_string(compression_) +
        " unknown (allowed 0 none, 1 lz4, 2 lz4-high, 3 zstd, 4 zstd-high)");
  compression_name_ = compressionName(compression_);
  data_table_pos_ = t->GetField<std::int64_t>(slot(1), -1);
  if (data_table_pos_ != -1 && data_table_pos_ < first_packet_pos_)
    bad("data table position " + std::to_string(data_table_pos_) + " is inside the header (packets start at byte " +
        std::to_string(first_packet_pos_) + ")");
  const auto* info = t->GetPointer<const std::uint8_t*>(slot(2));
  if (!info) bad("IOHeader has no stream description (infoNode)");
  std::uint32_t info_len = 0;
  const auto* info_chars = reinterpret_cast<const char*>(vectorElements(info, &info_len));
  streams_ = parseStreams(std::string(info_chars, info_len), path);
  if (streams_.empty()) bad("the header declares no streams");
  std::map<int, int> seen;
  for (const auto& s : streams_)
    if (seen[s.id]++) bad("stream id " + std::to_string(s.id) + " declared twice");
  pos_ = first_packet_pos_;
}

Aedat4Reader::~Aedat4Reader() = default;

void Aedat4Reader::fail(const std::string& message) const {
  throw RecordError(path_, "packet " + std::to_string(packet_index_), packet_pos_, message);
}

void Aedat4Reader::select(Kind kind) {
  if (kind_ == kind) return;
  if (kind_ != Kind::None)
    throw std::logic_error(path_ + ": an Aedat4Reader delivers one kind of record; open another reader");
  const char* type = kind == Kind::Events ? "EVTS" : kind == Kind::Imu ? "IMUS" : "FRME";
  std::vector<const Aedat4Stream*> cands;
  for (const auto& s : streams_)
    if ((cfg_.stream_id < 0 && s.type == type) || s.id == cfg_.stream_id) cands.push_back(&s);
  if (cfg_.stream_id >= 0 && cands.empty())
    throw RecordError(path_, "header", -1, "stream_id " + std::to_string(cfg_.stream_id) + " is not declared");
  if (cfg_.stream_id >= 0 && cands[0]->type != type)
    throw RecordError(path_, "header", -1, "stream " + std::to_string(cfg_.stream_id) + " is " +
                                               cands[0]->type + ", not " + type);
  if (cands.size() > 1) {
    std::string ids;
    for (const auto* s : cands) ids += " " + std::to_string(s->id);
    throw RecordError(path_, "header", -1, std::string("several ") + type + " streams (ids" + ids +
                                               "): choose one with stream_id");
  }
  kind_ = kind;
  selected_ = cands.empty() ? nullptr : cands[0];
  if (!selected_) done_ = true;  // no such stream: an empty sequence
}

std::int64_t Aedat4Reader::packetsEnd() const {
  return data_table_pos_ >= 0 ? std::min(data_table_pos_, file_size_) : file_size_;
}

void Aedat4Reader::checkEnd(std::int64_t pos, std::int64_t index) const {
  // A file cut at a packet boundary must not pass for a complete one.
  if (data_table_pos_ > file_size_ && pos >= file_size_)
    throw RecordError(path_, "packet " + std::to_string(index), pos,
                      "truncated: the file ends at byte " + std::to_string(file_size_) +
                          " but the header puts the data table at byte " + std::to_string(data_table_pos_));
}

bool Aedat4Reader::loadPacket() {
  const std::int64_t end = packetsEnd();
  while (true) {
    if (pos_ >= end) {
      checkEnd(pos_, packet_index_ + 1);
      return false;
    }
    ++packet_index_;
    packet_pos_ = pos_;
    if (end - pos_ < 8)
      fail("truncated packet header (" + std::to_string(end - pos_) + " of 8 bytes)");
    std::uint8_t ph[8];
    if (fseeko(f_.get(), pos_, SEEK_SET) != 0 || std::fread(ph, 1, 8, f_.get()) != 8)
      fail("read error in the packet header");
    const std::int32_t id = readI32(ph), size = readI32(ph + 4);
    bool known = false;
    for (const auto& s : streams_) known |= s.id == id;
    if (!known) fail("stream id " + std::to_string(id) + " is not declared in the header");
    if (size <= 0 || static_cast<std::size_t>(size) > cfg_.max_packet_bytes)
      fail("packet size " + std::to_string(size) + " outside [1, " +
           std::to_string(cfg_.max_packet_bytes) + "]");
    if (size > end - pos_ - 8)
      fail("truncated: packet of " + std::to_string(size) + " bytes, only " +
           std::to_string(end - pos_ - 8) + " bytes left before " +
           (end == data_table_pos_ ? "the data table" : "the end of the file"));
    pos_ += 8 + size;
    if (id != selected_->id) continue;
    stored_.resize(static_cast<std::size_t>(size));
    if (std::fread(stored_.data(), 1, stored_.size(), f_.get()) != stored_.size())
      fail("read error in the packet body");
    if (compression_ == 0) {
      body_.swap(stored_);
    } else if (compression_ <= 2) {
      LZ4F_dctx* ctx = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) fail("LZ4 context failed");
      std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> guard(ctx, &LZ4F_freeDecompressionContext);
      body_.clear();
      std::size_t in_pos = 0, ret = 1;
      std::uint8_t out[1 << 16];
      while (in_pos < stored_.size() && ret != 0) {
        std::size_t out_n = sizeof(out), in_n = stored_.size() - in_pos;
        ret = LZ4F_decompress(ctx, out, &out_n, stored_.data() + in_pos, &in_n, nullptr);
        if (LZ4F_isError(ret)) fail(std::string("LZ4 data is corrupt: ") + LZ4F_getErrorName(ret));
        if (body_.size() + out_n > cfg_.max_decompressed_bytes)
          fail("decompressed packet exceeds " + std::to_string(cfg_.max_decompressed_bytes) + " bytes");
        body_.insert(body_.end(), out, out + out_n);
        in_pos += in_n;
        if (in_n == 0 && out_n == 0) break;
      }
      if (ret != 0) fail("LZ4 frame is incomplete");
    } else {
      std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> ctx(ZSTD_createDCtx(), &ZSTD_freeDCtx);
      ZSTD_inBuffer in{stored_.data(), stored_.size(), 0};
      body_.clear();
      std::uint8_t out[1 << 16];
      while (true) {
        ZSTD_outBuffer ob{out, sizeof(out), 0};
        const std::size_t ret = ZSTD_decompressStream(ctx.get(), &ob, &in);
        if (ZSTD_isError(ret)) fail(std::string("zstd data is corrupt: ") + ZSTD_getErrorName(ret));
        if (body_.size() + ob.pos > cfg_.max_decompressed_bytes)
          fail("decompressed packet exceeds " + std::to_string(cfg_.max_decompressed_bytes) + " bytes");
        body_.insert(body_.end(), out, out + ob.pos);
        if (ret == 0 && in.pos == in.size) break;  // last frame complete, input used up
        // Input used up, output not full: the decoder is waiting for bytes that are not there.
        if (in.pos == in.size && ob.pos < ob.size) fail("zstd frame is incomplete");
      }
    }
    return true;
  }
}

const flatbuffers::Table* Aedat4Reader::root(const char* ident,
                                             std::unique_ptr<flatbuffers::Verifier>& verifier) const {
  flatbuffers::Verifier* v = nullptr;
  std::string why;
  const flatbuffers::Table* t = sizePrefixedRoot(body_, ident, &v, verifier, &why);
  if (!t) fail(why);
  return t;
}

Timestamp Aedat4Reader::stampNs(std::int64_t t_us, const char* what, std::uint32_t index,
                                bool strictly_increasing) {
  auto where = [&] { return std::string(what) + " " + std::to_string(index) + ": timestamp " + std::to_string(t_us) + " us "; };
  if (t_us < 0 || t_us > INT64_MAX / 1000) fail(where() + "outside [0, 9.2e15]");
  const Timestamp t_ns = t_us * 1000;
  if (t_ns < last_t_ || (strictly_increasing && t_ns == last_t_))
    fail(where() + (strictly_increasing ? "is not after" : "is before") + " the previous one's " +
         std::to_string(last_t_ / 1000) + " us (the stream must be in time order)");
  last_t_ = t_ns;
  return t_ns;
}

void Aedat4Reader::decodeEvents() {
  // EventPacket (identifier EVTS): elements, slot 0, a vector of 16-byte structs
  // { int64 timestamp_us; int16 x; int16 y; bool on; 3 bytes padding }.
  std::unique_ptr<flatbuffers::Verifier> v;
  const flatbuffers::Table* t = root("EVTS", v);
  if (!t->VerifyOffset(*v, slot(0))) fail("event vector offset is malformed");
  const auto* vec = t->GetPointer<const std::uint8_t*>(slot(0));
  if (vec && !v->VerifyVectorOrString(vec, 16)) fail("event vector is malformed");
  events_.clear();
  cursor_ = 0;
  if (!vec) return;
  const std::uint32_t n = flatbuffers::ReadScalar<std::uint32_t>(vec);
  events_.resize(n);
  const std::uint8_t* p = vec + 4;
  for (std::uint32_t i = 0; i < n; ++i, p += 16) {
    std::int64_t t_us;
    std::int16_t x, y;
    std::memcpy(&t_us, p, 8);
    std::memcpy(&x, p + 8, 2);
    std::memcpy(&y, p + 10, 2);
    const Timestamp t_ns = stampNs(t_us, "event", i, false);
    auto where = [&] { return "event " + std::to_string(i) + ": "; };
    if (x < 0 || y < 0 || (selected_->width > 0 && x >= selected_->width) ||
        (selected_->height > 0 && y >= selected_->height))
      fail(where() + "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") outside the " +
           std::to_string(selected_->width) + "x" + std::to_string(selected_->height) + " sensor");
    if (p[12] > 1) fail(where() + "polarity byte " + std::to_string(p[12]) + " is not 0 or 1");
    events_[i] = Event{t_ns, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                       static_cast<std::int8_t>(p[12] ? 1 : -1)};
  }
}

void Aedat4Reader::decodeImu() {
  // IMUPacket (identifier IMUS): elements, slot 0, a vector of IMU tables with int64
  // timestamp (slot 0), float temperature (1), accelerometer X/Y/Z in g (2-4), gyroscope
  // X/Y/Z in deg/s (5-7), magnetometer X/Y/Z (8-10, unused).
  std::unique_ptr<flatbuffers::Verifier> v;
  const flatbuffers::Table* t = root("IMUS", v);
  if (!t->VerifyOffset(*v, slot(0))) fail("IMU vector offset is malformed");
  const auto* vec = t->GetPointer<const std::uint8_t*>(slot(0));
  if (vec && !v->VerifyVectorOrString(vec, sizeof(flatbuffers::uoffset_t))) fail("IMU vector is malformed");
  imu_.clear();
  cursor_ = 0;
  if (!vec) return;
  std::uint32_t n = 0;
  const std::uint8_t* offsets = vectorElements(vec, &n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::string where = "IMU sample " + std::to_string(i) + ": ";
    const std::uint8_t* at = offsets + 4 * static_cast<std::size_t>(i);
    const auto* s = reinterpret_cast<const flatbuffers::Table*>(at + static_cast<std::uint32_t>(readI32(at)));
    bool ok = s->VerifyTableStart(*v) && s->VerifyField<std::int64_t>(*v, slot(0), 8);
    for (int k = 1; k <= 10 && ok; ++k) ok = s->VerifyField<float>(*v, slot(k), 4);
    if (!ok || !v->EndTable()) fail(where + "table is malformed");
    ImuSample m;
    m.t_ns = stampNs(s->GetField<std::int64_t>(slot(0), 0), "IMU sample", i, true);
    for (int k = 0; k < 3; ++k) {
      const float a = s->GetField<float>(slot(2 + k), 0.f), g = s->GetField<float>(slot(5 + k), 0.f);
      if (!std::isfinite(a) || !std::isfinite(g))
        fail(where + "accelerometer/gyroscope value is not finite (axis " + std::to_string(k) + ")");
      m.accel[k] = static_cast<double>(a) * kStandardGravity;
      m.gyro[k] = static_cast<double>(g) * kDegToRad;
    }
    imu_.push_back(m);
  }
}

void Aedat4Reader::decodeFrame() {
  // Frame (identifier FRME): int64 timestamp (slot 0), start/end of frame (1, 2), start/end
  // of exposure (3, 4), int8 format (5: 0 gray, 16 BGR, 24 BGRA), int16 sizeX/sizeY (6, 7),
  // int16 positionX/positionY (8, 9), pixels [uint8] (10).
  std::unique_ptr<flatbuffers::Verifier> v;
  const flatbuffers::Table* t = root("FRME", v);
  bool ok = true;
  for (int k = 0; k <= 4 && ok; ++k) ok = t->VerifyField<std::int64_t>(*v, slot(k), 8);
  ok = ok && t->VerifyField<std::int8_t>(*v, slot(5), 1);
  for (int k = 6; k <= 9 && ok; ++k) ok = t->VerifyField<std::int16_t>(*v, slot(k), 2);
  if (!ok || !t->VerifyOffset(*v, slot(10))) fail("frame table is malformed");
  const auto* px = t->GetPointer<const std::uint8_t*>(slot(10));
  if (px && !v->VerifyVectorOrString(px, 1)) fail("frame pixel vector is malformed");
  frames_.clear();
  cursor_ = 0;
  RecordedFrame fr;
  fr.t_ns = stampNs(t->GetField<std::int64_t>(slot(0), 0), "frame", 0, true);
  const int format = t->GetField<std::int8_t>(slot(5), 0);
  if (format == 0) { fr.channels = 1; fr.encoding = "mono8"; }
  else if (format == 16) { fr.channels = 3; fr.encoding = "bgr8"; }
  else if (format == 24) { fr.channels = 4; fr.encoding = "bgra8"; }
  else fail("frame format " + std::to_string(format) + " unknown (allowed 0 gray, 16 BGR, 24 BGRA)");
  fr.width = t->GetField<std::int16_t>(slot(6), 0);
  fr.height = t->GetField<std::int16_t>(slot(7), 0);
  if (fr.width <= 0 || fr.height <= 0)
    fail("frame size " + std::to_string(fr.width) + "x" + std::to_string(fr.height) + " is not positive");
  const std::size_t need = static_cast<std::size_t>(fr.width) * fr.height * fr.channels;
  std::uint32_t have = 0;
  const std::uint8_t* pixels = px ? vectorElements(px, &have) : nullptr;
  if (have != need)
    fail("frame of " + std::to_string(fr.width) + "x" + std::to_string(fr.height) + "x" +
         std::to_string(fr.channels) + " needs " + std::to_string(need) + " pixel bytes, has " +
         std::to_string(have));
  if (px) fr.pixels.assign(pixels, pixels + have);
  frames_.push_back(std::move(fr));
}

template <class T>
bool Aedat4Reader::pull(std::vector<T>& src, std::vector<T>& batch, std::size_t max,
                        void (Aedat4Reader::*decode)()) {
  batch.clear();
  if (max == 0) throw std::invalid_argument(path_ + ": a batch must hold at least one record");
  while (batch.size() < max) {
    if (cursor_ < src.size()) {
      takeFrom(src, &cursor_, batch, max);
    } else if (done_ || !loadPacket()) {
      done_ = true;
      break;
    } else {
      (this->*decode)();
    }
  }
  return !batch.empty();
}

bool Aedat4Reader::nextEvents(std::vector<Event>& batch, std::size_t max) {
  select(Kind::Events);
  return pull(events_, batch, max, &Aedat4Reader::decodeEvents);
}

bool Aedat4Reader::nextImu(std::vector<ImuSample>& batch, std::size_t max) {
  select(Kind::Imu);
  return pull(imu_, batch, max, &Aedat4Reader::decodeImu);
}

bool Aedat4Reader::nextFrame(RecordedFrame& frame) {
  select(Kind::Frames);
  while (cursor_ == frames_.size()) {
    if (done_ || !loadPacket()) { done_ = true; return false; }
    decodeFrame();
  }
  frame = std::move(frames_[cursor_++]);
  return true;
}

std::vector<Aedat4StreamCount> Aedat4Reader::countPackets() {
  std::vector<Aedat4StreamCount> out;
  for (const auto& s : streams_) out.push_back({s, 0, 0});
  const std::int64_t end = packetsEnd();
  std::int64_t pos = first_packet_pos_, index = 0;
  for (; pos < end; ++index) {
    const std::string rec = "packet " + std::to_string(index);
    if (end - pos < 8) throw RecordError(path_, rec, pos, "truncated packet header");
    std::uint8_t ph[8];
    if (fseeko(f_.get(), pos, SEEK_SET) != 0 || std::fread(ph, 1, 8, f_.get()) != 8)
      throw RecordError(path_, rec, pos, "read error");
    const std::int32_t id = readI32(ph), size = readI32(ph + 4);
    Aedat4StreamCount* c = nullptr;
    for (auto& x : out) if (x.stream.id == id) c = &x;
    if (!c) throw RecordError(path_, rec, pos, "stream id " + std::to_string(id) + " is not declared in the header");
    if (size <= 0 || size > end - pos - 8)
      throw RecordError(path_, rec, pos, "packet size " + std::to_string(size) + " outside [1, " +
                                             std::to_string(end - pos - 8) + "] (truncated or corrupt)");
    ++c->packets;
    c->stored_bytes += static_cast<std::uint64_t>(size);
    pos += 8 + size;
  }
  checkEnd(pos, index);
  return out;
}

}  // namespace gpeio::io
