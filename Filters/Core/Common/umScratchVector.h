// std::vector whose resize() leaves new elements uninitialised, for scratch arrays.
#pragma once

#include <memory>
#include <utility>
#include <vector>

namespace um
{
/// Allocator whose value-less construct() leaves the element uninitialised, so resize() does
/// not zero-fill. For scratch arrays that are fully overwritten right after resizing: the fill
/// would be a serial first touch of fresh pages (page faults are expensive in VMs), the
/// overwrite touches them anyway, in parallel.
template <class T>
struct NoInitAlloc : std::allocator<T>
{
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
