#pragma once
/// The results database (SQLite): jobs, their inputs, labels and warnings, results and artefact
/// rows.
/// The server is the only writer; all calls serialise on one mutex and one connection, every
/// statement is prepared, and each call that changes more than one row is one transaction.
/// Thread-safety: every member may be called from any thread.

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/base/status.hpp"
#include "server/jobs/job_record.hpp"
#include "server/store/sqlite.hpp"

namespace rhizo::server {

struct JobFilter {
    JobKind kind = JobKind::kUnspecified;     ///< unspecified = any
    JobState state = JobState::kUnspecified;  ///< unspecified = any
    /// Empty key = any; else jobs labelled so by the submission that created them or by any
    /// submission whose graph they are part of (table submission_labels).
    std::string labelKey, labelValue;
    std::string owner;                               ///< empty = any
    double createdAfter = 0.0, createdBefore = 0.0;  ///< [s] Unix time, 0 = open
    JobId parentId = 0;  ///< 0 = any; else jobs with this parent, and a sweep's inputs
    JobId afterId = 0;   ///< paging: ids greater than this
    int limit = 100;
};

/// What a reusable job must match besides its spec hash: a 64-bit hash can collide, so its
/// kind, model version, normalised spec (JSON, byte for byte) and its inputs' hashes are
/// compared as well before a job is reused.
struct ReuseKey {
    std::string specHash;
    JobKind kind = JobKind::kUnspecified;
    std::string specJson;
    std::string modelVersion;
    /// In any order; nullopt = not compared (a sweep: its inputs are the children its spec
    /// expands to).
    std::optional<std::vector<std::string>> inputHashes;
};

/// One start of a job (table job_attempts): when, where, and how it ended — "finished"
/// (succeeded or failed), "cancelled", "shutdown" (re-queued by a clean stop), "killed" (the
/// server died; closed when the next one starts), "storage" (a write failed, the disk being
/// full: re-queued), "unknown" (carried over from schema 3); "" while it runs.
struct Attempt {
    int attempt = 0;                        ///< 1-based
    double startedAt = 0.0, endedAt = 0.0;  ///< [s] Unix time, 0 = still running
    std::string endReason;
    std::string host;
    std::int64_t pid = 0;
};

class JobStore {
  public:
    /// Opens (creating, migrating) the database; see migrations.hpp for what is refused.
    static Result<std::unique_ptr<JobStore>> open(const std::string& path);

    /// Inserts jobs (ids assigned in order, written back) with inputs and labels, atomically.
    /// An input or parent given as a negative number −k refers to the k-th job (1-based) of this
    /// batch (a parent must come earlier in the batch; an input may come anywhere).
    Status insertJobs(std::vector<JobRecord>& jobs);
    /// Records `labels` against `top` and every job upstream of it (its inputs, transitively:
    /// a sweep's children, a shear's control, reused jobs), as rows of submission `top`.
    Status recordSubmissionLabels(JobId top, const std::map<std::string, std::string>& labels);
    std::optional<JobRecord> get(JobId id);
    std::optional<JobId> findByIdempotencyKey(const std::string& key);
    /// The newest queued, running or succeeded job with the key's hash that matches the rest of
    /// the key (a job whose hash collides with the key's but whose spec differs is not it).
    std::optional<JobId> findReusable(const ReuseKey& key);
    std::vector<JobRecord> list(const JobFilter& filter);
    /// Jobs neither succeeded, failed nor cancelled, by id.
    std::vector<JobRecord> unfinished();
    std::vector<JobId> dependents(JobId id);

    /// Sets the state (and error), atomically; on RUNNING counts an attempt, opens its
    /// job_attempts row and stamps started_at if it is the first (an attempt whose end could not
    /// be recorded, the disk being full, is closed first as "storage"); leaving RUNNING closes
    /// the attempt with `endReason` (empty: by the new state, see Attempt); a final state stamps
    /// finished_at. `now` [s] Unix time.
    Status transition(JobId id, JobState state, const std::string& error, double now,
                      std::string_view endReason = {});
    /// The job's results and its final transition in one transaction.
    Status finish(JobId id, const JobOutput& output, JobState state, const std::string& error,
                  double now);
    /// Closes every open attempt as "killed" (at start-up, under the database lock: no other
    /// server runs them). `now` [s] Unix time.
    Status closeAttemptsOfDeadServer(double now);
    std::vector<Attempt> attempts(JobId id);
    /// Records a checkpoint (files already written and synced), atomically.
    Status addArtefacts(const std::vector<Artefact>& artefacts, double now);
    /// Latest artefact of `role` for a job.
    std::optional<Artefact> latestArtefact(JobId id, const std::string& role);

    std::vector<Metric> metrics(JobId id);
    std::string failureMode(JobId id);
    std::vector<SeriesData> series(JobId id, const std::string& name);
    std::vector<TrajectoryData> trajectories(JobId id);
    const std::string& path() const noexcept { return path_; }

  private:
    JobStore(std::unique_ptr<Db> db, std::string path, std::string host, std::int64_t pid)
        : db_(std::move(db)), path_(std::move(path)), host_(std::move(host)), pid_(pid) {}
    Status insertOne(JobRecord& job, const std::vector<JobId>& batchIds);
    Status insertInputs(JobRecord& job, const std::vector<JobId>& batchIds);
    Status writeOutput(JobId id, const JobOutput& output);
    Status writeSeries(JobId id, const SeriesData& s);
    Status writeWarnings(JobId id, const std::vector<JobWarning>& warnings);
    std::vector<JobWarning> readWarnings(JobId id);  ///< with the mutex held
    Status writeTrajectory(JobId id, const TrajectoryData& t);
    Status insertArtefact(const Artefact& a, double now);
    Status setState(JobId id, JobState state, const std::string& error, double now,
                    std::string_view endReason = {});
    Status openAttempt(JobId id, double now);
    Status closeAttempt(JobId id, std::string_view reason, double now);
    JobRecord readJob(const Statement& row);
    void readInputsAndLabels(JobRecord& job);  ///< and its warnings

    std::mutex mutex_;
    std::unique_ptr<Db> db_;
    std::string path_;
    std::string host_;  ///< this server's host name, recorded with each attempt
    std::int64_t pid_ = 0;
};

}  // namespace rhizo::server
