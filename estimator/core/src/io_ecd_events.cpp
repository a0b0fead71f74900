// events.txt: streaming reader (hand-written fast path + general slow path) and writer.
#include <charconv>
#include <limits>

#include "gpeio/core/io/ecd.h"

namespace gpeio::io {

namespace {

constexpr std::int64_t kPow10[10] = {1000000000, 100000000, 10000000, 1000000, 100000,
                                     10000,      1000,      100,      10,      1};

inline bool isDigit(char c) { return static_cast<unsigned char>(c - '0') < 10; }

/// The common form "<1-9 digits>.<1-9 digits> <x> <y> <0|1>" with single/multiple spaces
/// and optional trailing blanks. Anything else returns false (then the slow path decides).
inline bool parseFast(const char* p, const char* e, Event* ev) {
  std::int64_t sec = 0;
  const char* s = p;
  while (p < e && isDigit(*p)) sec = sec * 10 + (*p++ - '0');
  const long nint = p - s;
  if (nint < 1 || nint > 9 || p >= e || *p != '.') return false;
  ++p;
  std::int64_t frac = 0;
  s = p;
  while (p < e && isDigit(*p)) frac = frac * 10 + (*p++ - '0');
  const long nfrac = p - s;
  if (nfrac < 1 || nfrac > 9 || p >= e || *p != ' ') return false;
  while (p < e && *p == ' ') ++p;
  unsigned x = 0;
  s = p;
  while (p < e && isDigit(*p)) x = x * 10 + static_cast<unsigned>(*p++ - '0');
  if (p == s || p - s > 5 || x > 65535 || p >= e || *p != ' ') return false;
  while (p < e && *p == ' ') ++p;
  unsigned y = 0;
  s = p;
  while (p < e && isDigit(*p)) y = y * 10 + static_cast<unsigned>(*p++ - '0');
  if (p == s || p - s > 5 || y > 65535 || p >= e || *p != ' ') return false;
  while (p < e && *p == ' ') ++p;
  if (p >= e || (*p != '0' && *p != '1')) return false;
  const char pc = *p++;
  while (p < e && (*p == ' ' || *p == '\t')) ++p;
  if (p != e) return false;
  ev->t_ns = sec * 1000000000LL + frac * kPow10[nfrac];
  ev->x = static_cast<std::uint16_t>(x);
  ev->y = static_cast<std::uint16_t>(y);
  ev->polarity = pc == '1' ? 1 : -1;
  return true;
}

}  // namespace

EventReader::EventReader(const std::string& path, const EventReaderConfig& cfg)
    : EventReader(LineReader(path, LineReaderConfig{cfg.chunk_bytes, 1 << 16}), cfg) {}

EventReader::EventReader(LineReader lines, const EventReaderConfig& cfg)
    : lines_(std::move(lines)), cfg_(cfg), last_t_(std::numeric_limits<Timestamp>::min()) {
  if (cfg_.batch_size == 0) cfg_.batch_size = 1;
  if (cfg_.width < 0 || cfg_.height < 0 || cfg_.width > 65536 || cfg_.height > 65536)
    throw std::invalid_argument("EventReader: invalid sensor size");
}

bool EventReader::parseLineSlow(std::string_view line, Event* ev) {
  ++stats_.slow_path_lines;
  std::string_view f[4];
  requireFields(lines_, line, ' ', f, 4, "t x y p");
  const Timestamp t = fieldSeconds(lines_, f[0], "t");
  const std::int64_t x = fieldInt(lines_, f[1], "x");
  const std::int64_t y = fieldInt(lines_, f[2], "y");
  if (x < 0 || y < 0 || x > 65535 || y > 65535)
    lines_.fail("pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                ") out of range (0..65535)");
  if (f[3] != "0" && f[3] != "1")
    lines_.fail("polarity '" + std::string(f[3].substr(0, 20)) + "' is not 0 or 1");
  ev->t_ns = t;
  ev->x = static_cast<std::uint16_t>(x);
  ev->y = static_cast<std::uint16_t>(y);
  ev->polarity = f[3] == "1" ? 1 : -1;
  return true;
}

bool EventReader::next(std::vector<Event>& batch) {
  batch.clear();
  if (pending_) {
    std::exception_ptr p = pending_;
    pending_ = nullptr;
    done_ = true;
    std::rethrow_exception(p);
  }
  if (done_) return false;
  if (batch.capacity() < cfg_.batch_size) batch.reserve(cfg_.batch_size);
  const unsigned w = cfg_.width > 0 ? static_cast<unsigned>(cfg_.width) : 65536u;
  const unsigned h = cfg_.height > 0 ? static_cast<unsigned>(cfg_.height) : 65536u;
  std::string_view line;
  Event ev;
  try {
    while (batch.size() < cfg_.batch_size) {
      if (!lines_.next(line)) {
        done_ = true;
        break;
      }
      ++stats_.lines;
      if (!parseFast(line.data(), line.data() + line.size(), &ev)) {
        if (isBlankOrComment(line)) {
          ++stats_.comment_or_blank_lines;
          continue;
        }
        try {
          parseLineSlow(line, &ev);
        } catch (const ParseError& e) {
          if (!lines_.lastLineUnterminated()) throw;
          if (cfg_.skip_truncated_last_line) {
            ++stats_.truncated_lines_skipped;
            warnings_.push_back(e.file() + ":" + std::to_string(e.line()) +
                                ": skipped truncated last line (no newline at end of file): " +
                                e.message());
            done_ = true;
            break;
          }
          if (e.message().rfind("truncated last line", 0) == 0) throw;
          throw ParseError(e.file(), e.line(),
                           "truncated last line (no newline at end of file): " + e.message());
        }
      }
      if (ev.t_ns < last_t_) {
        lines_.fail("timestamp " + formatNsAsSeconds(ev.t_ns) + " s is smaller than the previous " +
                    formatNsAsSeconds(last_t_) + " s (events must be sorted by time)");
      }
      if (ev.x >= w || ev.y >= h) {
        lines_.fail("pixel (" + std::to_string(ev.x) + ", " + std::to_string(ev.y) +
                    ") outside the " + std::to_string(cfg_.width) + "x" +
                    std::to_string(cfg_.height) + " sensor");
      }
      last_t_ = ev.t_ns;
      batch.push_back(ev);
    }
  } catch (const ParseError&) {
    stats_.bytes = lines_.bytesConsumed();
    stats_.events += batch.size();
    if (batch.empty()) {
      done_ = true;
      throw;
    }
    pending_ = std::current_exception();
    return true;
  }
  stats_.bytes = lines_.bytesConsumed();
  stats_.events += batch.size();
  return !batch.empty();
}

std::vector<Event> readEvents(const std::string& path, const EventReaderConfig& cfg) {
  EventReader r(path, cfg);
  std::vector<Event> all, batch;
  while (r.next(batch)) all.insert(all.end(), batch.begin(), batch.end());
  return all;
}

// ------------------------------------------------------------------------------------------

EventWriter::EventWriter(const std::string& path, bool overwrite)
    : path_(path),
      f_(std::make_unique<OutputFile>(path, overwrite ? OutputFile::Mode::Replace
                                                      : OutputFile::Mode::Create)),
      buf_(1 << 20),
      last_t_(std::numeric_limits<Timestamp>::min()) {}

EventWriter::~EventWriter() = default;

void EventWriter::flush() {
  const std::size_t n = used_;
  used_ = 0;
  f_->write(std::string_view(buf_.data(), n));
}

void EventWriter::write(const Event* events, std::size_t n) {
  if (!f_) throw std::logic_error(path_ + ": EventWriter already closed");
  for (std::size_t i = 0; i < n; ++i) {
    const Event& e = events[i];
    if (e.polarity != 1 && e.polarity != -1)
      throw std::invalid_argument(path_ + ": event " + std::to_string(count_) + " has polarity " +
                                  std::to_string(int(e.polarity)) + " (must be +1 or -1)");
    if (e.t_ns < last_t_)
      throw std::invalid_argument(path_ + ": event " + std::to_string(count_) +
                                  " has a decreasing timestamp");
    last_t_ = e.t_ns;
    if (buf_.size() - used_ < 64) flush();
    char* p = buf_.data() + used_;
    p += formatNsAsSeconds(e.t_ns, p);
    *p++ = ' ';
    p = std::to_chars(p, p + 8, e.x).ptr;
    *p++ = ' ';
    p = std::to_chars(p, p + 8, e.y).ptr;
    *p++ = ' ';
    *p++ = e.polarity > 0 ? '1' : '0';
    *p++ = '\n';
    used_ = static_cast<std::size_t>(p - buf_.data());
    ++count_;
  }
}

void EventWriter::close() {
  if (!f_) return;
  flush();
  f_->commit();
  f_.reset();
}

void writeEvents(const std::string& path, const std::vector<Event>& events, bool overwrite) {
  EventWriter w(path, overwrite);
  w.write(events);
  w.close();
}

}  // namespace gpeio::io
