#pragma once
// Cache-line aligned contiguous storage for the structure-of-arrays fields, so
// that SIMD loads of any batch width (up to AVX-512, 64 bytes) are aligned.

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace gouge {

inline constexpr std::size_t simd_alignment = 64;  // bytes; one cache line, one AVX-512 register
inline constexpr std::size_t huge_page = std::size_t{2} << 20;            // bytes
inline constexpr std::size_t huge_page_threshold = std::size_t{4} << 20;  // bytes

template <class T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() noexcept = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) noexcept {}

  T* allocate(std::size_t count) {
    // Large arrays in 2 MB pages where the system offers them on request
    // (Linux transparent huge pages, "madvise"): a step streams a dozen pair
    // arrays at once, which at 10⁵ grains span more memory than the 4 kB pages'
    // translation cache covers.
    const std::size_t alignment =
        count * sizeof(T) >= huge_page_threshold ? huge_page : simd_alignment;
    // std::aligned_alloc needs a size that is a multiple of the alignment.
    const std::size_t bytes = (count * sizeof(T) + alignment - 1) / alignment * alignment;
    void* memory = std::aligned_alloc(alignment, bytes == 0 ? alignment : bytes);
    if (memory == nullptr) throw std::bad_alloc();
#if defined(__linux__)
    if (alignment == huge_page) madvise(memory, bytes, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(memory);
  }
  void deallocate(T* pointer, std::size_t) noexcept {
    std::free(pointer);
  }

  template <class U>
  bool operator==(const AlignedAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

// array.assign(count, value), with room to grow by an eighth when it must
// allocate: the pair-sized arrays grow by a few pairs at many rebuilds, and
// each new allocation is fresh memory, whose first touch is dear (about 13 µs
// per 4 kB page on these machines; kernel/src/neighbour.hpp).
template <class Vector, class Value>
void assign_with_room(Vector& array, std::size_t count, const Value& value) {
  if (count > array.capacity()) {
    array.clear();  // nothing to copy into the new allocation
    array.reserve(count + count / 8);
  }
  array.assign(count, value);
}

// Reorders the first order.size() entries of `array` (new k holds old
// order[k]; the rest stay) through `spare`, then swaps the two: the array's
// old buffer becomes the spare for the next array of its type, so reordering
// many arrays allocates once per type, not once per array.
template <class Vector, class Order>
void permute_through(Vector& array, const Order& order, Vector& spare) {
  if (spare.capacity() < array.capacity()) {  // as much room as the array has
    spare.clear();
    spare.reserve(array.capacity());
  }
  spare.resize(array.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    spare[k] = array[order[k]];
  for (std::size_t k = order.size(); k < array.size(); ++k)
    spare[k] = array[k];
  array.swap(spare);
}

}  // namespace gouge
