#pragma once
/// Fan-out of job state changes, warnings and progress samples to any number of watchers.
///
/// A publisher never waits for a watcher: each subscription keeps its pending state changes
/// and warnings (few, never dropped) and only the *latest* progress sample, so a slow or stalled
/// watcher loses intermediate samples and nothing else. Progress is also rate-bounded per job at
/// the bus
/// (`minInterval`), so the cost per watcher is bounded whatever the simulation's step rate.
/// A consumer takes one event at a time (`tryTake`), and `release`s it when written; `notify`
/// is called (outside every lock) when an event becomes available and none is in flight.
/// Thread-safety: all members may be called from any thread.

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "server/jobs/job_record.hpp"

namespace rhizo::server {

struct ProgressSample {
    double fraction = 0.0;  ///< [0, 1]
    std::int64_t step = 0;
    double simulatedTime = 0.0;                          ///< [s]
    double eta = -1.0;                                   ///< wall time left [s], < 0 unknown
    std::vector<std::pair<std::string, double>> values;  ///< live values, units in the names
};

struct BusEvent {
    bool isState = true;
    JobRecord job;            ///< when isState
    ProgressSample progress;  ///< when neither isState nor isWarning
    bool isWarning = false;
    JobWarning warning;  ///< when isWarning
};

class Subscription {
  public:
    explicit Subscription(std::function<void()> notify) : notify_(std::move(notify)) {}
    /// The next event, unless one is in flight or none is pending. A final state is last.
    std::optional<BusEvent> tryTake();
    /// The event taken last has been handled; a pending one triggers `notify`.
    void release();
    /// No more events will be delivered (the final state was queued, or the bus stopped).
    bool closed() const;

  private:
    friend class ProgressBus;
    void pushState(const JobRecord& job);
    void pushProgress(const ProgressSample& sample);
    void pushWarning(const JobWarning& warning);
    void close();
    void wakeIfIdle(std::unique_lock<std::mutex>& lock);

    mutable std::mutex mutex_;
    std::function<void()> notify_;
    std::deque<BusEvent> states_;  ///< state changes and warnings, in order, never dropped
    std::optional<ProgressSample> latest_;
    std::uint64_t latestSeq_ = 0, seq_ = 0;
    std::deque<std::uint64_t> stateSeqs_;
    bool inFlight_ = false, closed_ = false, finalQueued_ = false;
};

class ProgressBus {
  public:
    explicit ProgressBus(std::chrono::milliseconds minInterval = std::chrono::milliseconds(100))
        : minInterval_(minInterval) {}

    /// Subscribes to job `current.id`; `current` is queued first (the state at subscription).
    std::shared_ptr<Subscription> subscribe(const JobRecord& current, std::function<void()> notify);
    void unsubscribe(JobId id, const std::shared_ptr<Subscription>& sub);
    /// Publishes a state change (after it was stored); a final state closes the job's streams.
    void publishState(const JobRecord& job);
    /// Publishes a sample unless the job's last one is younger than `minInterval`; returns
    /// whether it was published.
    bool publishProgress(JobId id, const ProgressSample& sample);
    /// Publishes a warning raised by a running job (never dropped, before its final state).
    void publishWarning(JobId id, const JobWarning& warning);
    /// Closes every stream (server shutdown).
    void closeAll();
    std::size_t watchers(JobId id) const;

  private:
    using Clock = std::chrono::steady_clock;
    struct Topic {
        std::vector<std::shared_ptr<Subscription>> subs;
        Clock::time_point last{};
    };
    std::vector<std::shared_ptr<Subscription>> subscribers(JobId id) const;

    std::chrono::milliseconds minInterval_;
    mutable std::mutex mutex_;
    std::map<JobId, Topic> topics_;
};

}  // namespace rhizo::server
