#include "malloc_counter.h"

#include <cstdlib>

namespace {
thread_local bool g_counting = false;
thread_local size_t g_count = 0;
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer owns malloc: count through its allocation hook instead of replacing malloc
// (the runtime exports the hook's installer; GCC ships no header declaring it).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*on_malloc)(const volatile void*, size_t),
                                                         void (*on_free)(const volatile void*));

namespace {
void count_allocation(const volatile void*, size_t) {
  if (g_counting) ++g_count;
}
void ignore_free(const volatile void*) {}
// The runtime takes the hooks in pairs (a null one is refused).
const int g_hooked = __sanitizer_install_malloc_and_free_hooks(count_allocation, ignore_free);
}  // namespace
#else
extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_memalign(size_t, size_t);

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
#endif

namespace set::test {
MallocCounter::MallocCounter() {
  g_count = 0;
  g_counting = true;
}
MallocCounter::~MallocCounter() { g_counting = false; }
size_t MallocCounter::count() const { return g_count; }
}  // namespace set::test
