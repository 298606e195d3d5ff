#pragma once
/// The job graph: which jobs wait for which, which are ready, and every state transition.
///
/// A job becomes ready when all its inputs have succeeded; a failed input fails its unfinished
/// dependents (transitively) with a reason naming it; cancelling a job cancels its unfinished
/// dependents and, for a sweep, its children. Every transition is written to the store first
/// and published on the bus second, under one lock, so watchers see transitions in store order.
/// Thread-safety: all members may be called from any thread; `take` blocks.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/base/status.hpp"
#include "server/jobs/job_record.hpp"
#include "server/jobs/progress_bus.hpp"
#include "server/store/job_store.hpp"

namespace rhizo::server {

/// Why a running job should stop: none, cancelled by a user (or a cancelled input), or the
/// server is shutting down (the job is re-queued and resumes from its checkpoint).
enum class StopReason : int { kNone = 0, kCancel = 1, kShutdown = 2 };

struct RunTicket {
    JobRecord job;                           ///< state RUNNING, already stored and published
    std::shared_ptr<std::atomic<int>> stop;  ///< a StopReason
};

/// kNoSpace: the run failed because the server's storage refused a write (a full disk, a
/// file-size limit): the job goes back to the queue, ready to resume from its latest checkpoint.
enum class Outcome { kSucceeded, kFailed, kCancelled, kInterrupted, kNoSpace };

class Scheduler {
  public:
    Scheduler(JobStore& store, ProgressBus& bus, double (*clock)() = nullptr);

    /// Loads unfinished jobs after a restart: attempts left open by a dead server are closed as
    /// "killed", RUNNING jobs go back to QUEUED.
    Status recover();
    /// Stores a batch (see JobStore::insertJobs for batch-relative inputs) and schedules it.
    Status submit(std::vector<JobRecord>& batch);
    /// Blocks until a job is ready (→ RUNNING) or `stop()` was called (→ nullopt).
    std::optional<RunTicket> take();
    /// Records a run's end (with its results when it succeeded) and updates the graph. An
    /// interrupted run (shutdown) goes back to QUEUED; a kNoSpace one too, its attempt ended
    /// "storage", its error saying why, and ready again at once (the executor paced it). When the
    /// results cannot be stored for want of space (kResourceExhausted) the job stays RUNNING and
    /// the status says so: the caller retries with kNoSpace.
    Status finish(JobId id, Outcome outcome, const JobOutput& output, const std::string& error);
    /// Cancels a job (queued: at once; running: its stop flag is raised) and its unfinished
    /// dependents. Unknown id → kNotFound. Returns the job's record after the request.
    Result<JobRecord> cancel(JobId id, const std::string& reason = "cancelled by request");
    /// Subscribes to a job's events with its current state first; unknown id → kNotFound.
    Result<std::shared_ptr<Subscription>> watch(JobId id, std::function<void()> notify);
    /// Ends a subscription made by `watch` (the watcher went away).
    void unwatch(JobId id, const std::shared_ptr<Subscription>& sub) { bus_.unsubscribe(id, sub); }
    /// Wakes every `take` with nullopt and asks running jobs to stop for a shutdown.
    void stop();
    /// Jobs queued (waiting for inputs or a slot), for the queue limit.
    std::size_t queued() const;
    std::size_t running() const;

  private:
    struct Node {
        JobRecord job;
        std::set<JobId> waitingOn;
        std::shared_ptr<std::atomic<int>> stop;
    };
    void addNode(JobRecord job);
    /// Connects a node to its inputs: ready, waiting, or failed by a failed input.
    void link(JobId id);
    void transition(Node& node, JobState state, const std::string& error,
                    std::string_view endReason = {});
    void propagate(JobId id, JobState state, const std::string& reason);
    void cancelLocked(JobId id, const std::string& reason);
    void settle(JobId id);
    double now() const;

    JobStore& store_;
    ProgressBus& bus_;
    double (*clock_)();
    mutable std::mutex mutex_;
    std::condition_variable readyCv_;
    std::map<JobId, Node> nodes_;  ///< unfinished jobs
    std::map<JobId, std::vector<JobId>> dependents_;
    std::deque<JobId> ready_;
    bool stopping_ = false;
    Status lastError_;
};

}  // namespace rhizo::server
