#pragma once
/// FNV-1a, 64 bit, over raw bytes: the state hash and the checkpoint checksum. Deterministic
/// for one build and platform (it hashes the bit patterns of doubles). Not cryptographic.

#include <cstddef>
#include <cstdint>
#include <span>

namespace rhizo {

class Hasher {
public:
    void bytes(const void* data, std::size_t size) noexcept {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t k = 0; k < size; ++k) {
            state_ ^= p[k];
            state_ *= kPrime;
        }
    }
    /// Plain data only (scalars, fixed-size Eigen vectors, structs of them, no padding).
    template <class T>
    void value(const T& v) noexcept {
        bytes(&v, sizeof v);
    }
    template <class T>
    void span(std::span<const T> values) noexcept {
        bytes(values.data(), values.size_bytes());
    }
    std::uint64_t digest() const noexcept { return state_; }

private:
    static constexpr std::uint64_t kOffset = 14695981039346656037ull;
    static constexpr std::uint64_t kPrime = 1099511628211ull;
    std::uint64_t state_ = kOffset;
};

}  // namespace rhizo
