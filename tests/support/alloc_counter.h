// alloc_counter.h: counts every heap allocation made while a counter is alive (test support).
//
// Linking tests/support/alloc_counter.cc replaces malloc, calloc, realloc, aligned_alloc,
// posix_memalign, memalign, valloc and every operator new with counting versions that forward
// to glibc (__libc_malloc & co), so Eigen, the STL and C code are all seen.
//
//   AllocationCounter counter;
//   RunThousandsOfTicks();
//   EXPECT_EQ(counter.allocations(), 0);
#pragma once

#include <cstdint>

namespace test_support {

// Total number of allocation calls in this process so far (all threads).
std::int64_t TotalAllocations();
// Total bytes requested by those calls.
std::int64_t TotalAllocatedBytes();

class AllocationCounter {
 public:
  AllocationCounter() : start_count_(TotalAllocations()), start_bytes_(TotalAllocatedBytes()) {}
  // Allocations since construction (or the last Reset).
  std::int64_t allocations() const { return TotalAllocations() - start_count_; }
  std::int64_t bytes() const { return TotalAllocatedBytes() - start_bytes_; }
  void Reset() {
    start_count_ = TotalAllocations();
    start_bytes_ = TotalAllocatedBytes();
  }

 private:
  std::int64_t start_count_;
  std::int64_t start_bytes_;
};

}  // namespace test_support
