#pragma once
/// The client side of StreamState: a job's final state read block by block into compact arrays
/// (no message ever holds the whole state). Thread-safety: one call per connection at a time.

#include <cstdint>
#include <string>
#include <vector>

#include "client/cli/connection.hpp"
#include "rhizo/v1/service.pb.h"

namespace rhizo::cli {

struct StateData {
    v1::StateHeader header;
    std::vector<std::int32_t> id;      ///< stable ids
    std::vector<double> position;      ///< [m], dimension() per grain
    std::vector<double> radius;        ///< [m]
    std::vector<double> velocity;      ///< [m/s], dimension() per grain
    std::vector<double> displacement;  ///< [m], dimension() per grain; empty = unknown

    int dimension() const { return header.dimension() == 3 ? 3 : 2; }
    std::size_t grains() const { return id.size(); }
    /// |displacement| of grain k [m], 0 when unknown.
    double displacementNorm(std::size_t k) const;
};

/// Reads the whole stream into `out`; DATA_LOSS when the blocks do not add up to the header
/// (a block out of order, or of inconsistent sizes); the whole stream is bounded by --timeout.
grpc::Status readState(Connection& c, const std::string& id, StateData* out,
                       int maxGrainsPerChunk = 0);

}  // namespace rhizo::cli
