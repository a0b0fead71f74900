// Bounded FIFO of reused slots between one producer thread (the simulator's render side) and
// one consumer thread (its event side). Header-only and free of the rest of the simulator, so
// the ThreadSanitizer build tests it without OSMesa (tests/simulator).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <vector>

namespace gpeio::sim::detail {

/// The consumer takes the slots in the order they were published, so what it computes does
/// not depend on the timing of the two threads. A slot is written only between beginWrite and
/// endWrite and read only between beginRead and endRead; the mutex orders the two.
template <class Slot>
class SampleRing {
 public:
  explicit SampleRing(std::size_t n) : slots_(n < 1 ? 1 : n) {}
  /// Producer: a free slot to fill (waits), or nullptr once stop() was called.
  Slot* beginWrite() {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [&] { return stopped_ || tail_ - head_ < slots_.size(); });
    return stopped_ ? nullptr : &slots_[tail_ % slots_.size()];
  }
  void endWrite() {
    {
      std::lock_guard<std::mutex> lock(m_);
      ++tail_;
    }
    cv_.notify_all();
  }
  /// Consumer: the next slot (waits, adding the wait in seconds to *wait_s), or nullptr when
  /// the producer has finished and everything was taken.
  Slot* beginRead(double* wait_s) {
    std::unique_lock<std::mutex> lock(m_);
    if (head_ == tail_ && !finished_) {
      const auto w0 = std::chrono::steady_clock::now();
      cv_.wait(lock, [&] { return finished_ || head_ < tail_; });
      *wait_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    }
    return head_ < tail_ ? &slots_[head_ % slots_.size()] : nullptr;
  }
  void endRead() {
    {
      std::lock_guard<std::mutex> lock(m_);
      ++head_;
    }
    cv_.notify_all();
  }
  /// Producer done (error: what it threw, or null).
  void finish(std::exception_ptr error) {
    {
      std::lock_guard<std::mutex> lock(m_);
      finished_ = true;
      error_ = error;
    }
    cv_.notify_all();
  }
  /// Consumer done: the producer stops at its next slot.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stopped_ = true;
    }
    cv_.notify_all();
  }
  std::exception_ptr error() {
    std::lock_guard<std::mutex> lock(m_);
    return error_;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<Slot> slots_;
  std::size_t head_ = 0, tail_ = 0;  // slots taken / published
  bool finished_ = false, stopped_ = false;
  std::exception_ptr error_;
};

}  // namespace gpeio::sim::detail
