// Large buffers on transparent huge pages, and a std::vector whose resize() leaves new elements
// uninitialised, for scratch arrays.
//
// Why: a first touch of fresh memory costs a page fault per 4 KB page, and in virtual machines
// a fault is expensive (measured on this project's 2-core VM: 96 MB first touched in 270-360 ms
// on 4 KB pages; on 2 MB pages 141 ms the first time, 4-9 ms once the host backed the memory).
// The decimator's working arrays are hundreds of MB for meshes of millions of faces, so the
// faults were a large part of its setup.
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

inline std::size_t hugeRounded(std::size_t bytes)
{
  return (bytes + kHugePage - 1) & ~(kHugePage - 1);
}

// A block of whole, aligned huge pages, freed with freeHuge(). On Linux it is mapped directly
// (not taken from the malloc heap): freeing it gives its pages back at once, so the resident
// peak is the sum of the blocks alive, and no 2 MB alignment slack is left in the heap.
inline void* allocateHuge(std::size_t bytes)
{
  const std::size_t rounded = hugeRounded(bytes);
#ifdef __linux__
  void* map =
    mmap(nullptr, rounded + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (map == MAP_FAILED)
  {
    throw std::bad_alloc();
  }
  const auto b = reinterpret_cast<std::uintptr_t>(map);
  const std::uintptr_t a = (b + kHugePage - 1) & ~(kHugePage - 1);
  if (a > b)
  {
    munmap(map, a - b);
  }
  const std::uintptr_t tail = b + rounded + kHugePage - (a + rounded);
  if (tail > 0)
  {
    munmap(reinterpret_cast<void*>(a + rounded), tail);
  }
  void* p = reinterpret_cast<void*>(a);
  madvise(p, rounded, MADV_HUGEPAGE);
  return p;
#else
  return ::operator new(rounded, std::align_val_t(kHugePage));
#endif
}

inline void freeHuge(void* p, std::size_t bytes) noexcept
{
#ifdef __linux__
  munmap(p, hugeRounded(bytes));
#else
  (void)bytes;
  ::operator delete(p, std::align_val_t(kHugePage));
#endif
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
    detail::freeHuge(p, n * sizeof(T));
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

/// Shrinks v to n elements and gives the whole pages of its block beyond them back to the
/// system (the block stays mapped, so v keeps its capacity; re-growing touches fresh zero
/// pages). Elsewhere than on Linux only the size changes.
/// @param[in,out] v  vector to shrink
/// @param n          new size, at most v.size()
template <class T>
void shrinkScratch(ScratchVec<T>& v, std::size_t n)
{
  v.resize(n);
#ifdef __linux__
  constexpr std::uintptr_t page = 4096;
  const auto b = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t from = (b + n * sizeof(T) + page - 1) & ~(page - 1);
  const std::uintptr_t to = (b + v.capacity() * sizeof(T)) & ~(page - 1);
  if (v.capacity() * sizeof(T) >= detail::kHugeMin && to > from)
  {
    madvise(reinterpret_cast<void*>(from), to - from, MADV_DONTNEED);
  }
#endif
}
} // namespace um
