#pragma once
// An allocator for the map's big arrays (the distance field's squared
// distances, the occupancy grid; hundreds of kB to tens of MB, written once
// in full): elements are left uninitialised by default construction, and
// blocks of 256 kB or more come straight from the kernel, rounded up to whole
// 2 MB pages and advised into transparent huge pages.
//
// Why: first touching fresh memory costs one page fault per 4 KB page, and
// under a hypervisor a fault is expensive. Measured on the 2-core CI machine:
// first-touching the 67 MB of a 256^3 field took 220 ms in 4 KB pages and
// 4 ms in 2 MB pages, against ~100 ms for the whole transform; zeroing the
// 650 kB occupancy grid of a 2 cm table-top map in a fresh process took
// 1.4-1.6 ms in 4 KB pages (about 10 us a fault), 0.17-0.25 ms in one 2 MB
// page. One huge page costs about as much as 20 small ones, hence the 256 kB
// threshold (64 small pages). Where the kernel has no huge pages (THP
// "never") the advice is ignored and the block behaves like any other
// anonymous mapping.

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>

namespace vsnet {

template <class T>
class LargeBufferAllocator {
 public:
  using value_type = T;
  LargeBufferAllocator() = default;
  template <class U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kMapFrom) return std::allocator<T>().allocate(n);
    const std::size_t size = round_up(bytes);
    // map one page more than needed and trim, so the block starts on a
    // huge-page boundary whatever the kernel's own alignment policy
    const std::size_t mapped = size + kHuge;
    void* raw = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto base = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t start = (base + kHuge - 1) & ~std::uintptr_t(kHuge - 1);
    if (start > base) munmap(raw, start - base);
    if (base + mapped > start + size) munmap(reinterpret_cast<void*>(start + size), base + mapped - (start + size));
    madvise(reinterpret_cast<void*>(start), size, MADV_HUGEPAGE);
    return reinterpret_cast<T*>(start);
  }

  void deallocate(T* p, std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kMapFrom) return std::allocator<T>().deallocate(p, n);
    munmap(p, round_up(bytes));
  }

  /// Default construction leaves trivial elements uninitialised (resize()
  /// does not zero 67 MB that the transform overwrites anyway).
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) == 0)
      ::new (static_cast<void*>(p)) U;
    else
      ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  /// Whether allocate(n) hands out zeroed memory: a block straight from the
  /// kernel is (a fresh anonymous mapping), one from the heap may not be.
  /// A grid that starts free then skips clearing it again, which would
  /// also move the page's first touch out of the rasterisation.
  static bool allocates_zeroed(std::size_t n) { return n * sizeof(T) >= kMapFrom; }

  template <class U>
  bool operator==(const LargeBufferAllocator<U>&) const { return true; }

 private:
  static constexpr std::size_t kHuge = std::size_t(2) << 20;
  static constexpr std::size_t kMapFrom = std::size_t(256) << 10;
  static std::size_t round_up(std::size_t bytes) { return (bytes + kHuge - 1) & ~(kHuge - 1); }
};

}  // namespace vsnet
