// StreamState's stream: the job's final state decoded once (grain_state.hpp), then one header
// and blocks of at most `max_grains_per_chunk` grains, one write in flight at a time; only the
// block being written exists as a message.
#include <algorithm>
#include <atomic>
#include <memory>

#include "server/rpc/grain_state.hpp"
#include "server/rpc/simulations_service.hpp"
#include "server/rpc/status_map.hpp"

namespace rhizo::server {

namespace {

constexpr int kDefaultChunk = 4096;
constexpr int kMaxChunk = 32768;  ///< ≈ 3 MB a block in 3D, under gRPC's 4 MB default

class StateReactor final : public grpc::ServerWriteReactor<v1::StateChunk> {
  public:
    StateReactor(GrainState state, std::size_t chunk) : state_(std::move(state)), chunk_(chunk) {}

    void start() {
        auto* h = message_.mutable_header();
        h->set_job_id(formatJobId(state_.job));
        h->set_dimension(state_.dimension);
        h->set_step(state_.step);
        h->set_simulated_time_s(state_.time);
        for (double v : state_.boxLo) h->add_box_lo_m(v);
        for (double v : state_.boxHi) h->add_box_hi_m(v);
        h->set_grains(static_cast<std::int64_t>(state_.grains()));
        h->set_chunks(static_cast<std::int32_t>((state_.grains() + chunk_ - 1) / chunk_));
        if (state_.reference > 0) {
            h->set_displacement_reference_id(formatJobId(state_.reference));
            h->set_displacement_source(state_.fromArtefact ? "artefact" : "states");
        }
        StartWrite(&message_);
    }

    void OnWriteDone(bool ok) override {
        if (!ok) {
            finishOnce(toGrpc(cancelled("the reader went away")));
            return;
        }
        if (next_ >= state_.grains()) {
            finishOnce(grpc::Status::OK);
            return;
        }
        fillBlock();
        StartWrite(&message_);
    }

    void OnCancel() override { finishOnce(toGrpc(cancelled("stream cancelled"))); }
    void OnDone() override { delete this; }

  private:
    /// The next block, [next_, next_ + chunk_), into message_.
    void fillBlock() {
        message_.Clear();
        auto* b = message_.mutable_grains();
        const std::size_t end = std::min(state_.grains(), next_ + chunk_);
        const auto d = static_cast<std::size_t>(state_.dimension);
        b->set_first(static_cast<std::int64_t>(next_));
        for (std::size_t k = next_; k < end; ++k) {
            b->add_id(state_.id[k]);
            b->add_radius_m(state_.radius[k]);
            for (std::size_t a = 0; a < d; ++a) {
                b->add_position_m(state_.position[k * d + a]);
                b->add_velocity_m_per_s(state_.velocity[k * d + a]);
                if (!state_.displacement.empty()) {
                    b->add_displacement_m(state_.displacement[k * d + a]);
                }
            }
        }
        next_ = end;
    }

    void finishOnce(const grpc::Status& status) {
        if (!finished_.exchange(true)) Finish(status);
    }

    GrainState state_;
    std::size_t chunk_;
    std::size_t next_ = 0;
    v1::StateChunk message_;
    std::atomic<bool> finished_{false};
};

/// A stream that only finishes with `status`.
class RefusedReactor final : public grpc::ServerWriteReactor<v1::StateChunk> {
  public:
    explicit RefusedReactor(const grpc::Status& status) { Finish(status); }
    void OnDone() override { delete this; }
};

}  // namespace

grpc::ServerWriteReactor<v1::StateChunk>* SimulationsService::StreamState(
    grpc::CallbackServerContext* ctx, const v1::StreamStateRequest* req) {
    if (grpc::Status refused = authorize(ctx); !refused.ok()) return new RefusedReactor(refused);
    const int chunk = req->max_grains_per_chunk();
    if (chunk < 0 || chunk > kMaxChunk) {
        return new RefusedReactor(toGrpc(invalidArgument(
            "max_grains_per_chunk = " + std::to_string(chunk) + ": must be in [0, " +
            std::to_string(kMaxChunk) + "] (0 = " + std::to_string(kDefaultChunk) + ")")));
    }
    const JobId id = parseJobId(req->id());
    auto state =
        id > 0 ? loadGrainState(deps_.store, deps_.files, id)
               : Result<GrainState>(Status(StatusCode::kNotFound, "no job '" + req->id() + "'"));
    if (!state) return new RefusedReactor(toGrpc(state.status()));
    auto* reactor = new StateReactor(std::move(*state),
                                     static_cast<std::size_t>(chunk == 0 ? kDefaultChunk : chunk));
    reactor->start();
    return reactor;
}

}  // namespace rhizo::server
