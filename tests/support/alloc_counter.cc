// alloc_counter.cc: counting replacements of the C and C++ allocation functions (glibc).
#include "tests/support/alloc_counter.h"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <new>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);
}

namespace {
std::atomic<std::int64_t> g_count{0};
std::atomic<std::int64_t> g_bytes{0};

void Count(std::size_t size) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  g_bytes.fetch_add(static_cast<std::int64_t>(size), std::memory_order_relaxed);
}

void* CountedNew(std::size_t size, std::size_t alignment, bool nothrow) {
  Count(size);
  if (size == 0) size = 1;
  void* p = alignment > alignof(std::max_align_t) ? __libc_memalign(alignment, size)
                                                  : __libc_malloc(size);
  if (p == nullptr && !nothrow) throw std::bad_alloc();
  return p;
}
}  // namespace

namespace test_support {
std::int64_t TotalAllocations() { return g_count.load(std::memory_order_relaxed); }
std::int64_t TotalAllocatedBytes() { return g_bytes.load(std::memory_order_relaxed); }
}  // namespace test_support

extern "C" {
void* malloc(std::size_t size) {
  Count(size);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  Count(n * size);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  Count(size);
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t size) {
  Count(size);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  Count(size);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  Count(size);
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(std::size_t size) {
  Count(size);
  return __libc_memalign(4096, size);
}
}  // extern "C"

void* operator new(std::size_t size) { return CountedNew(size, 0, false); }
void* operator new[](std::size_t size) { return CountedNew(size, 0, false); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return CountedNew(size, 0, true);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return CountedNew(size, 0, true);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return CountedNew(size, static_cast<std::size_t>(a), false);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return CountedNew(size, static_cast<std::size_t>(a), false);
}
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return CountedNew(size, static_cast<std::size_t>(a), true);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return CountedNew(size, static_cast<std::size_t>(a), true);
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
