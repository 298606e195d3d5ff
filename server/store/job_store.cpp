// Jobs, inputs and labels. Results and artefacts are in job_results.cpp.
#include "server/store/job_store.hpp"

#include <unistd.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "server/store/migrations.hpp"

namespace rhizo::server {

namespace {

// The columns readJob() reads, in order.
/// How a run that leaves RUNNING for `state` ended (a job re-queued from RUNNING was stopped
/// for a shutdown; one found RUNNING at a start was killed: closeAttemptsOfDeadServer).
std::string_view attemptEnd(JobState state) {
    switch (state) {
        case JobState::kSucceeded:
        case JobState::kFailed:
            return "finished";
        case JobState::kCancelled:
            return "cancelled";
        default:
            return "shutdown";
    }
}

std::string hostName() {
    char name[256] = {};
    return ::gethostname(name, sizeof name - 1) == 0 ? std::string(name) : std::string();
}

#define RHIZO_JOB_SELECT                                                                          \
    "SELECT id, kind, state, spec_json, spec_hash, labels_json, coalesce(idempotency_key, ''), "  \
    "coalesce(parent_id, 0), seed, model_version, threads, created_at, coalesce(started_at, 0), " \
    "coalesce(finished_at, 0), error, attempts, owner FROM jobs "

}  // namespace

Result<std::unique_ptr<JobStore>> JobStore::open(const std::string& path) {
    auto db = openSchema(path);
    if (!db) return db.status();
    return std::unique_ptr<JobStore>(
        new JobStore(std::move(*db), path, hostName(), static_cast<std::int64_t>(::getpid())));
}

Status JobStore::insertJobs(std::vector<JobRecord>& jobs) {
    std::lock_guard lock(mutex_);
    Transaction tx(*db_);
    RHIZO_RETURN_IF_ERROR(tx.begun());
    std::vector<JobId> batchIds;
    for (JobRecord& job : jobs) {
        RHIZO_RETURN_IF_ERROR(insertOne(job, batchIds));
        batchIds.push_back(job.id);
    }
    // Inputs after all rows, so that a job may name a later one of its batch (a sweep its
    // children, which name the sweep as their parent).
    for (JobRecord& job : jobs) RHIZO_RETURN_IF_ERROR(insertInputs(job, batchIds));
    Status s = tx.commit();
    if (!s) {
        for (JobRecord& job : jobs) job.id = 0;
    }
    return s;
}

Status JobStore::insertInputs(JobRecord& job, const std::vector<JobId>& batchIds) {
    for (JobId& input : job.inputs) {
        if (input < 0) input = batchIds.at(static_cast<std::size_t>(-input - 1));
        auto dep =
            db_->prepare("INSERT OR IGNORE INTO job_inputs (job_id, input_id) VALUES (?, ?)");
        if (!dep) return dep.status();
        RHIZO_RETURN_IF_ERROR(dep->bind(1, job.id).bind(2, input).run());
    }
    return Status::ok();
}

Status JobStore::insertOne(JobRecord& job, const std::vector<JobId>& batchIds) {
    if (job.parentId < 0) job.parentId = batchIds.at(static_cast<std::size_t>(-job.parentId - 1));
    auto ins = db_->prepare(
        "INSERT INTO jobs (kind, state, spec_json, spec_hash, labels_json, idempotency_key, "
        "parent_id, seed, model_version, threads, created_at, error, owner) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    if (!ins) return ins.status();
    ins->bind(1, std::string_view(kindName(job.kind)))
        .bind(2, std::string_view(stateName(job.state)))
        .bind(3, job.specJson)
        .bind(4, job.specHash)
        .bind(5, nlohmann::json(job.labels).dump());
    if (job.idempotencyKey.empty())
        ins->bindNull(6);
    else
        ins->bind(6, job.idempotencyKey);
    if (job.parentId == 0)
        ins->bindNull(7);
    else
        ins->bind(7, job.parentId);
    ins->bind(8, static_cast<std::int64_t>(job.seed))
        .bind(9, job.modelVersion)
        .bind(10, static_cast<std::int64_t>(job.threads))
        .bind(11, job.createdAt)
        .bind(12, job.error)
        .bind(13, job.owner);
    RHIZO_RETURN_IF_ERROR(ins->run());
    job.id = db_->lastInsertId();
    for (const auto& [key, value] : job.labels) {
        auto lab = db_->prepare("INSERT INTO job_labels (job_id, key, value) VALUES (?, ?, ?)");
        if (!lab) return lab.status();
        RHIZO_RETURN_IF_ERROR(lab->bind(1, job.id).bind(2, key).bind(3, value).run());
    }
    return Status::ok();
}

Status JobStore::recordSubmissionLabels(JobId top,
                                        const std::map<std::string, std::string>& labels) {
    if (labels.empty()) return Status::ok();
    std::lock_guard lock(mutex_);
    Transaction tx(*db_);
    RHIZO_RETURN_IF_ERROR(tx.begun());
    for (const auto& [key, value] : labels) {
        auto ins = db_->prepare(
            "WITH RECURSIVE graph(id) AS (SELECT ?1 UNION SELECT i.input_id FROM job_inputs i "
            "JOIN graph g ON i.job_id = g.id) "
            "INSERT OR IGNORE INTO submission_labels (job_id, key, value, submission) "
            "SELECT id, ?2, ?3, ?1 FROM graph");
        if (!ins) return ins.status();
        RHIZO_RETURN_IF_ERROR(ins->bind(1, top).bind(2, key).bind(3, value).run());
    }
    return tx.commit();
}

JobRecord JobStore::readJob(const Statement& row) {
    JobRecord job;
    job.id = row.columnInt(0);
    job.kind = kindFromName(row.columnText(1));
    job.state = stateFromName(row.columnText(2));
    job.specJson = row.columnText(3);
    job.specHash = row.columnText(4);
    const auto labels = nlohmann::json::parse(row.columnText(5), nullptr, false);
    if (labels.is_object()) job.labels = labels.get<std::map<std::string, std::string>>();
    job.idempotencyKey = row.columnText(6);
    job.parentId = row.columnInt(7);
    job.seed = static_cast<std::uint64_t>(row.columnInt(8));
    job.modelVersion = row.columnText(9);
    job.threads = static_cast<int>(row.columnInt(10));
    job.createdAt = row.columnDouble(11);
    job.startedAt = row.columnDouble(12);
    job.finishedAt = row.columnDouble(13);
    job.error = row.columnText(14);
    job.attempts = static_cast<int>(row.columnInt(15));
    job.owner = row.columnText(16);
    return job;
}

void JobStore::readInputsAndLabels(JobRecord& job) {
    auto q = db_->prepare("SELECT input_id FROM job_inputs WHERE job_id = ? ORDER BY input_id");
    if (!q) return;
    q->bind(1, job.id);
    while (q->step()) job.inputs.push_back(q->columnInt(0));
    job.warnings = readWarnings(job.id);
}

std::optional<JobRecord> JobStore::get(JobId id) {
    std::lock_guard lock(mutex_);
    auto q = db_->prepare(RHIZO_JOB_SELECT "WHERE id = ?");
    if (!q) return std::nullopt;
    q->bind(1, id);
    if (!q->step()) return std::nullopt;
    JobRecord job = readJob(*q);
    readInputsAndLabels(job);
    return job;
}

std::optional<JobId> JobStore::findByIdempotencyKey(const std::string& key) {
    std::lock_guard lock(mutex_);
    auto q = db_->prepare("SELECT id FROM jobs WHERE idempotency_key = ?");
    if (!q) return std::nullopt;
    q->bind(1, key);
    if (!q->step()) return std::nullopt;
    return q->columnInt(0);
}

std::optional<JobId> JobStore::findReusable(const ReuseKey& key) {
    std::lock_guard lock(mutex_);
    auto q = db_->prepare(RHIZO_JOB_SELECT
                          "WHERE spec_hash = ? AND state IN ('queued', 'running', 'succeeded') "
                          "ORDER BY id DESC");
    if (!q) return std::nullopt;
    q->bind(1, key.specHash);
    std::vector<std::string> wanted = key.inputHashes.value_or(std::vector<std::string>{});
    std::sort(wanted.begin(), wanted.end());
    while (q->step()) {
        const JobRecord job = readJob(*q);
        if (job.kind != key.kind || job.modelVersion != key.modelVersion ||
            job.specJson != key.specJson) {
            continue;  // a hash collision: another spec under the same 64-bit hash
        }
        if (!key.inputHashes) return job.id;
        auto in = db_->prepare(
            "SELECT j.spec_hash FROM job_inputs i JOIN jobs j ON j.id = i.input_id "
            "WHERE i.job_id = ?");
        if (!in) return std::nullopt;
        in->bind(1, job.id);
        std::vector<std::string> have;
        while (in->step()) have.push_back(in->columnText(0));
        std::sort(have.begin(), have.end());
        if (have == wanted) return job.id;
    }
    return std::nullopt;
}

std::vector<JobRecord> JobStore::list(const JobFilter& f) {
    std::lock_guard lock(mutex_);
    // One statement for every filter: an unset filter compares with itself.
    auto q = db_->prepare(
        RHIZO_JOB_SELECT
        "WHERE id > ?1 AND (?2 = '' OR kind = ?2) AND (?3 = '' OR state = ?3) "
        "AND (?4 = 0 OR parent_id = ?4 OR id IN (SELECT i.input_id FROM job_inputs i JOIN jobs s "
        "ON s.id = i.job_id WHERE i.job_id = ?4 AND s.kind = 'sweep')) AND (?5 = 0 OR created_at > "
        "?5) "
        "AND (?6 = 0 OR created_at < ?6) AND (?7 = '' OR EXISTS (SELECT 1 "
        "FROM job_labels l WHERE l.job_id = jobs.id AND l.key = ?7 AND l.value = ?8) "
        "OR EXISTS (SELECT 1 FROM submission_labels s WHERE s.job_id = jobs.id AND s.key = ?7 "
        "AND s.value = ?8)) AND (?10 = '' OR owner = ?10) ORDER BY id LIMIT ?9");
    std::vector<JobRecord> jobs;
    if (!q) return jobs;
    q->bind(1, f.afterId)
        .bind(2, std::string_view(f.kind == JobKind::kUnspecified ? "" : kindName(f.kind)))
        .bind(3, std::string_view(f.state == JobState::kUnspecified ? "" : stateName(f.state)))
        .bind(4, f.parentId)
        .bind(5, f.createdAfter)
        .bind(6, f.createdBefore)
        .bind(7, f.labelKey)
        .bind(8, f.labelValue)
        .bind(9, static_cast<std::int64_t>(f.limit))
        .bind(10, f.owner);
    while (q->step()) jobs.push_back(readJob(*q));
    for (JobRecord& job : jobs) readInputsAndLabels(job);
    return jobs;
}

std::vector<JobRecord> JobStore::unfinished() {
    std::lock_guard lock(mutex_);
    std::vector<JobRecord> jobs;
    auto q = db_->prepare(RHIZO_JOB_SELECT "WHERE state IN ('queued', 'running') ORDER BY id");
    if (!q) return jobs;
    while (q->step()) jobs.push_back(readJob(*q));
    for (JobRecord& job : jobs) readInputsAndLabels(job);
    return jobs;
}

std::vector<JobId> JobStore::dependents(JobId id) {
    std::lock_guard lock(mutex_);
    std::vector<JobId> ids;
    auto q = db_->prepare("SELECT job_id FROM job_inputs WHERE input_id = ? ORDER BY job_id");
    if (!q) return ids;
    q->bind(1, id);
    while (q->step()) ids.push_back(q->columnInt(0));
    return ids;
}

Status JobStore::setState(JobId id, JobState state, const std::string& error, double now,
                          std::string_view endReason) {
    // Entering RUNNING, an attempt still open is one whose end a full disk kept from the record.
    const std::string_view reason = state == JobState::kRunning ? std::string_view("storage")
                                    : endReason.empty()         ? attemptEnd(state)
                                                                : endReason;
    RHIZO_RETURN_IF_ERROR(closeAttempt(id, reason, now));
    auto u = db_->prepare(
        "UPDATE jobs SET state = ?2, error = ?3, "
        "started_at = CASE WHEN ?2 = 'running' THEN coalesce(started_at, ?4) ELSE started_at END, "
        "attempts = attempts + (?2 = 'running'), "
        "finished_at = CASE WHEN ?2 IN ('succeeded', 'failed', 'cancelled') THEN ?4 ELSE NULL END "
        "WHERE id = ?1");
    if (!u) return u.status();
    RHIZO_RETURN_IF_ERROR(u->bind(1, id)
                              .bind(2, std::string_view(stateName(state)))
                              .bind(3, error)
                              .bind(4, now)
                              .run());
    return state == JobState::kRunning ? openAttempt(id, now) : Status::ok();
}

Status JobStore::openAttempt(JobId id, double now) {
    auto a = db_->prepare(
        "INSERT INTO job_attempts (job_id, attempt, started_at, host, pid) "
        "SELECT id, attempts, ?2, ?3, ?4 FROM jobs WHERE id = ?1");
    if (!a) return a.status();
    return a->bind(1, id).bind(2, now).bind(3, host_).bind(4, pid_).run();
}

Status JobStore::closeAttempt(JobId id, std::string_view reason, double now) {
    auto a = db_->prepare(
        "UPDATE job_attempts SET ended_at = ?2, end_reason = ?3 "
        "WHERE job_id = ?1 AND ended_at IS NULL");
    if (!a) return a.status();
    return a->bind(1, id).bind(2, now).bind(3, reason).run();
}

Status JobStore::closeAttemptsOfDeadServer(double now) {
    std::lock_guard lock(mutex_);
    auto a = db_->prepare(
        "UPDATE job_attempts SET ended_at = ?1, end_reason = 'killed' WHERE ended_at IS NULL");
    if (!a) return a.status();
    return a->bind(1, now).run();
}

std::vector<Attempt> JobStore::attempts(JobId id) {
    std::lock_guard lock(mutex_);
    std::vector<Attempt> rows;
    auto q = db_->prepare(
        "SELECT attempt, started_at, coalesce(ended_at, 0), coalesce(end_reason, ''), host, pid "
        "FROM job_attempts WHERE job_id = ? ORDER BY attempt");
    if (!q) return rows;
    q->bind(1, id);
    while (q->step()) {
        rows.push_back({static_cast<int>(q->columnInt(0)), q->columnDouble(1), q->columnDouble(2),
                        q->columnText(3), q->columnText(4), q->columnInt(5)});
    }
    return rows;
}

Status JobStore::transition(JobId id, JobState state, const std::string& error, double now,
                            std::string_view endReason) {
    std::lock_guard lock(mutex_);
    Transaction tx(*db_);
    RHIZO_RETURN_IF_ERROR(tx.begun());
    RHIZO_RETURN_IF_ERROR(setState(id, state, error, now, endReason));
    return tx.commit();
}

}  // namespace rhizo::server
