// The progress bus: current state first, the final state last, a slow watcher keeps only the
// latest sample while a fast one sees them all, publishers never wait for watchers.
#include "server/jobs/progress_bus.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace rhizo::server {
namespace {

JobRecord state(JobId id, JobState s) {
    JobRecord j;
    j.id = id;
    j.state = s;
    return j;
}

ProgressSample sample(std::int64_t step) {
    ProgressSample p;
    p.step = step;
    return p;
}

/// Drains every pending event, releasing each at once (a fast watcher).
std::vector<BusEvent> drain(Subscription& sub) {
    std::vector<BusEvent> events;
    while (auto e = sub.tryTake()) {
        events.push_back(*e);
        sub.release();
    }
    return events;
}

TEST(ProgressBus, CurrentStateFirstThenChangesAndFinalLast) {
    ProgressBus bus(std::chrono::milliseconds(0));
    auto sub = bus.subscribe(state(1, JobState::kQueued), [] {});
    bus.publishState(state(1, JobState::kRunning));
    ASSERT_TRUE(bus.publishProgress(1, sample(10)));
    auto events = drain(*sub);
    ASSERT_TRUE(bus.publishProgress(1, sample(11)));  // not taken before the final state: dropped
    bus.publishState(state(1, JobState::kSucceeded));
    bus.publishProgress(1, sample(12));  // after the end: not delivered
    for (auto& e : drain(*sub)) events.push_back(e);
    ASSERT_EQ(events.size(), 4u);
    EXPECT_EQ(events[0].job.state, JobState::kQueued);
    EXPECT_EQ(events[1].job.state, JobState::kRunning);
    EXPECT_FALSE(events[2].isState);
    EXPECT_EQ(events[2].progress.step, 10);
    EXPECT_EQ(events[3].job.state, JobState::kSucceeded);
    EXPECT_EQ(bus.watchers(1), 0u);
}

TEST(ProgressBus, SlowWatcherKeepsOnlyTheLatestSampleFastOneSeesAll) {
    ProgressBus bus(std::chrono::milliseconds(0));
    auto slow = bus.subscribe(state(1, JobState::kRunning), [] {});
    auto fast = bus.subscribe(state(1, JobState::kRunning), [] {});
    auto first = slow->tryTake();  // the slow one holds its first event and never releases it
    ASSERT_TRUE(first);
    int fastSamples = 0;
    for (int k = 1; k <= 100; ++k) {
        ASSERT_TRUE(bus.publishProgress(1, sample(k)));
        for (const auto& e : drain(*fast)) fastSamples += !e.isState;
    }
    EXPECT_EQ(fastSamples, 100);
    EXPECT_FALSE(slow->tryTake());  // still in flight
    slow->release();
    const auto rest = drain(*slow);
    ASSERT_EQ(rest.size(), 1u);
    EXPECT_EQ(rest[0].progress.step, 100);
}

TEST(ProgressBus, ProgressIsRateBoundedPerJob) {
    ProgressBus bus(std::chrono::milliseconds(10'000));
    EXPECT_TRUE(bus.publishProgress(1, sample(1)));
    EXPECT_FALSE(bus.publishProgress(1, sample(2)));
    EXPECT_TRUE(bus.publishProgress(2, sample(1)));
}

TEST(ProgressBus, NotifyComesWhenAnEventIsPendingAndNoneInFlight) {
    ProgressBus bus(std::chrono::milliseconds(0));
    std::atomic<int> notified{0};
    auto sub = bus.subscribe(state(3, JobState::kQueued), [&] { ++notified; });
    EXPECT_EQ(notified.load(), 1);
    auto e = sub->tryTake();
    ASSERT_TRUE(e);
    bus.publishState(state(3, JobState::kRunning));
    EXPECT_EQ(notified.load(), 1);  // in flight: no wake-up
    sub->release();
    EXPECT_EQ(notified.load(), 2);
}

TEST(ProgressBus, ManyPublishersAndWatchersConcurrently) {
    ProgressBus bus(std::chrono::milliseconds(0));
    constexpr int kJobs = 4, kWatchers = 8, kSamples = 2000;
    std::vector<std::shared_ptr<Subscription>> subs;
    for (int j = 1; j <= kJobs; ++j) {
        for (int w = 0; w < kWatchers; ++w) {
            subs.push_back(bus.subscribe(state(j, JobState::kRunning), [] {}));
        }
    }
    std::atomic<bool> done{false};
    std::vector<std::thread> readers;
    std::atomic<int> finals{0};
    for (int r = 0; r < 4; ++r) {
        readers.emplace_back([&, r] {
            while (finals.load() < kJobs * kWatchers) {
                for (std::size_t k = r; k < subs.size(); k += 4) {
                    if (auto e = subs[k]->tryTake()) {
                        if (e->isState && isFinal(e->job.state)) ++finals;
                        subs[k]->release();
                    }
                }
                if (done.load()) std::this_thread::yield();
            }
        });
    }
    std::vector<std::thread> writers;
    for (int j = 1; j <= kJobs; ++j) {
        writers.emplace_back([&, j] {
            for (int k = 0; k < kSamples; ++k) bus.publishProgress(j, sample(k));
            bus.publishState(state(j, JobState::kSucceeded));
        });
    }
    for (auto& t : writers) t.join();
    done = true;
    for (auto& t : readers) t.join();
    EXPECT_EQ(finals.load(), kJobs * kWatchers);
}

}  // namespace
}  // namespace rhizo::server
