#include "server/jobs/progress_bus.hpp"

#include <algorithm>

namespace rhizo::server {

std::optional<BusEvent> Subscription::tryTake() {
    std::lock_guard lock(mutex_);
    if (inFlight_) return std::nullopt;
    const bool progressFirst = latest_ && (stateSeqs_.empty() || latestSeq_ < stateSeqs_.front());
    if (progressFirst) {
        BusEvent e{false, {}, std::move(*latest_), false, {}};
        latest_.reset();
        inFlight_ = true;
        return e;
    }
    if (states_.empty()) return std::nullopt;
    BusEvent e = std::move(states_.front());
    states_.pop_front();
    stateSeqs_.pop_front();
    inFlight_ = true;
    return e;
}

void Subscription::release() {
    std::unique_lock lock(mutex_);
    inFlight_ = false;
    wakeIfIdle(lock);
}

bool Subscription::closed() const {
    std::lock_guard lock(mutex_);
    return closed_;
}

void Subscription::wakeIfIdle(std::unique_lock<std::mutex>& lock) {
    const bool pending = !states_.empty() || latest_.has_value();
    if (inFlight_ || !pending) return;
    lock.unlock();
    notify_();
}

void Subscription::pushState(const JobRecord& job) {
    std::unique_lock lock(mutex_);
    if (finalQueued_ || closed_) return;
    states_.push_back({true, job, {}, false, {}});
    stateSeqs_.push_back(++seq_);
    if (isFinal(job.state)) {
        finalQueued_ = true;
        latest_.reset();  // the final state is the last word
    }
    wakeIfIdle(lock);
}

void Subscription::pushProgress(const ProgressSample& sample) {
    std::unique_lock lock(mutex_);
    if (finalQueued_ || closed_) return;
    latest_ = sample;  // overwrites an unsent one: a slow watcher drops intermediate samples
    latestSeq_ = ++seq_;
    wakeIfIdle(lock);
}

void Subscription::pushWarning(const JobWarning& warning) {
    std::unique_lock lock(mutex_);
    if (finalQueued_ || closed_) return;
    states_.push_back({false, {}, {}, true, warning});
    stateSeqs_.push_back(++seq_);
    wakeIfIdle(lock);
}

void Subscription::close() {
    std::unique_lock lock(mutex_);
    closed_ = true;
    lock.unlock();
    notify_();
}

std::shared_ptr<Subscription> ProgressBus::subscribe(const JobRecord& current,
                                                     std::function<void()> notify) {
    auto sub = std::make_shared<Subscription>(std::move(notify));
    {
        std::lock_guard lock(mutex_);
        if (!isFinal(current.state)) topics_[current.id].subs.push_back(sub);
    }
    sub->pushState(current);
    return sub;
}

void ProgressBus::unsubscribe(JobId id, const std::shared_ptr<Subscription>& sub) {
    std::lock_guard lock(mutex_);
    auto it = topics_.find(id);
    if (it == topics_.end()) return;
    auto& subs = it->second.subs;
    subs.erase(std::remove(subs.begin(), subs.end(), sub), subs.end());
}

std::vector<std::shared_ptr<Subscription>> ProgressBus::subscribers(JobId id) const {
    auto it = topics_.find(id);
    return it == topics_.end() ? std::vector<std::shared_ptr<Subscription>>{} : it->second.subs;
}

void ProgressBus::publishState(const JobRecord& job) {
    std::vector<std::shared_ptr<Subscription>> subs;
    {
        std::lock_guard lock(mutex_);
        subs = subscribers(job.id);
        if (isFinal(job.state)) topics_.erase(job.id);
    }
    for (auto& s : subs) s->pushState(job);
}

bool ProgressBus::publishProgress(JobId id, const ProgressSample& sample) {
    std::vector<std::shared_ptr<Subscription>> subs;
    {
        std::lock_guard lock(mutex_);
        auto& topic = topics_[id];
        const auto now = Clock::now();
        if (now - topic.last < minInterval_) return false;
        topic.last = now;
        subs = topic.subs;
    }
    for (auto& s : subs) s->pushProgress(sample);
    return true;
}

void ProgressBus::publishWarning(JobId id, const JobWarning& warning) {
    std::vector<std::shared_ptr<Subscription>> subs;
    {
        std::lock_guard lock(mutex_);
        subs = subscribers(id);
    }
    for (auto& s : subs) s->pushWarning(warning);
}

void ProgressBus::closeAll() {
    std::map<JobId, Topic> topics;
    {
        std::lock_guard lock(mutex_);
        topics.swap(topics_);
    }
    for (auto& [id, topic] : topics) {
        for (auto& s : topic.subs) s->close();
    }
}

std::size_t ProgressBus::watchers(JobId id) const {
    std::lock_guard lock(mutex_);
    auto it = topics_.find(id);
    return it == topics_.end() ? 0 : it->second.subs.size();
}

}  // namespace rhizo::server
