#include "core/contact/contact_simd.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <string_view>

namespace rhizo {

namespace {

std::atomic<SimdLevel> gLimit{SimdLevel::kAvx512};

/// RHIZO_CONTACT_SIMD's cap; unset or unknown: none.
SimdLevel environmentLimit() noexcept {
    const char* v = std::getenv("RHIZO_CONTACT_SIMD");
    if (v == nullptr) return SimdLevel::kAvx512;
    const std::string_view s(v);
    if (s == "scalar" || s == "off" || s == "0") return SimdLevel::kScalar;
    if (s == "avx2") return SimdLevel::kAvx2;
    return SimdLevel::kAvx512;
}

}  // namespace

SimdLevel cpuSimdLevel() noexcept {
    static const SimdLevel level = [] {
        __builtin_cpu_init();
        if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
            __builtin_cpu_supports("avx512vl")) {
            return SimdLevel::kAvx512;
        }
        if (__builtin_cpu_supports("avx2")) return SimdLevel::kAvx2;
        return SimdLevel::kScalar;
    }();
    return level;
}

SimdLevel contactSimdLevel() noexcept {
    static const SimdLevel environment = environmentLimit();
    return std::min({cpuSimdLevel(), environment, gLimit.load(std::memory_order_relaxed)});
}

void setContactSimdLimit(SimdLevel limit) noexcept {
    gLimit.store(limit, std::memory_order_relaxed);
}

}  // namespace rhizo
