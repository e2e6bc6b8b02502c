// Large buffers on transparent huge pages, and a std::vector whose resize() leaves new elements
// uninitialised, for scratch arrays.
//
// Why: a first touch of fresh memory costs a page fault per 4 KB page, and in virtual machines
// a fault is expensive (measured on this project's 2-core VM: 96 MB first touched in 270-360 ms
// on 4 KB pages, 4-9 ms on 2 MB pages). The decimator's working arrays are hundreds of MB for
// meshes of millions of faces, so the faults were a large part of its setup.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace um
{
namespace detail
{
// Blocks from this size up get huge pages: the rounding up to whole 2 MB pages then costs at
// most as much resident memory as the block itself, and only for blocks this small.
constexpr std::size_t kHugeMin = std::size_t(1) << 20;
constexpr std::size_t kHugePage = std::size_t(2) << 20;

// Asks for transparent huge pages on the whole 2 MB pages inside [p, p + bytes). A hint only:
// where the kernel refuses (or THP is off) nothing changes but speed.
inline void adviseHuge(const void* p, std::size_t bytes)
{
#ifdef __linux__
  const auto b = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t ab = (b + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t ae = (b + bytes) & ~(kHugePage - 1);
  if (ae > ab)
  {
    madvise(reinterpret_cast<void*>(ab), ae - ab, MADV_HUGEPAGE);
  }
#else
  (void)p;
  (void)bytes;
#endif
}

// A block of whole, aligned huge pages (freed with std::free).
inline void* allocateHuge(std::size_t bytes)
{
  const std::size_t rounded = (bytes + kHugePage - 1) & ~(kHugePage - 1);
  void* p = nullptr;
  if (posix_memalign(&p, kHugePage, rounded) != 0)
  {
    throw std::bad_alloc();
  }
  adviseHuge(p, rounded);
  return p;
}
} // namespace detail

/// Reserves room for n elements in a vector not yet filled and asks for huge pages on it
/// (the whole 2 MB pages inside the block; see detail::adviseHuge). For large std::vector
/// buffers of the public types (e.g. TriangleMesh) that are filled right after.
/// @param[in,out] v  vector to reserve, normally empty
/// @param n          number of elements it will hold
template <class Vec>
void reserveHuge(Vec& v, std::size_t n)
{
  v.reserve(n);
  if (n * sizeof(typename Vec::value_type) >= detail::kHugeMin)
  {
    detail::adviseHuge(v.data(), v.capacity() * sizeof(typename Vec::value_type));
  }
}

/// Allocator whose value-less construct() leaves the element uninitialised, so resize() does
/// not zero-fill. For scratch arrays that are fully overwritten right after resizing: the fill
/// would be a serial first touch of fresh pages, the overwrite touches them anyway, in
/// parallel. Blocks of 1 MB and more are whole 2 MB pages marked for transparent huge pages:
/// a first touch then faults once per 2 MB instead of once per 4 KB, and random reads miss
/// the TLB less.
template <class T>
struct NoInitAlloc : std::allocator<T>
{
  using value_type = T;
  template <class U>
  struct rebind
  {
    using other = NoInitAlloc<U>;
  };
  NoInitAlloc() = default;
  template <class U>
  NoInitAlloc(const NoInitAlloc<U>&) noexcept
  {
  }
  T* allocate(std::size_t n)
  {
    if (n * sizeof(T) < detail::kHugeMin)
    {
      return std::allocator<T>::allocate(n);
    }
    return static_cast<T*>(detail::allocateHuge(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept
  {
    if (n * sizeof(T) < detail::kHugeMin)
    {
      std::allocator<T>::deallocate(p, n);
      return;
    }
    std::free(p);
  }
  template <class U>
  void construct(U* ptr) noexcept
  {
    ::new (static_cast<void*>(ptr)) U;
  }
  template <class U, class... A>
  void construct(U* ptr, A&&... args)
  {
    ::new (static_cast<void*>(ptr)) U(std::forward<A>(args)...);
  }
};

/// A vector for scratch data: resize() does not initialise (see NoInitAlloc).
template <class T>
using ScratchVec = std::vector<T, NoInitAlloc<T>>;
} // namespace um
