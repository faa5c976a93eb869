// The global operator new and delete, counted: include it in one file of a test executable.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace handd::testing {
// Every operator new of the process since it started (a test reads a difference).
inline std::atomic<long> g_allocations{0};
} // namespace handd::testing

// Replacements of the global operators may not be inline, so this header defines them: a test
// executable includes it once. GCC sees the replaced operators inline and takes our own
// malloc/free pairing for a mismatch; the pairing is the point of the replacement.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
    handd::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(size == 0 ? 1 : size)) {
        return p;
    }
    throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
    return operator new(size);
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete[](void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
    std::free(p);
}
