// The job graph and the executor with fake runners (no core, no gRPC): dependency order,
// failure and cancellation propagation, recovery after a restart, bounded slots, cooperative
// cancellation and re-queueing at shutdown.
#include "server/jobs/scheduler.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "server/jobs/executor.hpp"
#include "tests/service/jobs/temp_dir.hpp"

namespace rhizo::server {
namespace {

using namespace std::chrono_literals;
using testing::TempDir;

JobRecord job(JobKind kind, std::vector<JobId> inputs = {}) {
    JobRecord j;
    j.kind = kind;
    j.specJson = "{}";
    j.specHash = "h";
    j.modelVersion = "test";
    j.inputs = std::move(inputs);
    return j;
}

/// A runner that records the order jobs start in, the peak concurrency, and fails jobs whose
/// label says so; it loops in 1 ms chunks until `steps` chunks are done or a stop is requested.
class FakeRunner final : public JobRunner {
  public:
    explicit FakeRunner(int steps) : steps_(steps) {}
    RunResult run(RunContext& ctx) override {
        const int now = ++running_;
        int peak = peak_.load();
        while (now > peak && !peak_.compare_exchange_weak(peak, now)) {
        }
        {
            std::lock_guard lock(mutex_);
            started_.push_back(ctx.job.id);
        }
        RunResult r{Outcome::kSucceeded, {}, ""};
        for (int k = 0; k < steps_; ++k) {
            if (ctx.stopRequested() == StopReason::kCancel)
                r = {Outcome::kCancelled, {}, "cancelled"};
            if (ctx.stopRequested() == StopReason::kShutdown) r = {Outcome::kInterrupted, {}, ""};
            if (r.outcome != Outcome::kSucceeded) break;
            ctx.progress({double(k) / steps_, k, 0.0, -1.0, {}});
            std::this_thread::sleep_for(1ms);
        }
        if (r.outcome == Outcome::kSucceeded && ctx.job.labels.count("fail")) {
            r = {Outcome::kFailed, {}, "told to fail"};
        }
        if (r.outcome == Outcome::kSucceeded) r.output.metrics = {{"id", double(ctx.job.id), "1"}};
        --running_;
        return r;
    }
    std::vector<JobId> started() {
        std::lock_guard lock(mutex_);
        return started_;
    }
    int peak() const { return peak_.load(); }

  private:
    int steps_;
    std::atomic<int> running_{0}, peak_{0};
    std::mutex mutex_;
    std::vector<JobId> started_;
};

struct Rig {
    explicit Rig(int slots, int steps = 20) {
        store = JobStore::open(dir.file("jobs.db")).value();
        scheduler = std::make_unique<Scheduler>(*store, bus);
        files = std::make_unique<ArtefactFiles>(dir.file("art"));
        executor = std::make_unique<Executor>(*scheduler, bus, *store, *files,
                                              ExecutorConfig{slots, 1, 0, 30.0});
        auto r = std::make_unique<FakeRunner>(steps);
        runner = r.get();
        executor->addRunner(JobKind::kSpecimen, std::move(r));
        executor->addRunner(JobKind::kGrowth, std::make_unique<FakeRunner>(steps));
    }
    JobState waitFinal(JobId id) {
        for (int k = 0; k < 5000; ++k) {  // bounded: 10 s
            auto j = store->get(id);
            if (j && isFinal(j->state)) return j->state;
            std::this_thread::sleep_for(2ms);
        }
        return JobState::kUnspecified;
    }
    TempDir dir;
    ProgressBus bus{0ms};
    std::unique_ptr<JobStore> store;
    std::unique_ptr<Scheduler> scheduler;
    std::unique_ptr<ArtefactFiles> files;
    std::unique_ptr<Executor> executor;
    FakeRunner* runner = nullptr;
};

TEST(Scheduler, DependentsRunAfterTheirInputsSucceed) {
    Rig rig(2);
    std::vector<JobRecord> batch = {job(JobKind::kSpecimen), job(JobKind::kSpecimen, {-1}),
                                    job(JobKind::kSpecimen, {-1, -2})};
    ASSERT_TRUE(rig.scheduler->submit(batch));
    rig.executor->start();
    EXPECT_EQ(rig.waitFinal(batch[2].id), JobState::kSucceeded);
    const auto order = rig.runner->started();
    ASSERT_EQ(order.size(), 3u);
    EXPECT_EQ(order, (std::vector<JobId>{batch[0].id, batch[1].id, batch[2].id}));
    auto last = rig.store->get(batch[2].id);
    EXPECT_GE(last->startedAt, rig.store->get(batch[1].id)->finishedAt);
    EXPECT_EQ(rig.store->metrics(batch[2].id).size(), 1u);
}

TEST(Scheduler, AFailedInputFailsItsDependentsNamingIt) {
    Rig rig(1);
    std::vector<JobRecord> batch = {job(JobKind::kSpecimen), job(JobKind::kSpecimen, {-1}),
                                    job(JobKind::kSpecimen, {-2}), job(JobKind::kSpecimen)};
    batch[0].labels = {{"fail", "1"}};
    ASSERT_TRUE(rig.scheduler->submit(batch));
    rig.executor->start();
    EXPECT_EQ(rig.waitFinal(batch[2].id), JobState::kFailed);
    EXPECT_EQ(rig.waitFinal(batch[3].id), JobState::kSucceeded);  // unrelated job unaffected
    const auto mid = rig.store->get(batch[1].id);
    EXPECT_EQ(mid->state, JobState::kFailed);
    EXPECT_NE(mid->error.find(formatJobId(batch[0].id) + " failed"), std::string::npos)
        << mid->error;
    EXPECT_NE(rig.store->get(batch[2].id)->error.find(formatJobId(batch[1].id)), std::string::npos);
    EXPECT_EQ(rig.runner->started().size(), 2u);  // the dependents never ran
}

TEST(Scheduler, CancellingARunningJobStopsItAndCancelsItsDependents) {
    Rig rig(1, 100000);  // would run ~100 s
    std::vector<JobRecord> batch = {job(JobKind::kSpecimen), job(JobKind::kGrowth, {-1})};
    ASSERT_TRUE(rig.scheduler->submit(batch));
    rig.executor->start();
    for (int k = 0; k < 1000 && rig.store->get(batch[0].id)->state != JobState::kRunning; ++k) {
        std::this_thread::sleep_for(2ms);
    }
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(rig.scheduler->cancel(batch[0].id));
    EXPECT_EQ(rig.waitFinal(batch[0].id), JobState::kCancelled);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 10s);  // bound of the wait, not a timing
    EXPECT_EQ(rig.waitFinal(batch[1].id), JobState::kCancelled);
    EXPECT_NE(rig.store->get(batch[1].id)->error.find(formatJobId(batch[0].id)), std::string::npos);
}

TEST(Scheduler, CancellingAQueuedParentCancelsItsChildren) {
    Rig rig(1);
    std::vector<JobRecord> batch = {job(JobKind::kSweep), job(JobKind::kSpecimen),
                                    job(JobKind::kSpecimen)};
    batch[1].parentId = -1;
    batch[2].parentId = -1;
    batch[0].inputs = {};
    ASSERT_TRUE(rig.scheduler->submit(batch));  // executor not started: all stay queued
    ASSERT_TRUE(rig.scheduler->cancel(batch[0].id));
    for (const auto& j : batch) EXPECT_EQ(rig.store->get(j.id)->state, JobState::kCancelled);
    EXPECT_EQ(rig.scheduler->cancel(12345).status().code(), StatusCode::kNotFound);
}

TEST(Scheduler, SlotsBoundTheNumberOfRunningJobs) {
    Rig rig(2, 5);
    std::vector<JobRecord> batch(12, job(JobKind::kSpecimen));
    ASSERT_TRUE(rig.scheduler->submit(batch));
    rig.executor->start();
    for (const auto& j : batch) EXPECT_EQ(rig.waitFinal(j.id), JobState::kSucceeded);
    EXPECT_LE(rig.runner->peak(), 2);
    EXPECT_GE(rig.runner->peak(), 1);
    EXPECT_EQ(rig.runner->started().size(), 12u);
}

TEST(Scheduler, ShutdownRequeuesRunningJobsAndRecoveryRunsThem) {
    TempDir keep;
    const std::string db = keep.file("j.db");
    JobId id = 0, dependent = 0;
    {
        auto store = JobStore::open(db).value();
        ProgressBus bus(0ms);
        Scheduler scheduler(*store, bus);
        ArtefactFiles files(keep.file("art"));
        Executor exec(scheduler, bus, *store, files, {1, 1, 0, 30.0});
        exec.addRunner(JobKind::kSpecimen, std::make_unique<FakeRunner>(100000));
        std::vector<JobRecord> batch = {job(JobKind::kSpecimen), job(JobKind::kSpecimen, {-1})};
        ASSERT_TRUE(scheduler.submit(batch));
        id = batch[0].id;
        dependent = batch[1].id;
        exec.start();
        for (int k = 0; k < 1000 && store->get(id)->state != JobState::kRunning; ++k) {
            std::this_thread::sleep_for(2ms);
        }
        exec.stop();
        EXPECT_EQ(store->get(id)->state, JobState::kQueued);
        EXPECT_EQ(store->get(id)->attempts, 1);
    }
    auto store = JobStore::open(db).value();
    ProgressBus bus(0ms);
    Scheduler scheduler(*store, bus);
    ASSERT_TRUE(scheduler.recover());
    EXPECT_EQ(scheduler.queued(), 2u);
    ArtefactFiles files(keep.file("art"));
    Executor exec(scheduler, bus, *store, files, {1, 1, 0, 30.0});
    exec.addRunner(JobKind::kSpecimen, std::make_unique<FakeRunner>(3));
    exec.start();
    for (int k = 0; k < 5000 && !isFinal(store->get(dependent)->state); ++k) {
        std::this_thread::sleep_for(2ms);
    }
    EXPECT_EQ(store->get(id)->state, JobState::kSucceeded);
    EXPECT_EQ(store->get(id)->attempts, 2);
    EXPECT_EQ(store->get(dependent)->state, JobState::kSucceeded);
}

TEST(Scheduler, AKindWithoutARunnerFailsSayingSo) {
    Rig rig(1);
    std::vector<JobRecord> batch = {job(JobKind::kPullout)};
    ASSERT_TRUE(rig.scheduler->submit(batch));
    rig.executor->start();
    EXPECT_EQ(rig.waitFinal(batch[0].id), JobState::kFailed);
    EXPECT_NE(rig.store->get(batch[0].id)->error.find("not available"), std::string::npos);
}

TEST(Scheduler, WatchersSeeEveryTransitionInOrder) {
    Rig rig(1, 3);
    std::vector<JobRecord> batch = {job(JobKind::kSpecimen)};
    ASSERT_TRUE(rig.scheduler->submit(batch));
    auto sub = rig.scheduler->watch(batch[0].id, [] {});
    ASSERT_TRUE(sub);
    rig.executor->start();
    EXPECT_EQ(rig.waitFinal(batch[0].id), JobState::kSucceeded);
    // The store is written before the bus is told: wait (bounded) for the final event.
    std::vector<JobState> states;
    for (int k = 0; k < 5000 && (states.empty() || !isFinal(states.back())); ++k) {
        if (auto e = (*sub)->tryTake()) {
            if (e->isState) states.push_back(e->job.state);
            (*sub)->release();
        } else {
            std::this_thread::sleep_for(1ms);
        }
    }
    EXPECT_EQ(states,
              (std::vector<JobState>{JobState::kQueued, JobState::kRunning, JobState::kSucceeded}));
    EXPECT_EQ(rig.scheduler->watch(999, [] {}).status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace rhizo::server
