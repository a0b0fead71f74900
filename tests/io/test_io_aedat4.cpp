// AEDAT4 reader on the real DAVIS346 fixture and on damaged copies of it.
#include <gtest/gtest.h>

#include <lz4frame.h>
#include <zstd.h>

#include <cmath>

#include "gpeio/core/io/aedat4.h"
#include "gpeio/core/io/detect.h"
#include "recording_test_util.h"
#include "test_support.h"

namespace gpeio::io {
namespace {

const char* kFixture = "real/davis346_lab.aedat4";

test::RecordingContents readAll(const std::string& path, std::size_t batch = 4096) {
  return test::readRecording<Aedat4Reader>(path, batch);
}

TEST(IoAedat4, ReadsTheHeaderStreamsOfTheDavis346Recording) {
  GPEIO_REQUIRE_SHARED_DATA();
  Aedat4Reader r(test::sharedDataPath(kFixture));
  EXPECT_EQ(r.compression(), "lz4");
  ASSERT_EQ(r.streams().size(), 4u);
  const char* types[] = {"EVTS", "FRME", "IMUS", "TRIG"};
  const char* names[] = {"events", "frames", "imu", "triggers"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(r.streams()[i].id, i);
    EXPECT_EQ(r.streams()[i].type, types[i]);
    EXPECT_EQ(r.streams()[i].name, names[i]);
    EXPECT_EQ(r.streams()[i].source, "DAVIS346_00000104");
  }
  EXPECT_EQ(r.streams()[0].width, 346);
  EXPECT_EQ(r.streams()[0].height, 260);
  const auto counts = r.countPackets();
  ASSERT_EQ(counts.size(), 4u);
  EXPECT_EQ(counts[0].packets, 13u);
  EXPECT_EQ(counts[1].packets, 3u);
  EXPECT_EQ(counts[2].packets, 13u);
  EXPECT_EQ(counts[3].packets, 11u);
}

TEST(IoAedat4, GivesTheFixturesEventsImuAndFramesInSiUnits) {
  GPEIO_REQUIRE_SHARED_DATA();
  const test::RecordingContents all = readAll(test::sharedDataPath(kFixture));
  ASSERT_EQ(all.events.size(), 117667u);
  std::size_t on = 0;
  for (std::size_t i = 0; i < all.events.size(); ++i) {
    on += all.events[i].polarity > 0;
    ASSERT_LT(all.events[i].x, 346);
    ASSERT_LT(all.events[i].y, 260);
    if (i) {
      ASSERT_GE(all.events[i].t_ns, all.events[i - 1].t_ns);
    }
  }
  EXPECT_EQ(on, 72363u);
  EXPECT_EQ(all.events.front().t_ns % 1000, 0);  // microsecond stamps
  EXPECT_NEAR(toSeconds(all.events.back().t_ns - all.events.front().t_ns), 0.130, 0.0015);

  ASSERT_EQ(all.imu.size(), 130u);
  for (std::size_t i = 1; i < all.imu.size(); ++i)
    EXPECT_NEAR(toSeconds(all.imu[i].t_ns - all.imu[i - 1].t_ns), 1e-3, 1e-4);
  double mean_norm = 0;
  for (const auto& m : all.imu) mean_norm += m.accel.norm() / all.imu.size();
  EXPECT_NEAR(mean_norm, 0.995 * kStandardGravity, 0.05);  // README: about 0.995 g at rest
  for (const auto& m : all.imu) EXPECT_LT(m.gyro.norm(), 0.5);  // rad/s, not deg/s

  ASSERT_EQ(all.frames.size(), 3u);
  for (const auto& f : all.frames) {
    EXPECT_EQ(f.width, 346);
    EXPECT_EQ(f.height, 260);
    EXPECT_EQ(f.encoding, "mono8");
    EXPECT_EQ(f.pixels.size(), 346u * 260u);
  }
  EXPECT_NEAR(toSeconds(all.frames[1].t_ns - all.frames[0].t_ns), 0.040, 0.002);  // 25 Hz
}

TEST(IoAedat4, BatchSizeDoesNotChangeTheEvents) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string path = test::sharedDataPath(kFixture);
  const auto a = readAll(path, 1).events, b = readAll(path, 1 << 20).events;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].t_ns, b[i].t_ns);
    ASSERT_EQ(a[i].x, b[i].x);
  }
}

TEST(IoAedat4, RefusesToMixRecordKindsOnOneReader) {
  GPEIO_REQUIRE_SHARED_DATA();
  Aedat4Reader r(test::sharedDataPath(kFixture));
  std::vector<Event> b;
  ASSERT_TRUE(r.nextEvents(b, 10));
  std::vector<ImuSample> m;
  EXPECT_THROW(r.nextImu(m, 10), std::logic_error);
}

TEST(IoAedat4, NamesTheFileWhenItIsMissingOrNotAedat4) {
  const std::string dir = test::makeTempDir("aedat4_missing");
  EXPECT_FALSE(test::returnsOrRecordError([&] { Aedat4Reader r(dir + "/none.aedat4"); },
                                          dir + "/none.aedat4", "file"));
  const std::string p = test::writeBytes(dir + "/text.aedat4", "1.0 2 3 1\n");
  EXPECT_FALSE(test::returnsOrRecordError([&] { Aedat4Reader r(p); }, p, "header"));
}

// Reads everything; true if that worked, false on a RecordError naming the file.
bool readsOrNamesTheFile(const std::string& path, const std::string& record = "") {
  return test::returnsOrRecordError([&] { readAll(path); }, path, record);
}

TEST(IoAedat4, EveryCutOfTheHeaderRegionIsATruncationError) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string bytes = test::readBytes(test::sharedDataPath(kFixture));
  const std::size_t first_packet = 18 + static_cast<std::size_t>(test::int32At(bytes, 14));
  const std::string dir = test::makeTempDir("aedat4_cut_header");
  const std::string p = dir + "/cut.aedat4";
  for (std::size_t n = 0; n <= first_packet + 8; ++n) {
    SCOPED_TRACE(n);
    test::writeBytes(p, bytes.substr(0, n));
    EXPECT_FALSE(readsOrNamesTheFile(p, n < first_packet ? "header" : "packet"));
  }
}

TEST(IoAedat4, CutsInsideThePacketsNameThePacket) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string bytes = test::readBytes(test::sharedDataPath(kFixture));
  const std::string dir = test::makeTempDir("aedat4_cut_packets");
  const std::string p = dir + "/cut.aedat4";
  // Packet 1 (events) starts at 3226, packet 5 (a frame) at 166364, all packets end at the
  // data table (1190063): cuts at, inside and just after packet boundaries, and in the table.
  for (std::size_t n : {3226u, 3230u, 3234u, 50000u, 166364u, 200000u, 1190063u, 1190100u}) {
    SCOPED_TRACE(n);
    test::writeBytes(p, bytes.substr(0, n));
    try {
      readAll(p);
      if (n < 1190063u) ADD_FAILURE() << "a cut at " << n << " passed as complete";
    } catch (const RecordError& e) {
      EXPECT_EQ(e.file(), p);
      EXPECT_EQ(e.record().rfind("packet ", 0), 0u) << e.what();
      EXPECT_GE(e.offset(), 3126) << e.what();
    }
  }
}

TEST(IoAedat4, AbsurdSizesInHeadersAreRejectedBeforeAllocating) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string bytes = test::readBytes(test::sharedDataPath(kFixture));
  const std::string dir = test::makeTempDir("aedat4_sizes");
  for (std::int32_t v : {INT32_MAX, -1, 0, 5}) {
    SCOPED_TRACE(v);
    std::string b = bytes;
    test::putInt32(b, 14, v);  // IOHeader size
    const std::string p = test::writeBytes(dir + "/h.aedat4", b);
    EXPECT_FALSE(readsOrNamesTheFile(p, "header"));
    b = bytes;
    test::putInt32(b, 3126 + 4, v);  // size of packet 0 (5: packet 1 then starts mid-data)
    test::writeBytes(p, b);
    EXPECT_FALSE(readsOrNamesTheFile(p, v == 5 ? "packet 1" : "packet 0"));
    b = bytes;
    test::putInt32(b, 3126, v);  // stream id of packet 0
    test::writeBytes(p, b);
    EXPECT_FALSE(readsOrNamesTheFile(p, "packet 0"));
  }
}

TEST(IoAedat4, FlippedBytesGiveAnErrorOrValidRecordsNeverACrash) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string bytes = test::readBytes(test::sharedDataPath(kFixture));
  const std::string dir = test::makeTempDir("aedat4_flip");
  const std::string p = dir + "/f.aedat4";
  // Every byte of the IOHeader flatbuffer before its XML text, then a spread over the packets.
  std::vector<std::size_t> at;
  for (std::size_t i = 14; i < 80; ++i) at.push_back(i);
  for (std::size_t i = 3126; i < bytes.size(); i += 9973) at.push_back(i);
  const std::size_t errors = test::flippedByteErrors<Aedat4Reader>(bytes, at, p);
  EXPECT_GT(errors, at.size() / 2);  // LZ4 frames carry checksums of their blocks or the stream
}

// The fixture with every packet re-stored as zstd (compression 3) or raw (0), and no data
// table (position -1, as a recording that was not finalised): the same records come out.
std::string restored(const std::string& bytes, int compression) {
  const std::size_t first = 18 + static_cast<std::size_t>(test::int32At(bytes, 14));
  std::string out = bytes.substr(0, first);
  test::putInt32(out, 46, compression);  // IOHeader slot 0 (the fixture's vtable puts it here)
  const std::int64_t none = -1;
  std::memcpy(&out[54], &none, 8);       // IOHeader slot 1, dataTablePosition
  for (std::size_t pos = first; pos < 1190063;) {
    const std::int32_t id = test::int32At(bytes, pos), size = test::int32At(bytes, pos + 4);
    LZ4F_dctx* ctx = nullptr;
    LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION);
    std::string raw(4 << 20, '\0');
    std::size_t raw_n = raw.size(), in_n = static_cast<std::size_t>(size);
    EXPECT_EQ(LZ4F_decompress(ctx, &raw[0], &raw_n, bytes.data() + pos + 8, &in_n, nullptr), 0u);
    LZ4F_freeDecompressionContext(ctx);
    raw.resize(raw_n);
    std::string stored = raw;
    if (compression == 3) {
      stored.resize(ZSTD_compressBound(raw.size()));
      stored.resize(ZSTD_compress(&stored[0], stored.size(), raw.data(), raw.size(), 3));
    }
    std::string ph(8, '\0');
    test::putInt32(ph, 0, id);
    test::putInt32(ph, 4, static_cast<std::int32_t>(stored.size()));
    out += ph + stored;
    pos += 8 + static_cast<std::size_t>(size);
  }
  return out;
}

TEST(IoAedat4, ZstdAndUncompressedPacketsGiveTheSameRecords) {
  GPEIO_REQUIRE_SHARED_DATA();
  const std::string path = test::sharedDataPath(kFixture);
  const std::string bytes = test::readBytes(path);
  const auto ref = readAll(path);
  const std::string dir = test::makeTempDir("aedat4_restored");
  for (int c : {3, 0}) {
    SCOPED_TRACE(c);
    const std::string p = test::writeBytes(dir + "/r.aedat4", restored(bytes, c));
    EXPECT_EQ(Aedat4Reader(p).compression(), c == 3 ? "zstd" : "none");
    const auto all = readAll(p);
    ASSERT_EQ(all.events.size(), ref.events.size());
    for (std::size_t i = 0; i < all.events.size(); ++i) {
      ASSERT_EQ(all.events[i].t_ns, ref.events[i].t_ns);
      ASSERT_EQ(all.events[i].x, ref.events[i].x);
      ASSERT_EQ(all.events[i].polarity, ref.events[i].polarity);
    }
    ASSERT_EQ(all.imu.size(), ref.imu.size());
    EXPECT_EQ(all.imu.back().accel, ref.imu.back().accel);
    ASSERT_EQ(all.frames.size(), ref.frames.size());
    EXPECT_TRUE(all.frames[2].pixels == ref.frames[2].pixels);
    // Unfinalised and cut inside the last packet: still a truncation error for that packet.
    const std::string whole = restored(bytes, c);
    const std::string q = test::writeBytes(dir + "/cut.aedat4", whole.substr(0, whole.size() - 100));
    EXPECT_FALSE(test::returnsOrRecordError([&] { readAll(q); }, q, "packet "));
  }
}

TEST(IoAedat4, DetectFormatKnowsTheRecordingByItsMagicWhateverItsName) {
  GPEIO_REQUIRE_SHARED_DATA();
  EXPECT_EQ(detectFormat(test::sharedDataPath(kFixture)), FileFormat::Aedat4);
  // The magic line alone looks like a two-column images.txt line to the text rules.
  const std::string dir = test::makeTempDir("aedat4_detect");
  const std::string bytes = test::readBytes(test::sharedDataPath(kFixture)).substr(0, 64);
  EXPECT_EQ(detectFormat(test::writeBytes(dir + "/images.txt", bytes)), FileFormat::Aedat4);
  EXPECT_EQ(detectFormat(test::writeBytes(dir + "/recording", bytes)), FileFormat::Aedat4);
}

}  // namespace
}  // namespace gpeio::io
