#pragma once
/// The job graph's entry, an application service: from a SubmitJob request to stored jobs —
/// validation of every spec through server/convert/ (embedded upstream specs become jobs of
/// their own), sweep expansion, content-addressed reuse, idempotency keys (a key reused with
/// another spec is refused, naming the job it belongs to) and the queue limit. `plan` touches
/// nothing; `commit` stores and schedules the planned batch.
///
/// Normalised form: the stored spec is the resolved spec (every default filled in) with its
/// upstream reference cleared — the upstream jobs are the job's inputs (Job.input_ids, table
/// job_inputs). The hash covers the model version, the kind, that spec and the inputs' hashes,
/// so naming an upstream by id or embedding the identical spec hash the same. A job is reused
/// only when its stored spec, kind, model version and inputs' hashes equal the new one's as
/// well (the hash is 64 bits: a collision must not return another job).
/// A shear of a growth also plans the unrooted control: a shear with the same resolved fields
/// of the growth's specimen (reused like any job), as a second input of the rooted shear.
/// A shear is checked against the box of the specimen it descends from: its own specimen, or
/// the growth's input (planned in the same request, or stored).
/// Thread-safety: `commit` serialises on a mutex (so identical concurrent submissions reuse).

#include <mutex>
#include <string>
#include <vector>

#include "rhizo/v1/service.pb.h"
#include "server/convert/field_check.hpp"
#include "server/jobs/scheduler.hpp"
#include "server/store/job_store.hpp"

namespace rhizo::server {

struct SubmitResult {
    JobId id = 0;
    bool reused = false;
    bool deduplicated = false;
};

struct Plan {
    std::vector<JobRecord> batch;
    std::vector<ReuseKey> keys;  ///< of each batch entry, to find the same job twice in a request
    int top = -1;                ///< index in batch of the job submitted, or −1 when `existing`
    JobId existing = 0;          ///< reused or deduplicated job
    bool reused = false;
    bool deduplicated = false;
};

class Submitter {
  public:
    Submitter(JobStore& store, Scheduler& scheduler, Limits limits, std::string modelVersion,
              int threadsPerJob);
    /// Validates and plans; nothing is stored.
    Result<Plan> plan(const v1::SubmitJobRequest& request);
    /// Stores and schedules a plan (re-checking the idempotency key and the queue limit). Every
    /// job it creates is owned by `owner` and carries the request's labels; the labels are also
    /// recorded against every job of the submission's graph it reused (a label finds the study).
    Result<SubmitResult> commit(Plan& plan, const v1::SubmitJobRequest& request,
                                const std::string& owner = "");
    const Limits& limits() const noexcept { return limits_; }

  private:
    struct Ref {
        JobId id = 0;  ///< > 0 an existing job, < 0 the batch's −id-th entry
        std::string hash;
        v1::JobSpec resolved;
        std::uint64_t seed = 0;
    };
    Result<Ref> planSpec(v1::JobSpec spec, const std::string& path, Plan& plan, JobId parent);
    /// A shear checked against the box of the specimen it descends from, with its control.
    Result<Ref> planShear(v1::JobSpec spec, const std::string& path, Plan& plan, JobId parent);
    Result<Ref> planSweep(const v1::SweepSpec& sweep, const std::string& path, Plan& plan);
    Result<Ref> specimenInput(const v1::SpecimenInput& in, const std::string& path, Plan& plan);
    Result<Ref> growthInput(const v1::GrowthInput& in, const std::string& path, Plan& plan);
    Result<Ref> existingJob(const std::string& idText, JobKind kind, const std::string& path);
    /// The specimen a planned or stored growth grows in.
    Result<Ref> specimenOfGrowth(const Ref& growth, const Plan& plan, const std::string& path);
    /// OK when the job `keyed` of idempotency key `key` was submitted with the spec planned as
    /// `top`; else kFailedPrecondition naming the job the key belongs to.
    Status sameSubmission(JobId keyed, const Ref& top, JobKind kind, const std::string& key);
    Ref add(Plan& plan, JobKind kind, const v1::JobSpec& resolved, const std::vector<Ref>& inputs,
            std::uint64_t seed, JobId parent);

    JobStore& store_;
    Scheduler& scheduler_;
    Limits limits_;
    std::string modelVersion_;
    int threads_;
    std::mutex mutex_;
};

/// The rhizo.v1 kind of a spec's oneof.
JobKind kindOf(const v1::JobSpec& spec);

}  // namespace rhizo::server
