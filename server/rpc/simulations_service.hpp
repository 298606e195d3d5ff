#pragma once
/// rhizo.v1.Simulations on gRPC's callback API: a thin final class that checks the bearer
/// token (which names the caller: users.hpp), translates messages and delegates to the
/// Submitter, Scheduler and JobStore. A job's owner is the user who submitted it; CancelJob
/// refuses (PERMISSION_DENIED, naming the owner) a job of another user unless the caller is an
/// admin, and so a job whose unfinished dependents another user owns (cancelling it would
/// cancel them).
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
#include "server/rpc/users.hpp"
#include "server/store/job_store.hpp"

namespace rhizo::server {

struct ServiceDeps {
    JobStore& store;
    Scheduler& scheduler;
    Submitter& submitter;
    Users users;                 ///< of the token file; none = no authentication
    const ArtefactFiles& files;  ///< the stored artefacts GetDisplacement and StreamState read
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
    grpc::ServerUnaryReactor* GetDisplacement(grpc::CallbackServerContext* ctx,
                                              const v1::GetDisplacementRequest* req,
                                              v1::DisplacementField* resp) override;
    /// SubmitJob's planning alone (nothing stored) with the field table recorded as it checks.
    grpc::ServerUnaryReactor* ResolveSpec(grpc::CallbackServerContext* ctx,
                                          const v1::ResolveSpecRequest* req,
                                          v1::ResolveSpecResponse* resp) override;
    /// The job's stored final state in bounded blocks (state_reactor.cpp).
    grpc::ServerWriteReactor<v1::StateChunk>* StreamState(
        grpc::CallbackServerContext* ctx, const v1::StreamStateRequest* req) override;

  private:
    /// Runs `body` unless the call lacks the token; finishes the call with its status.
    grpc::ServerUnaryReactor* unary(grpc::CallbackServerContext* ctx,
                                    const std::function<grpc::Status()>& body);
    grpc::Status authorize(const grpc::CallbackServerContext* ctx) const;
    /// The authorised caller (the anonymous admin without a token file); nullptr when none.
    const User* caller(const grpc::CallbackServerContext* ctx) const;
    /// OK when `user` may cancel `id` and the unfinished jobs that depend on it.
    grpc::Status mayCancel(const User& user, JobId id);
    Result<JobRecord> findJob(const std::string& id) const;

    ServiceDeps deps_;
};

/// The stream reactor of WatchJob (an error status when the job is unknown).
grpc::ServerWriteReactor<v1::JobEvent>* makeWatchReactor(Scheduler& scheduler, JobId id,
                                                         grpc::Status refused);

}  // namespace rhizo::server
