#include "malloc_counter.h"

#include <cstdlib>

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_memalign(size_t, size_t);

namespace {
thread_local bool g_counting = false;
thread_local size_t g_count = 0;
}  // namespace

// The executable's definitions win over glibc's for every caller in the process.
extern "C" void* malloc(size_t n) {
  if (g_counting) ++g_count;
  return __libc_malloc(n);
}
extern "C" int posix_memalign(void** out, size_t alignment, size_t n) {
  if (g_counting) ++g_count;
  *out = __libc_memalign(alignment, n);
  return *out ? 0 : 12;  // ENOMEM
}
extern "C" void* aligned_alloc(size_t alignment, size_t n) {
  if (g_counting) ++g_count;
  return __libc_memalign(alignment, n);
}

namespace set::test {
MallocCounter::MallocCounter() {
  g_count = 0;
  g_counting = true;
}
MallocCounter::~MallocCounter() { g_counting = false; }
size_t MallocCounter::count() const { return g_count; }
}  // namespace set::test
