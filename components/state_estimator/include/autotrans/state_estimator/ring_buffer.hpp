// A fixed-capacity ring buffer: storage is allocated once, in the constructor;
// push() reuses the oldest slot when full. Index 0 is the oldest element.
#pragma once

#include <cstddef>
#include <vector>

namespace autotrans::state_estimator {

template <class T>
class RingBuffer {
 public:
  explicit RingBuffer(std::size_t capacity = 0) : slots_(capacity) {}

  std::size_t capacity() const { return slots_.size(); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  void clear() {
    first_ = 0;
    size_ = 0;
  }

  // Appends a slot (the oldest one when full, dropping its element) and returns it;
  // the slot keeps whatever it held before, the caller overwrites it.
  T& push() {
    if (size_ < slots_.size()) {
      ++size_;
    } else {
      first_ = (first_ + 1) % slots_.size();
    }
    return back();
  }

  T& operator[](std::size_t i) { return slots_[(first_ + i) % slots_.size()]; }
  const T& operator[](std::size_t i) const { return slots_[(first_ + i) % slots_.size()]; }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

 private:
  std::vector<T> slots_;
  std::size_t first_ = 0, size_ = 0;
};

}  // namespace autotrans::state_estimator
