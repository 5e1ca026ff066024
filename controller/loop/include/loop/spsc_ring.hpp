#pragma once
/// \file spsc_ring.hpp
/// A bounded, lock-free single-producer single-consumer ring of fixed-size
/// values, preallocated at construction. The real-time thread pushes, one
/// other thread pops; neither ever blocks or allocates. try_push() on a full
/// ring returns false (the caller counts the drop).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>

namespace rrr {

template <typename T>
class SpscRing {
  // Slots are default-constructed once and then copy-assigned: T must be a
  // fixed-size value (no heap) whose assignment cannot throw.
  static_assert(std::is_copy_assignable_v<T> && std::is_default_constructible_v<T>,
                "ring slots are fixed-size values");

 public:
  /// Capacity is rounded up to a power of two (>= 2). Allocates here only.
  explicit SpscRing(std::size_t capacity) {
    std::size_t c = 2;
    while (c < capacity) c <<= 1;
    mask_ = c - 1;
    slots_.reset(new T[c]);
  }

  std::size_t capacity() const noexcept { return mask_ + 1; }

  /// Producer only. False when full.
  bool try_push(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ > mask_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ > mask_) return false;
    }
    slots_[head & mask_] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Producer only: the next free slot to fill in place (no copy), or null
  /// when full. commit() makes it visible to the consumer.
  T* try_claim() noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ > mask_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ > mask_) return nullptr;
    }
    return &slots_[head & mask_];
  }
  void commit() noexcept { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  /// Producer only: a hint to the cache to fetch the next slot's lines for
  /// writing, issued some time before the slot is filled, so that filling it
  /// does not wait for them. Changes nothing in the ring.
  void prefetch_next() const noexcept {
    const auto* first = reinterpret_cast<const char*>(&slots_[head_.load(std::memory_order_relaxed) & mask_]);
    const auto line = reinterpret_cast<std::uintptr_t>(first) & ~std::uintptr_t{kLine - 1};
    for (std::uintptr_t a = line; a < reinterpret_cast<std::uintptr_t>(first) + sizeof(T); a += kLine) {
      __builtin_prefetch(reinterpret_cast<const void*>(a), 1);
    }
  }

  /// Consumer only. False when empty.
  bool try_pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Consumer only: the oldest slot, read in place (no copy), or null when
  /// empty. release() frees it for the producer.
  const T* try_front() noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return nullptr;
    }
    return &slots_[tail & mask_];
  }
  void release() noexcept { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  /// Approximate fill level (either thread).
  std::size_t size() const noexcept {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  static constexpr std::size_t kLine = 64;
  std::unique_ptr<T[]> slots_;
  std::size_t mask_ = 0;
  alignas(kLine) std::atomic<std::size_t> head_{0};  // written by the producer
  std::size_t tail_cache_ = 0;                       // producer's view of tail
  alignas(kLine) std::atomic<std::size_t> tail_{0};  // written by the consumer
  std::size_t head_cache_ = 0;                       // consumer's view of head
};

}  // namespace rrr
