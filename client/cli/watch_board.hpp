#pragma once
/// What `rhizo watch` knows of the jobs it follows (the watched job, its running inputs, a
/// sweep's children), fed by one stream per job and read by the drawing loop. The ETA is the
/// client's: the remaining fraction over an exponentially smoothed rate of progress (time
/// constant kEtaSmoothingSeconds), so one slow or fast slice does not make it jump.
/// Thread-safety: every member takes the board's mutex.

#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "rhizo/v1/service.pb.h"

namespace rhizo::cli {

inline constexpr double kEtaSmoothingSeconds = 10.0;  ///< time constant of the rate's average [s]

/// One followed job.
struct WatchedJob {
    std::string id;
    v1::Job job;            ///< the last state seen
    v1::Progress progress;  ///< the last sample
    bool hasProgress = false;
    double rate = 0.0;  ///< smoothed progress rate [1/s]; 0 = not known yet
    double lastFraction = 0.0;
    std::chrono::steady_clock::time_point lastSample{};
    std::chrono::steady_clock::time_point lastPrinted{};  ///< of a progress line (piped modes)
    int warningsShown = 0;
    bool final = false;
    bool ended = false;  ///< its stream ended (final, failed or stopped)
};

/// A sweep's children by state.
struct ChildCounts {
    int total = 0, succeeded = 0, running = 0, queued = 0, failed = 0, cancelled = 0;
    double runningFraction = 0.0;  ///< sum of the running children's fractions
    bool operator==(const ChildCounts&) const = default;
};

class WatchBoard {
  public:
    using Clock = std::chrono::steady_clock;

    /// Adds a job to follow (first = the watched job); false when it is already followed.
    bool follow(const std::string& id);
    /// A stream's event; returns the job as it now is.
    WatchedJob onEvent(const std::string& id, const v1::JobEvent& e, Clock::time_point now);
    void markEnded(const std::string& id);
    std::vector<WatchedJob> jobs() const;
    WatchedJob job(const std::string& id) const;
    bool followed(const std::string& id) const;
    void setChildren(const ChildCounts& c);
    ChildCounts children() const;
    /// Whether a progress line of `id` may be printed now (at most one per `every` seconds).
    bool takeProgressTurn(const std::string& id, double every, Clock::time_point now);
    /// Counts the warnings of `id` shown so far and returns how many were before.
    int warningsShown(const std::string& id, int now);

  private:
    mutable std::mutex mutex_;
    std::vector<std::string> order_;
    std::map<std::string, WatchedJob> jobs_;
    ChildCounts children_;
};

/// The smoothed ETA [s] of a job, < 0 when unknown (no rate yet and no server estimate).
double etaSeconds(const WatchedJob& j);

/// "1h02m", "3m05s", "42s"; "?" for < 0.
std::string durationText(double seconds);

}  // namespace rhizo::cli
