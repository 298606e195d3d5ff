#include "server/jobs/submitter.hpp"

#include <algorithm>
#include <optional>

#include "server/convert/growth_convert.hpp"
#include "server/convert/spec_json.hpp"
#include "server/convert/specimen_convert.hpp"
#include "server/convert/sweep_expand.hpp"
#include "server/convert/trial_convert.hpp"

namespace rhizo::server {

JobKind kindOf(const v1::JobSpec& spec) {
    switch (spec.kind_case()) {
        case v1::JobSpec::kSpecimen:
            return JobKind::kSpecimen;
        case v1::JobSpec::kGrowth:
            return JobKind::kGrowth;
        case v1::JobSpec::kPullout:
            return JobKind::kPullout;
        case v1::JobSpec::kShear:
            return JobKind::kShear;
        case v1::JobSpec::kSweep:
            return JobKind::kSweep;
        default:
            return JobKind::kUnspecified;
    }
}

Submitter::Submitter(JobStore& store, Scheduler& scheduler, Limits limits, std::string modelVersion,
                     int threadsPerJob)
    : store_(store),
      scheduler_(scheduler),
      limits_(limits),
      modelVersion_(std::move(modelVersion)),
      threads_(threadsPerJob) {}

Submitter::Ref Submitter::add(Plan& plan, JobKind kind, const v1::JobSpec& resolved,
                              const std::vector<Ref>& inputs, std::uint64_t seed, JobId parent) {
    const std::string json = toJson(resolved);
    std::vector<std::string> inputHashes;
    for (const Ref& r : inputs) inputHashes.push_back(r.hash);
    Ref ref{0, specHash(modelVersion_, static_cast<int>(kind), json, inputHashes), resolved, seed};
    std::sort(inputHashes.begin(), inputHashes.end());
    ReuseKey key{ref.hash, kind, json, modelVersion_, inputHashes};
    for (std::size_t k = 0; k < plan.keys.size(); ++k) {  // the same job twice in one request
        const ReuseKey& other = plan.keys[k];
        if (other.specHash == key.specHash && other.kind == key.kind &&
            other.specJson == key.specJson && other.inputHashes == key.inputHashes) {  // sorted
            ref.id = -static_cast<JobId>(k + 1);
            return ref;
        }
    }
    if (auto old = store_.findReusable(key)) {
        ref.id = *old;
        return ref;
    }
    JobRecord job;
    job.kind = kind;
    job.specJson = json;
    job.specHash = ref.hash;
    job.parentId = parent;
    for (const Ref& r : inputs) job.inputs.push_back(r.id);
    job.seed = seed;
    job.modelVersion = modelVersion_;
    job.threads = threads_;
    plan.batch.push_back(std::move(job));
    plan.keys.push_back(std::move(key));
    ref.id = -static_cast<JobId>(plan.batch.size());
    return ref;
}

Result<Submitter::Ref> Submitter::existingJob(const std::string& idText, JobKind kind,
                                              const std::string& path) {
    const JobId id = parseJobId(idText);
    auto job = id > 0 ? store_.get(id) : std::nullopt;
    if (!job) return Status(StatusCode::kNotFound, path + ": no job '" + idText + "'");
    if (job->kind != kind) {
        return invalidArgument(path + ": job " + idText + " is a " + kindName(job->kind) +
                               " job, a " + kindName(kind) + " job is needed");
    }
    if (job->state == JobState::kFailed || job->state == JobState::kCancelled) {
        return Status(StatusCode::kFailedPrecondition,
                      path + ": job " + idText + " is " + stateName(job->state) +
                          (job->error.empty() ? "" : " (" + job->error + ")"));
    }
    Ref ref{id, job->specHash, {}, job->seed};
    RHIZO_RETURN_IF_ERROR(fromJson(job->specJson, ref.resolved, path));
    return ref;
}

Result<Submitter::Ref> Submitter::specimenInput(const v1::SpecimenInput& in,
                                                const std::string& path, Plan& plan) {
    if (in.has_spec()) {
        v1::JobSpec spec;
        *spec.mutable_specimen() = in.spec();
        return planSpec(spec, path + ".spec", plan, 0);
    }
    if (!in.job_id().empty()) return existingJob(in.job_id(), JobKind::kSpecimen, path + ".job_id");
    return invalidArgument(path + ": name a specimen job (job_id) or embed its spec");
}

Result<Submitter::Ref> Submitter::growthInput(const v1::GrowthInput& in, const std::string& path,
                                              Plan& plan) {
    if (in.has_spec()) {
        v1::JobSpec spec;
        *spec.mutable_growth() = in.spec();
        return planSpec(spec, path + ".spec", plan, 0);
    }
    if (!in.job_id().empty()) return existingJob(in.job_id(), JobKind::kGrowth, path + ".job_id");
    return invalidArgument(path + ": name a growth job (job_id) or embed its spec");
}

Result<Submitter::Ref> Submitter::specimenOfGrowth(const Ref& growth, const Plan& plan,
                                                   const std::string& path) {
    JobId specimen = 0;
    if (growth.id > 0) {
        auto job = store_.get(growth.id);
        if (job && !job->inputs.empty()) specimen = job->inputs[0];
    } else {
        const JobRecord& job = plan.batch.at(static_cast<std::size_t>(-growth.id - 1));
        if (!job.inputs.empty()) specimen = job.inputs[0];
    }
    if (specimen > 0) return existingJob(formatJobId(specimen), JobKind::kSpecimen, path);
    if (specimen == 0) {
        return Status(StatusCode::kFailedPrecondition,
                      path + ": the growth to shear has no specimen input for the control");
    }
    const JobRecord& job = plan.batch.at(static_cast<std::size_t>(-specimen - 1));
    Ref ref{specimen, job.specHash, {}, job.seed};
    RHIZO_RETURN_IF_ERROR(fromJson(job.specJson, ref.resolved, path));
    return ref;
}

Result<Submitter::Ref> Submitter::planSpec(v1::JobSpec spec, const std::string& path, Plan& plan,
                                           JobId parent) {
    const JobKind kind = kindOf(spec);
    switch (kind) {
        case JobKind::kSpecimen: {
            RHIZO_RETURN_IF_ERROR(resolveSpecimen(*spec.mutable_specimen(), path, limits_));
            return add(plan, kind, spec, {}, spec.specimen().seed(), parent);
        }
        case JobKind::kGrowth: {
            auto up = specimenInput(spec.growth().specimen(), path + ".specimen", plan);
            if (!up) return up.status();
            RHIZO_RETURN_IF_ERROR(resolveGrowth(
                *spec.mutable_growth(), specimenBox(up->resolved.specimen()), path, limits_));
            spec.mutable_growth()->clear_specimen();
            return add(plan, kind, spec, {*up}, up->seed, parent);
        }
        case JobKind::kPullout: {
            auto up = growthInput(spec.pullout().growth(), path + ".growth", plan);
            if (!up) return up.status();
            RHIZO_RETURN_IF_ERROR(resolvePullout(
                *spec.mutable_pullout(), up->resolved.growth().roots_size(), path, limits_));
            spec.mutable_pullout()->clear_growth();
            return add(plan, kind, spec, {*up}, up->seed, parent);
        }
        case JobKind::kShear:
            return planShear(std::move(spec), path, plan, parent);
        case JobKind::kSweep:
            return planSweep(spec.sweep(), path, plan);
        default:
            return invalidArgument(path +
                                   ": the spec names no job kind (specimen, growth, "
                                   "pullout, shear or sweep)");
    }
}

Result<Submitter::Ref> Submitter::planShear(v1::JobSpec spec, const std::string& path, Plan& plan,
                                            JobId parent) {
    const JobKind kind = JobKind::kShear;
    v1::ShearSpec& s = *spec.mutable_shear();
    Result<Ref> up = invalidArgument(path + ": name or embed the specimen or growth to shear");
    // An embedded source's fields are named by their own path (shear.specimen.porosity).
    if (s.has_specimen()) {
        v1::JobSpec source;
        *source.mutable_specimen() = s.specimen();
        up = planSpec(source, path + ".specimen", plan, 0);
    } else if (s.has_growth()) {
        v1::JobSpec source;
        *source.mutable_growth() = s.growth();
        up = planSpec(source, path + ".growth", plan, 0);
    } else if (!s.specimen_job_id().empty()) {
        up = existingJob(s.specimen_job_id(), JobKind::kSpecimen, path + ".specimen_job_id");
    } else if (!s.growth_job_id().empty()) {
        up = existingJob(s.growth_job_id(), JobKind::kGrowth, path + ".growth_job_id");
    }
    if (!up) return up.status();
    // The box is the one of the specimen this shear descends from: the source itself,
    // or the growth's own input (planned in this batch, or stored) — never another
    // specimen of the batch.
    std::optional<Ref> specimen;
    if (up->resolved.has_growth()) {
        auto of = specimenOfGrowth(*up, plan, path);
        if (!of) return of.status();
        specimen = std::move(*of);
    }
    const v1::SpecimenSpec& source =
        specimen ? specimen->resolved.specimen() : up->resolved.specimen();
    RHIZO_RETURN_IF_ERROR(resolveShear(s, specimenBox(source), path, limits_));
    s.clear_source();
    std::vector<Ref> inputs{*up};
    if (specimen) {
        // Rooted: the unrooted control is the same shear of the growth's specimen, a
        // job of its own (an identical control already submitted is reused).
        inputs.push_back(add(plan, kind, spec, {*specimen}, specimen->seed, 0));
    }
    return add(plan, kind, spec, inputs, up->seed, parent);
}

Result<Submitter::Ref> Submitter::planSweep(const v1::SweepSpec& sweep, const std::string& path,
                                            Plan& plan) {
    auto children = expandSweep(sweep, path, limits_);
    if (!children) return children.status();
    v1::JobSpec self;
    *self.mutable_sweep() = sweep;
    const std::string json = toJson(self);
    const std::string hash = specHash(modelVersion_, static_cast<int>(JobKind::kSweep), json, {});
    // A sweep's hash covers its own spec only; its inputs are the children it expands to.
    if (auto old =
            store_.findReusable({hash, JobKind::kSweep, json, modelVersion_, std::nullopt})) {
        return Ref{*old, hash, self, 0};
    }
    JobRecord job;
    job.kind = JobKind::kSweep;
    job.specJson = json;
    job.specHash = hash;
    job.modelVersion = modelVersion_;
    job.threads = threads_;
    plan.batch.push_back(job);
    plan.keys.push_back({hash, JobKind::kSweep, json, modelVersion_, std::nullopt});
    const std::size_t index = plan.batch.size() - 1;
    const JobId selfRef = -static_cast<JobId>(plan.batch.size());
    std::vector<JobId> inputs;
    for (std::size_t k = 0; k < children->size(); ++k) {
        const v1::JobSpec& spec = (*children)[k];
        auto child =
            planSpec(spec, path + ".children[" + std::to_string(k) + "]." + kindName(kindOf(spec)),
                     plan, selfRef);
        if (!child) return child.status();
        inputs.push_back(child->id);
    }
    plan.batch[index].inputs = inputs;
    return Ref{selfRef, hash, self, 0};
}

Status Submitter::sameSubmission(JobId keyed, const Ref& top, JobKind kind,
                                 const std::string& key) {
    auto job = store_.get(keyed);
    if (!job) return Status(StatusCode::kInternal, "the job of idempotency key vanished");
    // The same spec: the same kind and resolved spec, and the same inputs (the hash covers
    // them) unless the model version changed since (the hash covers it too).
    const bool same = job->kind == kind && job->specJson == toJson(top.resolved) &&
                      (job->specHash == top.hash || job->modelVersion != modelVersion_);
    if (same) return Status::ok();
    return Status(StatusCode::kFailedPrecondition,
                  "idempotency key '" + key + "' belongs to job " + formatJobId(keyed) + " (a " +
                      kindName(job->kind) +
                      " job) submitted with another spec: a key names one submission; use a "
                      "new key for a new spec");
}

Result<Plan> Submitter::plan(const v1::SubmitJobRequest& request) {
    Plan plan;
    const JobKind kind = kindOf(request.spec());
    auto top = planSpec(request.spec(), kindName(kind), plan, 0);
    if (!top) return top.status();
    const std::string& key = request.idempotency_key();
    if (!key.empty()) {
        if (auto id = store_.findByIdempotencyKey(key)) {
            RHIZO_RETURN_IF_ERROR(sameSubmission(*id, *top, kind, key));
            Plan keyed;
            keyed.existing = *id;
            keyed.deduplicated = true;
            return keyed;
        }
    }
    if (top->id > 0) {
        plan.existing = top->id;
        plan.reused = true;
        plan.batch.clear();
        return plan;
    }
    plan.top = static_cast<int>(-top->id - 1);
    return plan;
}

Result<SubmitResult> Submitter::commit(Plan& plan, const v1::SubmitJobRequest& request,
                                       const std::string& owner) {
    std::lock_guard lock(mutex_);
    const std::map<std::string, std::string> labels(request.labels().begin(),
                                                    request.labels().end());
    const auto existing = [&]() -> Result<SubmitResult> {
        RHIZO_RETURN_IF_ERROR(store_.recordSubmissionLabels(plan.existing, labels));
        return SubmitResult{plan.existing, plan.reused, plan.deduplicated};
    };
    if (plan.existing > 0) return existing();
    // Re-plan under the lock: another submission may have stored the same key or specs since.
    auto fresh = this->plan(request);
    if (!fresh) return fresh.status();
    plan = std::move(*fresh);
    if (plan.existing > 0) return existing();
    const std::size_t queued = scheduler_.queued();
    if (queued + plan.batch.size() > static_cast<std::size_t>(limits_.maxQueuedJobs)) {
        return Status(StatusCode::kResourceExhausted,
                      "the queue holds " + std::to_string(queued) + " jobs; " +
                          std::to_string(plan.batch.size()) + " more exceed the limit of " +
                          std::to_string(limits_.maxQueuedJobs) + " (--max-queued-jobs)");
    }
    plan.batch[static_cast<std::size_t>(plan.top)].idempotencyKey = request.idempotency_key();
    for (JobRecord& job : plan.batch) {
        job.owner = owner;
        job.labels = labels;
    }
    RHIZO_RETURN_IF_ERROR(scheduler_.submit(plan.batch));
    const JobId top = plan.batch[static_cast<std::size_t>(plan.top)].id;
    // After the batch (its own labels are in it): a crash in between leaves the reused jobs
    // unlabelled until the same request is retried with its idempotency key.
    RHIZO_RETURN_IF_ERROR(store_.recordSubmissionLabels(top, labels));
    return SubmitResult{top, false, false};
}

}  // namespace rhizo::server
