#pragma once
/// rhizo.v1.Simulations on gRPC's callback API: a thin final class that checks the bearer
/// token, translates messages and delegates to the Submitter, Scheduler and JobStore.
/// WatchJob streams through a WatchReactor (watch_reactor.cpp), StreamState through a
/// StateReactor (state_reactor.cpp). Thread-safety: gRPC calls the
/// methods from its own threads; everything behind them is thread-safe.

#include <functional>
#include <string>

#include "rhizo/v1/service.grpc.pb.h"
#include "server/jobs/progress_bus.hpp"
#include "server/jobs/scheduler.hpp"
#include "server/jobs/submitter.hpp"
#include "server/store/artefact_files.hpp"
#include "server/store/job_store.hpp"

namespace rhizo::server {

struct ServiceDeps {
    JobStore& store;
    Scheduler& scheduler;
    Submitter& submitter;
    std::string token;                     ///< empty = no authentication
    const ArtefactFiles* files = nullptr;  ///< the stored states StreamState reads
};

class SimulationsService final : public v1::Simulations::CallbackService {
  public:
    explicit SimulationsService(ServiceDeps deps) : deps_(std::move(deps)) {}

    grpc::ServerUnaryReactor* SubmitJob(grpc::CallbackServerContext* ctx,
                                        const v1::SubmitJobRequest* req,
                                        v1::SubmitJobResponse* resp) override;
    grpc::ServerUnaryReactor* GetJob(grpc::CallbackServerContext* ctx, const v1::GetJobRequest* req,
                                     v1::Job* resp) override;
    grpc::ServerUnaryReactor* ListJobs(grpc::CallbackServerContext* ctx,
                                       const v1::ListJobsRequest* req,
                                       v1::ListJobsResponse* resp) override;
    grpc::ServerUnaryReactor* CancelJob(grpc::CallbackServerContext* ctx,
                                        const v1::CancelJobRequest* req, v1::Job* resp) override;
    grpc::ServerWriteReactor<v1::JobEvent>* WatchJob(grpc::CallbackServerContext* ctx,
                                                     const v1::WatchJobRequest* req) override;
    grpc::ServerUnaryReactor* GetResult(grpc::CallbackServerContext* ctx,
                                        const v1::GetResultRequest* req,
                                        v1::JobResult* resp) override;
    grpc::ServerUnaryReactor* GetSeries(grpc::CallbackServerContext* ctx,
                                        const v1::GetSeriesRequest* req,
                                        v1::GetSeriesResponse* resp) override;
    grpc::ServerUnaryReactor* GetTrajectory(grpc::CallbackServerContext* ctx,
                                            const v1::GetTrajectoryRequest* req,
                                            v1::GetTrajectoryResponse* resp) override;
    /// The job's stored final state in bounded blocks (state_reactor.cpp).
    grpc::ServerWriteReactor<v1::StateChunk>* StreamState(
        grpc::CallbackServerContext* ctx, const v1::StreamStateRequest* req) override;

  private:
    /// Runs `body` unless the call lacks the token; finishes the call with its status.
    grpc::ServerUnaryReactor* unary(grpc::CallbackServerContext* ctx,
                                    const std::function<grpc::Status()>& body);
    grpc::Status authorize(const grpc::CallbackServerContext* ctx) const;
    Result<JobRecord> findJob(const std::string& id) const;

    ServiceDeps deps_;
};

/// The stream reactor of WatchJob (an error status when the job is unknown).
grpc::ServerWriteReactor<v1::JobEvent>* makeWatchReactor(Scheduler& scheduler, JobId id,
                                                         grpc::Status refused);

}  // namespace rhizo::server
