#include "server/rpc/simulations_service.hpp"

#include <exception>
#include <set>

#include "server/convert/spec_json.hpp"
#include "server/rpc/proto_convert.hpp"
#include "server/rpc/spec_fields.hpp"
#include "server/rpc/status_map.hpp"

namespace rhizo::server {

namespace {

const User kAnonymous{"", "", true};

}  // namespace

const User* SimulationsService::caller(const grpc::CallbackServerContext* ctx) const {
    if (!deps_.users.required()) return &kAnonymous;
    const auto& md = ctx->client_metadata();
    auto it = md.find("authorization");
    if (it == md.end()) return nullptr;
    return deps_.users.find(std::string(it->second.data(), it->second.size()));
}

grpc::Status SimulationsService::authorize(const grpc::CallbackServerContext* ctx) const {
    if (caller(ctx)) return grpc::Status::OK;
    if (ctx->client_metadata().count("authorization") == 0) {
        return unauthenticated("this server needs 'authorization: Bearer <token>'");
    }
    return unauthenticated("the bearer token is not valid");
}

grpc::Status SimulationsService::mayCancel(const User& user, JobId id) {
    if (user.admin) return grpc::Status::OK;
    auto job = deps_.store.get(id);
    if (!job) return grpc::Status::OK;  // the scheduler answers NOT_FOUND
    if (job->owner != user.name) {
        return permissionDenied(
            "job " + formatJobId(id) + " belongs to " +
            (job->owner.empty() ? "no user (submitted without a token)" : "'" + job->owner + "'") +
            ": '" + user.name + "' may cancel only their own jobs (an admin any)");
    }
    if (isFinal(job->state)) return grpc::Status::OK;
    // Cancelling a job cancels its unfinished dependents: they must be the caller's too.
    std::vector<JobId> todo = deps_.store.dependents(id);
    std::set<JobId> seen;
    while (!todo.empty()) {
        const JobId next = todo.back();
        todo.pop_back();
        if (!seen.insert(next).second) continue;
        auto dep = deps_.store.get(next);
        if (!dep || isFinal(dep->state)) continue;
        if (dep->owner != user.name) {
            return permissionDenied("job " + formatJobId(id) + " is an input of " +
                                    formatJobId(next) + " of '" + dep->owner +
                                    "', which cancelling it would cancel");
        }
        for (JobId more : deps_.store.dependents(next)) todo.push_back(more);
    }
    return grpc::Status::OK;
}

grpc::ServerUnaryReactor* SimulationsService::unary(grpc::CallbackServerContext* ctx,
                                                    const std::function<grpc::Status()>& body) {
    auto* reactor = ctx->DefaultReactor();
    grpc::Status status = authorize(ctx);
    if (status.ok()) {
        try {
            status = body();
        } catch (const std::exception& e) {  // third-party code: caught at the boundary
            status = toGrpc(Status(StatusCode::kInternal, e.what()));
        }
    }
    reactor->Finish(status);
    return reactor;
}

Result<JobRecord> SimulationsService::findJob(const std::string& id) const {
    const JobId parsed = parseJobId(id);
    auto job = parsed > 0 ? deps_.store.get(parsed) : std::nullopt;
    if (!job) return Status(StatusCode::kNotFound, "no job '" + id + "'");
    return *job;
}

grpc::ServerUnaryReactor* SimulationsService::SubmitJob(grpc::CallbackServerContext* ctx,
                                                        const v1::SubmitJobRequest* req,
                                                        v1::SubmitJobResponse* resp) {
    return unary(ctx, [&] {
        auto plan = deps_.submitter.plan(*req);
        if (!plan) return toGrpc(plan.status());
        auto done = deps_.submitter.commit(*plan, *req, caller(ctx)->name);
        if (!done) return toGrpc(done.status());
        auto job = deps_.store.get(done->id);
        if (!job) return toGrpc(Status(StatusCode::kInternal, "submitted job vanished"));
        toProto(*job, *resp->mutable_job());
        resp->set_reused(done->reused);
        resp->set_deduplicated(done->deduplicated);
        return grpc::Status::OK;
    });
}

grpc::ServerUnaryReactor* SimulationsService::GetJob(grpc::CallbackServerContext* ctx,
                                                     const v1::GetJobRequest* req, v1::Job* resp) {
    return unary(ctx, [&] {
        auto job = findJob(req->id());
        if (!job) return toGrpc(job.status());
        toProto(*job, *resp);
        return grpc::Status::OK;
    });
}

grpc::ServerUnaryReactor* SimulationsService::ListJobs(grpc::CallbackServerContext* ctx,
                                                       const v1::ListJobsRequest* req,
                                                       v1::ListJobsResponse* resp) {
    return unary(ctx, [&] {
        JobFilter f;
        f.kind = static_cast<JobKind>(req->kind());
        f.state = static_cast<JobState>(req->state());
        if (!req->label().empty()) {
            const auto eq = req->label().find('=');
            if (eq == std::string::npos) {
                return toGrpc(
                    invalidArgument("label: expected key=value, got '" + req->label() + "'"));
            }
            f.labelKey = req->label().substr(0, eq);
            f.labelValue = req->label().substr(eq + 1);
        }
        f.owner = req->owner();
        if (req->has_created_after()) f.createdAfter = fromTimestamp(req->created_after());
        if (req->has_created_before()) f.createdBefore = fromTimestamp(req->created_before());
        if (!req->parent_id().empty()) {
            auto parent = findJob(req->parent_id());
            if (!parent) return toGrpc(parent.status());
            f.parentId = parent->id;
        }
        if (req->page_size() < 0 || req->page_size() > 1000) {
            return toGrpc(invalidArgument("page_size = " + std::to_string(req->page_size()) +
                                          ": must be in [0, 1000] (0 = 100)"));
        }
        const int size = req->page_size() == 0 ? 100 : req->page_size();
        f.afterId = req->page_token().empty() ? 0 : parseJobId(req->page_token());
        if (!req->page_token().empty() && f.afterId == 0) {
            return toGrpc(invalidArgument("page_token is not valid"));
        }
        f.limit = size + 1;
        auto jobs = deps_.store.list(f);
        const bool more = static_cast<int>(jobs.size()) > size;
        if (more) jobs.pop_back();
        for (const auto& j : jobs) toProto(j, *resp->add_jobs());
        if (more) resp->set_next_page_token(formatJobId(jobs.back().id));
        return grpc::Status::OK;
    });
}

grpc::ServerUnaryReactor* SimulationsService::CancelJob(grpc::CallbackServerContext* ctx,
                                                        const v1::CancelJobRequest* req,
                                                        v1::Job* resp) {
    return unary(ctx, [&] {
        const JobId id = parseJobId(req->id());
        if (auto allowed = mayCancel(*caller(ctx), id); !allowed.ok()) return allowed;
        auto job = deps_.scheduler.cancel(id);
        if (!job) return toGrpc(Status(job.status().code(), "no job '" + req->id() + "'"));
        toProto(*job, *resp);
        return grpc::Status::OK;
    });
}

grpc::ServerWriteReactor<v1::JobEvent>* SimulationsService::WatchJob(
    grpc::CallbackServerContext* ctx, const v1::WatchJobRequest* req) {
    grpc::Status refused = authorize(ctx);
    const JobId id = parseJobId(req->id());
    if (refused.ok() && (id <= 0 || !deps_.store.get(id))) {
        refused = toGrpc(Status(StatusCode::kNotFound, "no job '" + req->id() + "'"));
    }
    return makeWatchReactor(deps_.scheduler, id, refused);
}

grpc::ServerUnaryReactor* SimulationsService::GetResult(grpc::CallbackServerContext* ctx,
                                                        const v1::GetResultRequest* req,
                                                        v1::JobResult* resp) {
    return unary(ctx, [&] {
        auto job = findJob(req->id());
        if (!job) return toGrpc(job.status());
        resp->set_job_id(formatJobId(job->id));
        resp->set_state(static_cast<v1::JobState>(job->state));
        resp->set_error(job->error);
        resp->set_failure_mode(deps_.store.failureMode(job->id));
        for (const Metric& m : deps_.store.metrics(job->id)) {
            auto* out = resp->add_metrics();
            out->set_name(m.name);
            out->set_value(m.value);
            out->set_unit(m.unit);
        }
        for (const JobWarning& w : job->warnings) toProto(w, *resp->add_warnings());
        return grpc::Status::OK;
    });
}

grpc::ServerUnaryReactor* SimulationsService::GetSeries(grpc::CallbackServerContext* ctx,
                                                        const v1::GetSeriesRequest* req,
                                                        v1::GetSeriesResponse* resp) {
    return unary(ctx, [&] {
        auto job = findJob(req->id());
        if (!job) return toGrpc(job.status());
        auto series = deps_.store.series(job->id, req->name());
        if (series.empty() && !req->name().empty()) {
            return toGrpc(Status(StatusCode::kNotFound,
                                 "job " + req->id() + " has no series '" + req->name() + "'"));
        }
        for (const auto& s : series) toProto(s, *resp->add_series());
        return grpc::Status::OK;
    });
}

grpc::ServerUnaryReactor* SimulationsService::GetTrajectory(grpc::CallbackServerContext* ctx,
                                                            const v1::GetTrajectoryRequest* req,
                                                            v1::GetTrajectoryResponse* resp) {
    return unary(ctx, [&] {
        auto job = findJob(req->id());
        if (!job) return toGrpc(job.status());
        for (const auto& t : deps_.store.trajectories(job->id)) toProto(t, *resp->add_roots());
        return grpc::Status::OK;
    });
}

grpc::ServerUnaryReactor* SimulationsService::GetDisplacement(grpc::CallbackServerContext* ctx,
                                                              const v1::GetDisplacementRequest* req,
                                                              v1::DisplacementField* resp) {
    return unary(ctx, [&] {
        auto job = findJob(req->id());
        if (!job) return toGrpc(job.status());
        const auto artefact = deps_.store.latestArtefact(job->id, "displacement");
        if (!artefact) {
            return toGrpc(
                Status(StatusCode::kNotFound,
                       "job " + req->id() +
                           " has no displacement field (a succeeded growth job has one)"));
        }
        auto bytes = deps_.files.read(*artefact);
        if (!bytes) return toGrpc(bytes.status());
        if (!resp->ParseFromArray(bytes->data(), static_cast<int>(bytes->size()))) {
            return toGrpc(Status(StatusCode::kDataLoss,
                                 "artefact " + artefact->file + " is not a DisplacementField"));
        }
        return grpc::Status::OK;
    });
}

grpc::ServerUnaryReactor* SimulationsService::ResolveSpec(grpc::CallbackServerContext* ctx,
                                                          const v1::ResolveSpecRequest* req,
                                                          v1::ResolveSpecResponse* resp) {
    return unary(ctx, [&] {
        v1::SubmitJobRequest submission;
        *submission.mutable_spec() = req->spec();
        RangeRecorder recorder;
        auto plan = deps_.submitter.plan(submission);
        if (!plan) return toGrpc(plan.status());
        std::string json;
        if (plan->existing > 0) {
            auto job = deps_.store.get(plan->existing);
            if (!job) return toGrpc(Status(StatusCode::kInternal, "reused job vanished"));
            json = job->specJson;
            resp->set_existing_job_id(formatJobId(plan->existing));
        } else {
            json = plan->batch[static_cast<std::size_t>(plan->top)].specJson;
        }
        if (const Status s = fromJson(json, *resp->mutable_resolved(), "resolved spec"); !s)
            return toGrpc(s);
        resp->set_new_jobs(static_cast<int>(plan->batch.size()));
        for (auto& f : specFields(resp->resolved(), recorder.ranges))
            *resp->add_fields() = std::move(f);
        for (auto& f : requestFields(req->spec(), recorder.ranges))
            *resp->add_request_fields() = std::move(f);
        return grpc::Status::OK;
    });
}

}  // namespace rhizo::server
