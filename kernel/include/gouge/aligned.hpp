#pragma once
// Cache-line aligned contiguous storage for the structure-of-arrays fields, so
// that SIMD loads of any batch width (up to AVX-512, 64 bytes) are aligned.

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace gouge {

inline constexpr std::size_t simd_alignment = 64;  // bytes; one cache line, one AVX-512 register

template <class T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() noexcept = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) noexcept {}

  T* allocate(std::size_t count) {
    // std::aligned_alloc needs a size that is a multiple of the alignment.
    const std::size_t bytes =
        (count * sizeof(T) + simd_alignment - 1) / simd_alignment * simd_alignment;
    void* memory = std::aligned_alloc(simd_alignment, bytes == 0 ? simd_alignment : bytes);
    if (memory == nullptr) throw std::bad_alloc();
    return static_cast<T*>(memory);
  }
  void deallocate(T* pointer, std::size_t) noexcept { std::free(pointer); }

  template <class U>
  bool operator==(const AlignedAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

}  // namespace gouge
