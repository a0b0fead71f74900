// detail::SampleRing, the hand-off between the simulator's render thread and its event
// thread, driven the way Simulator::renderLoop drives it, with a fake renderer: the producer
// chooses each sample time from its own last render (as the flow bound uses the last
// nearest-depth grid), fills a reused slot, the consumer "resolves" and reduces it. Built and
// run under ThreadSanitizer by .ci/tsan.sh.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sample_ring.h"

namespace gpeio::sim::detail {
namespace {

struct FakeSample {
  std::int64_t t = 0;
  std::vector<float> raw;  // the render, resolved by the consumer
};

constexpr int kPixels = 4096;

/// Fake render at time t: a deterministic image.
void fakeRender(std::int64_t t, std::vector<float>* raw) {
  raw->resize(kPixels);
  for (int i = 0; i < kPixels; ++i) (*raw)[i] = float((t * 31 + i * 7) % 1000) * 1e-3f;
}

/// The next sample time from the last render (its first pixel), as the flow bound does.
std::int64_t nextTime(std::int64_t t, const std::vector<float>& last) {
  return t + 1 + std::int64_t(last[0] * 10.f);
}

/// What the consumer computes from a sample (its "events").
double reduce(const FakeSample& s) {
  double acc = double(s.t);
  for (float v : s.raw) acc += v;
  return acc;
}

/// The one-thread reference: the sequence of reductions of n samples.
std::vector<double> reference(int n) {
  std::vector<double> out;
  FakeSample s;
  for (int k = 0; k < n; ++k) {
    s.t = k == 0 ? 0 : nextTime(s.t, s.raw);
    fakeRender(s.t, &s.raw);
    out.push_back(reduce(s));
  }
  return out;
}

/// Producer loop of renderLoop's render side: acquire, render, publish; n samples.
void produce(SampleRing<FakeSample>* ring, int n) {
  std::int64_t t = 0;
  std::vector<float> last;
  for (int k = 0; k < n; ++k) {
    FakeSample* slot = ring->beginWrite();
    if (!slot) return;
    t = k == 0 ? 0 : nextTime(t, last);
    slot->t = t;
    fakeRender(t, &slot->raw);
    last = slot->raw;  // the producer keeps its own copy, as the renderer keeps its grid
    ring->endWrite();
  }
}

TEST(SampleRing, ConsumerGetsTheOneThreadResultsInOrderForEveryRingSize) {
  const int n = 300;
  const std::vector<double> ref = reference(n);
  for (std::size_t size : {std::size_t(1), std::size_t(2), std::size_t(4), std::size_t(7)}) {
    SCOPED_TRACE(size);
    SampleRing<FakeSample> ring(size);
    std::thread producer([&] {
      produce(&ring, n);
      ring.finish(nullptr);
    });
    std::vector<double> got;
    double wait_s = 0;
    while (FakeSample* s = ring.beginRead(&wait_s)) {
      got.push_back(reduce(*s));
      ring.endRead();
    }
    ring.stop();
    producer.join();
    EXPECT_EQ(got, ref);
    EXPECT_GE(wait_s, 0.0);
    EXPECT_FALSE(ring.error());
  }
}

TEST(SampleRing, StopReleasesAProducerWaitingForAFreeSlot) {
  SampleRing<FakeSample> ring(2);
  int produced = 0;
  std::thread producer([&] {
    while (FakeSample* slot = ring.beginWrite()) {
      fakeRender(produced, &slot->raw);
      ++produced;
      ring.endWrite();
    }
    ring.finish(nullptr);
  });
  double wait_s = 0;
  for (int k = 0; k < 3; ++k) {
    FakeSample* s = ring.beginRead(&wait_s);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->raw.size(), std::size_t(kPixels));
    ring.endRead();
  }
  ring.stop();  // the producer is (or will be) waiting for a free slot: it must return
  producer.join();
  EXPECT_GE(produced, 3);
  EXPECT_LE(produced, 3 + 2);  // never more than the ring's size ahead
}

TEST(SampleRing, PassesTheProducersErrorToTheConsumerAfterItsSamples) {
  SampleRing<FakeSample> ring(4);
  std::thread producer([&] {
    try {
      produce(&ring, 5);
      throw std::runtime_error("fake renderer: GL error");
    } catch (...) {
      ring.finish(std::current_exception());
    }
  });
  int taken = 0;
  double wait_s = 0;
  while (ring.beginRead(&wait_s)) {
    ++taken;
    ring.endRead();
  }
  ring.stop();
  producer.join();
  EXPECT_EQ(taken, 5);
  ASSERT_TRUE(ring.error());
  EXPECT_THROW(std::rethrow_exception(ring.error()), std::runtime_error);
}

}  // namespace
}  // namespace gpeio::sim::detail
