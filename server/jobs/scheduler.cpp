#include "server/jobs/scheduler.hpp"

#include <chrono>

namespace rhizo::server {

namespace {
double systemClock() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}
}  // namespace

Scheduler::Scheduler(JobStore& store, ProgressBus& bus, double (*clock)())
    : store_(store), bus_(bus), clock_(clock ? clock : &systemClock) {}

double Scheduler::now() const { return clock_(); }

Status Scheduler::recover() {
    std::lock_guard lock(mutex_);
    // An attempt still open was running under a server that died (we hold the database lock).
    RHIZO_RETURN_IF_ERROR(store_.closeAttemptsOfDeadServer(now()));
    std::vector<JobId> ids;
    for (JobRecord& job : store_.unfinished()) {
        if (job.state == JobState::kRunning) {
            RHIZO_RETURN_IF_ERROR(store_.transition(job.id, JobState::kQueued, "", now()));
            job.state = JobState::kQueued;
        }
        ids.push_back(job.id);
        addNode(std::move(job));
    }
    for (JobId id : ids) link(id);
    return Status::ok();
}

Status Scheduler::submit(std::vector<JobRecord>& batch) {
    std::lock_guard lock(mutex_);
    for (JobRecord& job : batch) {
        job.state = JobState::kQueued;
        job.createdAt = now();
    }
    RHIZO_RETURN_IF_ERROR(store_.insertJobs(batch));
    for (const JobRecord& job : batch) addNode(job);
    for (const JobRecord& job : batch) link(job.id);
    return Status::ok();
}

void Scheduler::addNode(JobRecord job) {
    const JobId id = job.id;
    Node& node = nodes_[id];
    node.job = std::move(job);
    node.stop = std::make_shared<std::atomic<int>>(0);
}

void Scheduler::link(JobId id) {
    auto it = nodes_.find(id);
    if (it == nodes_.end() || isFinal(it->second.job.state)) return;
    Node& node = it->second;
    std::string failedInput;
    JobState failedState = JobState::kFailed;
    for (JobId input : node.job.inputs) {
        if (nodes_.count(input)) {
            node.waitingOn.insert(input);
            dependents_[input].push_back(id);
            continue;
        }
        const auto upstream = store_.get(input);
        if (!upstream || upstream->state != JobState::kSucceeded) {
            failedState = upstream && upstream->state == JobState::kCancelled ? JobState::kCancelled
                                                                              : JobState::kFailed;
            failedInput =
                formatJobId(input) + " " + (upstream ? stateName(upstream->state) : "is missing");
        }
    }
    if (!failedInput.empty()) {
        transition(node, failedState, "input " + failedInput);
        settle(id);
    } else if (node.waitingOn.empty() && node.job.state == JobState::kQueued) {
        ready_.push_back(id);
        readyCv_.notify_one();
    }
}

void Scheduler::transition(Node& node, JobState state, const std::string& error,
                           std::string_view endReason) {
    const double t = now();
    Status s = store_.transition(node.job.id, state, error, t, endReason);
    if (!s) lastError_ = s;  // the in-memory graph stays consistent; the store reports itself
    node.job.state = state;
    node.job.error = error;
    if (state == JobState::kRunning) {
        if (node.job.startedAt == 0.0) node.job.startedAt = t;  // the first start
        ++node.job.attempts;
    }
    node.job.finishedAt = isFinal(state) ? t : 0.0;
    bus_.publishState(node.job);
}

void Scheduler::settle(JobId id) {
    auto it = nodes_.find(id);
    if (it == nodes_.end() || !isFinal(it->second.job.state)) return;
    const JobState state = it->second.job.state;
    const std::string reason = it->second.job.error;
    nodes_.erase(it);
    auto deps = dependents_.find(id);
    if (deps == dependents_.end()) return;
    const std::vector<JobId> dependents = std::move(deps->second);
    dependents_.erase(deps);
    for (JobId dep : dependents) {
        auto d = nodes_.find(dep);
        if (d == nodes_.end() || isFinal(d->second.job.state)) continue;
        if (state == JobState::kSucceeded) {
            d->second.waitingOn.erase(id);
            if (d->second.waitingOn.empty() && d->second.job.state == JobState::kQueued) {
                ready_.push_back(dep);
                readyCv_.notify_one();
            }
        } else {
            propagate(dep, state,
                      "input " + formatJobId(id) + " " + stateName(state) +
                          (reason.empty() ? "" : ": " + reason));
        }
    }
}

void Scheduler::propagate(JobId id, JobState state, const std::string& reason) {
    auto it = nodes_.find(id);
    if (it == nodes_.end() || isFinal(it->second.job.state)) return;
    Node& node = it->second;
    if (node.job.state == JobState::kRunning) {
        node.stop->store(static_cast<int>(StopReason::kCancel));
        return;
    }
    transition(node, state == JobState::kSucceeded ? JobState::kFailed : state, reason);
    settle(id);
}

std::optional<RunTicket> Scheduler::take() {
    std::unique_lock lock(mutex_);
    while (true) {
        readyCv_.wait(lock, [&] { return stopping_ || !ready_.empty(); });
        if (stopping_) return std::nullopt;
        const JobId id = ready_.front();
        ready_.pop_front();
        auto it = nodes_.find(id);
        if (it == nodes_.end() || it->second.job.state != JobState::kQueued) continue;
        transition(it->second, JobState::kRunning, "");
        return RunTicket{it->second.job, it->second.stop};
    }
}

Status Scheduler::finish(JobId id, Outcome outcome, const JobOutput& output,
                         const std::string& error) {
    std::lock_guard lock(mutex_);
    auto it = nodes_.find(id);
    if (it == nodes_.end())
        return {StatusCode::kNotFound, "job " + formatJobId(id) + " not running"};
    Node& node = it->second;
    if (outcome == Outcome::kInterrupted) {
        transition(node, JobState::kQueued, "");
        return Status::ok();
    }
    if (outcome == Outcome::kNoSpace) {
        transition(node, JobState::kQueued, "waiting for storage: " + error, "storage");
        if (!stopping_) {
            ready_.push_back(id);
            readyCv_.notify_one();
        }
        return Status::ok();
    }
    const JobState state = outcome == Outcome::kSucceeded   ? JobState::kSucceeded
                           : outcome == Outcome::kCancelled ? JobState::kCancelled
                                                            : JobState::kFailed;
    const double t = now();
    Status s = store_.finish(id, output, state, error, t);
    if (s.code() == StatusCode::kResourceExhausted) return s;  // still RUNNING: see the header
    if (!s) {
        transition(node, JobState::kFailed, "storing the results failed: " + s.message());
    } else {
        // A job's warnings reach its watchers before its final state, which lists them again.
        for (const JobWarning& w : output.warnings) bus_.publishWarning(id, w);
        node.job.state = state;
        node.job.error = error;
        node.job.finishedAt = t;
        node.job.warnings = output.warnings;
        bus_.publishState(node.job);
    }
    settle(id);
    return s;
}

void Scheduler::cancelLocked(JobId id, const std::string& reason) {
    auto it = nodes_.find(id);
    if (it == nodes_.end() || isFinal(it->second.job.state)) return;
    std::vector<JobId> children;
    for (const auto& [childId, child] : nodes_) {
        if (child.job.parentId == id) children.push_back(childId);
    }
    if (it->second.job.state == JobState::kRunning) {
        it->second.stop->store(static_cast<int>(StopReason::kCancel));
    } else {
        transition(it->second, JobState::kCancelled, reason);
        settle(id);
    }
    for (JobId child : children) {
        cancelLocked(child, "sweep " + formatJobId(id) + " was cancelled");
    }
}

Result<JobRecord> Scheduler::cancel(JobId id, const std::string& reason) {
    std::lock_guard lock(mutex_);
    if (!nodes_.count(id)) {
        auto job = store_.get(id);
        if (!job) return Status(StatusCode::kNotFound, "no job " + formatJobId(id));
        return *job;
    }
    cancelLocked(id, reason);
    auto it = nodes_.find(id);
    if (it != nodes_.end()) return it->second.job;
    auto job = store_.get(id);
    if (!job) return Status(StatusCode::kNotFound, "no job " + formatJobId(id));
    return *job;
}

Result<std::shared_ptr<Subscription>> Scheduler::watch(JobId id, std::function<void()> notify) {
    std::lock_guard lock(mutex_);
    auto it = nodes_.find(id);
    if (it != nodes_.end()) return bus_.subscribe(it->second.job, std::move(notify));
    auto job = store_.get(id);
    if (!job) return Status(StatusCode::kNotFound, "no job " + formatJobId(id));
    return bus_.subscribe(*job, std::move(notify));
}

void Scheduler::stop() {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    for (auto& [id, node] : nodes_) {
        if (node.job.state == JobState::kRunning) {
            int expected = 0;
            node.stop->compare_exchange_strong(expected, static_cast<int>(StopReason::kShutdown));
        }
    }
    readyCv_.notify_all();
}

std::size_t Scheduler::queued() const {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    for (const auto& [id, node] : nodes_) n += node.job.state == JobState::kQueued;
    return n;
}

std::size_t Scheduler::running() const {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    for (const auto& [id, node] : nodes_) n += node.job.state == JobState::kRunning;
    return n;
}

}  // namespace rhizo::server
