#pragma once
/// A versioned, checksummed container for restart data (world and growth checkpoints):
///   magic (8 bytes) | format version u32 | dimension u32 | payload size u64 | payload |
///   FNV-1a 64 of the payload u64
/// `openEnvelope` checks magic, version, dimension, size and checksum, in that order, and
/// returns the payload, or kDataLoss with a message that starts with the format's name.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/status.hpp"

namespace rhizo {

struct EnvelopeFormat {
    char magic[8];          ///< e.g. "RHZOCKPT" (not NUL-terminated)
    std::uint32_t version;  ///< the version this build writes and reads
    const char* name;       ///< for messages: "checkpoint", "growth checkpoint"
};

/// Header + checksum bytes around the payload.
inline constexpr std::size_t kEnvelopeOverhead = 8 + 4 + 4 + 8 + 8;

std::vector<std::byte> sealEnvelope(const EnvelopeFormat& format, std::uint32_t dimension,
                                    std::span<const std::byte> payload);

Result<std::span<const std::byte>> openEnvelope(const EnvelopeFormat& format,
                                                std::uint32_t dimension,
                                                std::span<const std::byte> bytes);

}  // namespace rhizo
