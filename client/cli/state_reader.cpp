#include "client/cli/state_reader.hpp"

#include <cmath>

namespace rhizo::cli {

namespace {

/// Appends block `b` to `out`; false when it does not continue the stream consistently.
bool append(const v1::GrainBlock& b, StateData* out) {
    const auto d = static_cast<int>(out->dimension());
    const int n = b.id_size();
    if (b.first() != static_cast<std::int64_t>(out->grains()) || b.radius_m_size() != n ||
        b.position_m_size() != d * n || b.velocity_m_per_s_size() != d * n ||
        (b.displacement_m_size() != 0 && b.displacement_m_size() != d * n)) {
        return false;
    }
    out->id.insert(out->id.end(), b.id().begin(), b.id().end());
    out->radius.insert(out->radius.end(), b.radius_m().begin(), b.radius_m().end());
    out->position.insert(out->position.end(), b.position_m().begin(), b.position_m().end());
    out->velocity.insert(out->velocity.end(), b.velocity_m_per_s().begin(),
                         b.velocity_m_per_s().end());
    out->displacement.insert(out->displacement.end(), b.displacement_m().begin(),
                             b.displacement_m().end());
    return true;
}

}  // namespace

double StateData::displacementNorm(std::size_t k) const {
    if (displacement.empty()) return 0.0;
    const auto d = static_cast<std::size_t>(dimension());
    double s = 0.0;
    for (std::size_t a = 0; a < d; ++a) s += displacement[k * d + a] * displacement[k * d + a];
    return std::sqrt(s);
}

grpc::Status readState(Connection& c, const std::string& id, StateData* out,
                       int maxGrainsPerChunk) {
    v1::StreamStateRequest req;
    req.set_id(id);
    req.set_max_grains_per_chunk(maxGrainsPerChunk);
    auto ctx = c.context();  // the whole stream within --timeout
    auto reader = c.stub().StreamState(ctx.get(), req);
    v1::StateChunk chunk;
    bool headed = false, consistent = true;
    while (reader->Read(&chunk)) {
        if (chunk.has_header()) {
            out->header = chunk.header();
            headed = true;
        } else if (!headed || !append(chunk.grains(), out)) {
            consistent = false;
        }
    }
    grpc::Status s = reader->Finish();
    if (!s.ok()) return s;
    if (!consistent || !headed ||
        static_cast<std::int64_t>(out->grains()) != out->header.grains() ||
        (!out->displacement.empty() && out->displacement.size() != out->position.size())) {
        return {grpc::StatusCode::DATA_LOSS, "the state of " + id + " did not arrive whole (" +
                                                 std::to_string(out->grains()) + " of " +
                                                 std::to_string(out->header.grains()) + " grains)"};
    }
    return grpc::Status::OK;
}

}  // namespace rhizo::cli
