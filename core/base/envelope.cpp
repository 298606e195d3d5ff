#include "core/base/envelope.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include "core/base/hasher.hpp"

namespace rhizo {

namespace {

constexpr std::size_t kHeader = 8 + 4 + 4 + 8;

template <class T>
void append(std::vector<std::byte>& out, const T& v) {
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    out.insert(out.end(), p, p + sizeof v);
}

template <class T>
T readAt(std::span<const std::byte> bytes, std::size_t at) {
    T v{};
    std::memcpy(&v, bytes.data() + at, sizeof v);
    return v;
}

std::uint64_t checksum(std::span<const std::byte> payload) {
    Hasher h;
    h.bytes(payload.data(), payload.size());
    return h.digest();
}

}  // namespace

std::vector<std::byte> sealEnvelope(const EnvelopeFormat& format, std::uint32_t dimension,
                                    std::span<const std::byte> payload) {
    std::vector<std::byte> out;
    out.reserve(payload.size() + kEnvelopeOverhead);
    const auto* magic = reinterpret_cast<const std::byte*>(format.magic);
    out.insert(out.end(), magic, magic + sizeof format.magic);
    append(out, format.version);
    append(out, dimension);
    append(out, static_cast<std::uint64_t>(payload.size()));
    out.insert(out.end(), payload.begin(), payload.end());
    append(out, checksum(payload));
    return out;
}

Result<std::span<const std::byte>> openEnvelope(const EnvelopeFormat& format,
                                                std::uint32_t dimension,
                                                std::span<const std::byte> bytes) {
    const std::string name = format.name;
    const std::size_t prefix = std::min(bytes.size(), sizeof format.magic);
    if (prefix > 0 && std::memcmp(bytes.data(), format.magic, prefix) != 0) {
        return dataLoss("not a rhizo " + name + ": it does not start with \"" +
                        std::string(format.magic, sizeof format.magic) + "\"");
    }
    if (bytes.size() < kEnvelopeOverhead) {
        return dataLoss(name + " is truncated: " + std::to_string(bytes.size()) +
                        " bytes, shorter than its " + std::to_string(kEnvelopeOverhead) +
                        "-byte header and checksum");
    }
    const auto version = readAt<std::uint32_t>(bytes, 8);
    const auto dim = readAt<std::uint32_t>(bytes, 12);
    const auto size = readAt<std::uint64_t>(bytes, 16);
    if (version != format.version) {
        return dataLoss(name + " format version " + std::to_string(version) +
                        " is not supported (this build reads version " +
                        std::to_string(format.version) + ")");
    }
    if (dim != dimension) {
        return dataLoss(name + " is " + std::to_string(dim) + "D, expected " +
                        std::to_string(dimension) + "D");
    }
    const std::size_t have = bytes.size() - kEnvelopeOverhead;
    if (size != have) {
        return dataLoss(name + " is " + (have < size ? "truncated" : "padded") + ": payload " +
                        std::to_string(have) + " bytes, header says " + std::to_string(size));
    }
    const auto payload = bytes.subspan(kHeader, have);
    const auto stored = readAt<std::uint64_t>(bytes, kHeader + have);
    const std::uint64_t computed = checksum(payload);
    if (stored != computed) {
        return dataLoss(name + " checksum mismatch: the data is corrupt (stored " +
                        std::to_string(stored) + ", computed " + std::to_string(computed) + ")");
    }
    return payload;
}

}  // namespace rhizo
