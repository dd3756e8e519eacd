// Replacement of the global allocation functions that counts calls (see counting_allocator.h).
// Everything forwards to glibc's allocator, so blocks from any path may be freed by any other
// (a block from operator new freed by free(), from memalign by operator delete ...).
#include "counting_allocator.h"

#include <cerrno>
#include <cstdlib>
#include <new>

#include <atomic>

namespace plane_ground::bench {
namespace {

// Constant-initialised (no constructor runs), so counting works in allocations made before main.
std::atomic<std::uint64_t> g_news{0};
std::atomic<std::uint64_t> g_heap{0};
std::atomic<bool> g_armed{false};

inline void count_new(std::size_t bytes) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (g_armed.load(std::memory_order_relaxed)) allocation_hook(bytes);
}

inline void count_heap(std::size_t bytes) {
  g_heap.fetch_add(1, std::memory_order_relaxed);
  if (g_armed.load(std::memory_order_relaxed)) allocation_hook(bytes);
}

}  // namespace

AllocationCounts allocation_counts() {
  return {g_news.load(std::memory_order_relaxed), g_heap.load(std::memory_order_relaxed)};
}

#ifdef __GLIBC__
bool counts_c_allocations() {
  return true;
}
#else
bool counts_c_allocations() {
  return false;
}
#endif

void arm_allocation_hook(bool armed) {
  g_armed.store(armed, std::memory_order_relaxed);
}

__attribute__((noinline)) void allocation_hook(std::size_t bytes) {
  // Keeps the call (and so the breakpoint) from being optimised away.
  asm volatile("" : : "r"(bytes) : "memory");
}

}  // namespace plane_ground::bench

// ---------------------------------------------------------------------------------------------
// The C allocator (glibc only: it exports its implementation as __libc_*, which is how glibc's
// manual says to replace malloc without reimplementing it). Every shared library of the process
// (libstdc++, PCL, FLANN, libgomp) binds to these definitions, so their allocations count too.
#ifdef __GLIBC__
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* block, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* block);

void* malloc(std::size_t size) noexcept {
  plane_ground::bench::count_heap(size);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  plane_ground::bench::count_heap(count * size);
  return __libc_calloc(count, size);
}
void* realloc(void* block, std::size_t size) noexcept {
  // Growing or shrinking a block is an allocation in the sense that matters here (it may move).
  plane_ground::bench::count_heap(size);
  return __libc_realloc(block, size);
}
void free(void* block) noexcept {
  __libc_free(block);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  plane_ground::bench::count_heap(size);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  plane_ground::bench::count_heap(size);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  plane_ground::bench::count_heap(size);
  void* block = __libc_memalign(alignment, size);
  if (block == nullptr) return ENOMEM;
  *out = block;
  return 0;
}
}  // extern "C"
#define PLANE_GROUND_BENCH_RAW_MALLOC __libc_malloc
#define PLANE_GROUND_BENCH_RAW_MEMALIGN __libc_memalign
#define PLANE_GROUND_BENCH_RAW_FREE __libc_free
#else
#define PLANE_GROUND_BENCH_RAW_MALLOC std::malloc
#define PLANE_GROUND_BENCH_RAW_MEMALIGN(alignment, size) std::aligned_alloc(alignment, size)
#define PLANE_GROUND_BENCH_RAW_FREE std::free
#endif

// ---------------------------------------------------------------------------------------------
// Global operator new / delete, every form. Each operator new counts once as a new and once as a
// heap allocation (it is one, whether or not the C allocator is replaced).
namespace {

void* counted_new(std::size_t size) {
  plane_ground::bench::count_new(size);
  plane_ground::bench::count_heap(size);
  return PLANE_GROUND_BENCH_RAW_MALLOC(size == 0 ? 1 : size);
}

void* counted_new(std::size_t size, std::align_val_t alignment) {
  plane_ground::bench::count_new(size);
  plane_ground::bench::count_heap(size);
  const auto align = static_cast<std::size_t>(alignment);
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t rounded = ((size == 0 ? 1 : size) + align - 1) / align * align;
  return PLANE_GROUND_BENCH_RAW_MEMALIGN(align, rounded);
}

void* throwing(void* block) {
  if (block == nullptr) throw std::bad_alloc();
  return block;
}

}  // namespace

void* operator new(std::size_t size) {
  return throwing(counted_new(size));
}
void* operator new[](std::size_t size) {
  return throwing(counted_new(size));
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return counted_new(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return counted_new(size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return throwing(counted_new(size, alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return throwing(counted_new(size, alignment));
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return counted_new(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return counted_new(size, alignment);
}

void operator delete(void* block) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
void operator delete[](void* block) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
void operator delete(void* block, std::size_t) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
void operator delete[](void* block, std::size_t) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
void operator delete(void* block, const std::nothrow_t&) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
void operator delete[](void* block, const std::nothrow_t&) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
void operator delete(void* block, std::align_val_t) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
void operator delete[](void* block, std::align_val_t) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
void operator delete(void* block, std::size_t, std::align_val_t) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
void operator delete[](void* block, std::size_t, std::align_val_t) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
void operator delete(void* block, std::align_val_t, const std::nothrow_t&) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
void operator delete[](void* block, std::align_val_t, const std::nothrow_t&) noexcept {
  PLANE_GROUND_BENCH_RAW_FREE(block);
}
