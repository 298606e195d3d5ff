#pragma once
/// `Column<T>`: the std::vector every struct-of-arrays store uses, with an allocator that
/// staggers the start address of each allocation by a different multiple of 64 bytes.
///
/// Why: large allocations come from mmap and start at the same offset within a page, so the
/// i-th elements of a store's arrays map to the same L1 cache set and evict each other when a
/// loop streams through several of them. Staggering the starts removed an 8x slowdown of the
/// integration pass in a throwaway kernel on this machine (DESIGN §3).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace rhizo {

namespace detail {
inline std::atomic<std::uint32_t> staggerCounter{0};
}

template <class T>
struct StaggeredAllocator {
    using value_type = T;
    static constexpr std::size_t kLine = 64;
    static constexpr std::size_t kSlots = 31;  ///< distinct offsets: 64 .. 31*64 bytes

    StaggeredAllocator() noexcept = default;
    template <class U>
    StaggeredAllocator(const StaggeredAllocator<U>&) noexcept {}  // NOLINT: rebind

    T* allocate(std::size_t n) {
        const std::size_t slot = 1 + detail::staggerCounter.fetch_add(1) % kSlots;
        const std::size_t offset = slot * kLine;
        auto* raw = static_cast<unsigned char*>(
            ::operator new(n * sizeof(T) + offset, std::align_val_t{kLine}));
        auto* user = raw + offset;
        reinterpret_cast<std::size_t*>(user)[-1] = offset;
        return reinterpret_cast<T*>(user);
    }
    void deallocate(T* p, std::size_t) noexcept {
        auto* user = reinterpret_cast<unsigned char*>(p);
        const std::size_t offset = reinterpret_cast<std::size_t*>(user)[-1];
        ::operator delete(user - offset, std::align_val_t{kLine});
    }
    template <class U>
    bool operator==(const StaggeredAllocator<U>&) const noexcept {
        return true;
    }
};

template <class T>
using Column = std::vector<T, StaggeredAllocator<T>>;

}  // namespace rhizo
