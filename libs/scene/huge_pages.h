#pragma once
// Large buffers (voxels, images) backed by 2 MB transparent huge pages where the system offers
// them. A 512x512x300 int16 CT is 157 MB: in 4 KB pages that is 38,400 page faults when it is
// first written and far more pages than the TLB covers when rays sample it (every sample's
// voxels lie on another page); in huge pages it takes 75 faults and the TLB covers 5-6x more of
// it. Only a hint to the kernel (Linux madvise MADV_HUGEPAGE, for "madvise" THP mode): contents,
// sizes and images are unchanged, and elsewhere (or when the kernel has none) it does nothing.
#include <cstddef>
#include <vector>

namespace rvx {

// Asks for huge pages for the whole 2 MB pages inside [data, data + bytes); call it before the
// memory is first written (pages already present stay as they are). Below 4 MB it does nothing.
void advise_huge_pages(const void* data, std::size_t bytes);

// v.reserve(n) with the reserved memory advised (advise_huge_pages), still empty: fill it with
// resize, assign or insert.
template <class T>
void reserve_advised(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

// A vector of n copies of `fill` in advised memory.
template <class T>
std::vector<T> advised_vector(std::size_t n, const T& fill = T{}) {
  std::vector<T> v;
  reserve_advised(v, n);
  v.assign(n, fill);
  return v;
}

}  // namespace rvx
