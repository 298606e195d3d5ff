#pragma once
/// Seeded, splittable random numbers (xoshiro256** seeded through splitmix64). The whole state
/// is four words, saved in checkpoints, so a resumed run draws the same numbers.

#include <array>
#include <cstdint>

namespace rhizo {

class Rng {
public:
    explicit Rng(std::uint64_t seed = 0x5eed) noexcept { reseed(seed); }

    void reseed(std::uint64_t seed) noexcept {
        for (auto& word : state_) word = splitMix(seed);
    }
    std::uint64_t next() noexcept {
        const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
        const std::uint64_t t = state_[1] << 17;
        state_[2] ^= state_[0];
        state_[3] ^= state_[1];
        state_[1] ^= state_[2];
        state_[0] ^= state_[3];
        state_[2] ^= t;
        state_[3] = rotl(state_[3], 45);
        return result;
    }
    /// Uniform in [0, 1).
    double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    /// Uniform in [lo, hi).
    double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
    /// An independent stream for a sub-task, derived from this one's next draw.
    Rng split() noexcept { return Rng(next()); }

    const std::array<std::uint64_t, 4>& state() const noexcept { return state_; }
    void setState(const std::array<std::uint64_t, 4>& state) noexcept { state_ = state; }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
    static std::uint64_t splitMix(std::uint64_t& x) noexcept {
        std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    std::array<std::uint64_t, 4> state_{};
};

}  // namespace rhizo
