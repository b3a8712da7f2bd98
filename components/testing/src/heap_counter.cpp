#include "autotrans/testing/heap_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// The standard library's array forms call these. The nothrow forms are replaced too:
// under AddressSanitizer its own nothrow operator new would otherwise allocate what our
// delete frees with free() (an alloc-dealloc mismatch, seen in std::stable_sort's
// temporary buffer). Not counted: the aligned forms (libstdc++ calls aligned_alloc) and
// Eigen's heap, which uses malloc (Eigen's own EIGEN_RUNTIME_NO_MALLOC guard covers that).
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* pointer = std::malloc(size == 0 ? 1 : size)) return pointer;
  throw std::bad_alloc();
}
void operator delete(void* pointer) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { std::free(pointer); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void operator delete(void* pointer, const std::nothrow_t&) noexcept { std::free(pointer); }

namespace autotrans::testing {

long heap_allocations() { return g_allocations.load(std::memory_order_relaxed); }

}  // namespace autotrans::testing
