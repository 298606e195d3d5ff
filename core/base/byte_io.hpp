#pragma once
/// Raw byte writer and reader for restart buffers of plain-data state (growth and pullout
/// checkpoints). Values are copied as bytes, padding included: the buffers are restart files for
/// one build, not an exchange format. The reader never reads past its span; a short or
/// malformed buffer sets `failed` and leaves the rest untouched.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

namespace rhizo {

struct ByteWriter {
    std::vector<std::byte> bytes;
    template <class T>
    void put(const T& v) {
        const auto* p = reinterpret_cast<const std::byte*>(&v);
        bytes.insert(bytes.end(), p, p + sizeof v);
    }
    template <class T>
    void putVector(const std::vector<T>& v) {
        put(static_cast<std::uint64_t>(v.size()));
        const auto* p = reinterpret_cast<const std::byte*>(v.data());
        bytes.insert(bytes.end(), p, p + v.size() * sizeof(T));
    }
};

struct ByteReader {
    std::span<const std::byte> bytes;
    std::size_t at = 0;
    bool failed = false;
    template <class T>
    void get(T& v) {
        if (failed || sizeof v > bytes.size() - at) {
            failed = true;
            return;
        }
        std::memcpy(static_cast<void*>(&v), bytes.data() + at, sizeof v);
        at += sizeof v;
    }
    template <class T>
    void getVector(std::vector<T>& v) {
        std::uint64_t n = 0;
        get(n);
        if (failed || n > (bytes.size() - at) / sizeof(T)) {
            failed = true;
            return;
        }
        v.resize(static_cast<std::size_t>(n));
        std::memcpy(static_cast<void*>(v.data()), bytes.data() + at, v.size() * sizeof(T));
        at += v.size() * sizeof(T);
    }
};

}  // namespace rhizo
