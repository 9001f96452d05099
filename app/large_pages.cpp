// The shadelab binary's operator new: an allocation of 2 MiB or more (a decoded map, OpenEXR's
// decompression buffers, a mip level) starts on a 2 MiB boundary and asks for transparent huge
// pages over its whole 2 MiB blocks (MADV_HUGEPAGE, a hint: Debian's kernels default to THP on
// madvise only). A short command spends much of its life in first-touch page faults otherwise:
// `render` at 64x36 took ~4200 of them, 16 us of CPU each on this virtual machine (a 6 MB buffer
// cost 25 ms of CPU to fault in, 9 ms with huge pages under half of it). The tail under 2 MiB
// keeps small pages, so resident memory does not grow. Everything is freed by free() (glibc's
// aligned_alloc memory is), so operator delete is the plain one.
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
namespace {

constexpr std::size_t kHuge = std::size_t(2) << 20;

void* allocate(std::size_t n) {
  if (n == 0) n = 1;
  for (;;) {
    void* p = nullptr;
    if (n >= kHuge) {
      p = std::aligned_alloc(kHuge, (n + kHuge - 1) / kHuge * kHuge);
#ifdef MADV_HUGEPAGE
      if (p) (void)madvise(p, n / kHuge * kHuge, MADV_HUGEPAGE);
#endif
    } else {
      p = std::malloc(n);
    }
    if (p) return p;
    const std::new_handler h = std::get_new_handler();
    if (!h) return nullptr;
    h();
  }
}

}  // namespace

void* operator new(std::size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#endif
