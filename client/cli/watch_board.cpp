#include "client/cli/watch_board.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rhizo::cli {

bool WatchBoard::follow(const std::string& id) {
    std::lock_guard lock(mutex_);
    if (jobs_.count(id)) return false;
    order_.push_back(id);
    jobs_[id].id = id;
    return true;
}

WatchedJob WatchBoard::onEvent(const std::string& id, const v1::JobEvent& e,
                               Clock::time_point now) {
    std::lock_guard lock(mutex_);
    WatchedJob& j = jobs_[id];
    j.id = id;
    if (e.has_job()) {
        j.job = e.job();
        const auto s = e.job().state();
        j.final = s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED ||
                  s == v1::JOB_STATE_CANCELLED;
    } else if (e.has_warning()) {
        *j.job.add_warnings() = e.warning();
    } else if (e.has_progress()) {
        const double f = e.progress().fraction();
        if (j.hasProgress) {
            const double dt = std::chrono::duration<double>(now - j.lastSample).count();
            if (dt > 0.0 && f >= j.lastFraction) {
                const double instant = (f - j.lastFraction) / dt;
                const double alpha = dt / (kEtaSmoothingSeconds + dt);
                j.rate = j.rate > 0.0 ? j.rate + alpha * (instant - j.rate) : instant;
            }
        }
        j.progress = e.progress();
        j.hasProgress = true;
        j.lastFraction = f;
        j.lastSample = now;
    }
    return j;
}

void WatchBoard::markEnded(const std::string& id) {
    std::lock_guard lock(mutex_);
    jobs_[id].ended = true;
}

std::vector<WatchedJob> WatchBoard::jobs() const {
    std::lock_guard lock(mutex_);
    std::vector<WatchedJob> out;
    for (const auto& id : order_) out.push_back(jobs_.at(id));
    return out;
}

WatchedJob WatchBoard::job(const std::string& id) const {
    std::lock_guard lock(mutex_);
    auto it = jobs_.find(id);
    return it == jobs_.end() ? WatchedJob{} : it->second;
}

bool WatchBoard::followed(const std::string& id) const {
    std::lock_guard lock(mutex_);
    return jobs_.count(id) > 0;
}

void WatchBoard::setChildren(const ChildCounts& c) {
    std::lock_guard lock(mutex_);
    children_ = c;
}

ChildCounts WatchBoard::children() const {
    std::lock_guard lock(mutex_);
    return children_;
}

bool WatchBoard::takeProgressTurn(const std::string& id, double every, Clock::time_point now) {
    std::lock_guard lock(mutex_);
    WatchedJob& j = jobs_[id];
    if (j.lastPrinted != Clock::time_point{} &&
        std::chrono::duration<double>(now - j.lastPrinted).count() < every)
        return false;
    j.lastPrinted = now;
    return true;
}

int WatchBoard::warningsShown(const std::string& id, int now) {
    std::lock_guard lock(mutex_);
    WatchedJob& j = jobs_[id];
    const int before = j.warningsShown;
    j.warningsShown = std::max(before, now);
    return before;
}

double etaSeconds(const WatchedJob& j) {
    if (!j.hasProgress) return -1.0;
    const double left = std::max(0.0, 1.0 - j.progress.fraction());
    if (j.rate > 0.0) return left / j.rate;
    return j.progress.eta_s();
}

std::string durationText(double seconds) {
    if (seconds < 0.0 || !std::isfinite(seconds)) return "?";
    const long s = std::lround(seconds);
    char text[32];
    if (s >= 3600)
        std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
    else if (s >= 60)
        std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
    else
        std::snprintf(text, sizeof text, "%lds", s);
    return text;
}

}  // namespace rhizo::cli
