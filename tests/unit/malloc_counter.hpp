#pragma once
// Counts heap allocations in a test binary: malloc, calloc, realloc, posix_memalign and aligned_alloc (which Eigen
// and operator new both use) are interposed and forwarded to glibc (under ASan: counted by its allocation hook).
// Include it in exactly one file of a test binary, after every other header; softloop::test::allocations() is the count so far.

#include <atomic>
#include <cstdlib>
#include <new>

namespace softloop::test {
inline std::atomic<long> g_allocations{0};
inline long allocations() { return g_allocations.load(); }
}  // namespace softloop::test

#if defined(__SANITIZE_ADDRESS__)
#define SOFTLOOP_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SOFTLOOP_TEST_ASAN 1
#endif
#endif

#ifdef SOFTLOOP_TEST_ASAN
// Under AddressSanitizer (deploy/test.sh --sanitize) the allocator is ASan's: interposing glibc's malloc would
// bypass it (and crashed at start-up, before main). ASan calls a hook on every allocation instead (malloc,
// calloc, realloc, the aligned ones, operator new).
// (declared here: GCC does not ship sanitizer/allocator_interface.h; libasan and clang's runtime export it)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*on_malloc)(const volatile void*, std::size_t),
                                                         void (*on_free)(const volatile void*));

namespace softloop::test {
inline void count_allocation(const volatile void*, std::size_t) { ++g_allocations; }
inline void ignore_free(const volatile void*) {}
inline const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(count_allocation, ignore_free);
}  // namespace softloop::test
#else
// glibc's own entry points, to which the interposed functions forward.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) {
  ++softloop::test::g_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  ++softloop::test::g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  ++softloop::test::g_allocations;
  return __libc_realloc(p, n);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t n) {
  ++softloop::test::g_allocations;
  *p = __libc_memalign(alignment, n);
  return *p ? 0 : 12;  // ENOMEM
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  ++softloop::test::g_allocations;
  return __libc_memalign(alignment, n);
}
}
#endif
