// Cancellation of a running job and of a graph, many concurrent clients, a stalled watcher.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

using namespace std::chrono_literals;

/// A growth that keeps running: the core's root stalls after five nodes in this soil, so it
/// would spend its whole step budget (minutes). Used only to be cancelled.
v1::JobSpec longGrowth() {
    v1::JobSpec spec = growthSpec(0.003, 0.012);
    spec.mutable_growth()->set_max_steps(40'000'000);
    return spec;
}

void waitRunning(const Client& c, const std::string& id) {
    for (int k = 0; k < 3000 && c.get(id).state() != v1::JOB_STATE_RUNNING; ++k) {
        std::this_thread::sleep_for(10ms);
    }
    ASSERT_EQ(c.get(id).state(), v1::JOB_STATE_RUNNING);
}

TEST(Operations, CancellingARunningGrowthAndAQueuedGraph) {
    ServerConfig config;
    config.slots = 1;
    TestServer server(config);
    Client c(server.port());
    const std::string running = c.submitOk(longGrowth());
    waitRunning(c, running);
    // With the only slot busy, a new specimen → growth graph waits in the queue.
    const std::string queuedGrowth = c.submitOk(
        growthSpec(0.003, 0.006, R"({"box_m": [0.02, 0.02], "porosity": 0.25, "seed": 9})"));
    const std::string queuedSpecimen = c.get(queuedGrowth).input_ids(0);
    EXPECT_EQ(c.get(queuedSpecimen).state(), v1::JOB_STATE_QUEUED);
    ASSERT_TRUE(c.cancel(queuedSpecimen).ok());
    EXPECT_EQ(c.get(queuedSpecimen).state(), v1::JOB_STATE_CANCELLED);
    const auto dependent = c.get(queuedGrowth);
    EXPECT_EQ(dependent.state(), v1::JOB_STATE_CANCELLED);
    EXPECT_NE(dependent.error().find(queuedSpecimen), std::string::npos) << dependent.error();
    // The running one stops at its next chunk (~0.1 s of simulation).
    ASSERT_TRUE(c.cancel(running).ok());
    EXPECT_EQ(c.waitFinal(running, 30.0), v1::JOB_STATE_CANCELLED);
    EXPECT_EQ(c.get(running).attempts(), 1);
    // The slot is free again: a cheap job runs to its end.
    const std::string after =
        c.submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "max_steps": 10})"));
    EXPECT_TRUE(isFinalState(c.waitFinal(after, 30.0)));
}

TEST(Operations, CancellingARunningSpecimenEndsItBetweenStepsAndFreesTheSlot) {
    ServerConfig config;
    config.slots = 1;
    TestServer server(config);
    Client c(server.port());
    // ≈ 2,500 disks: a preparation of tens of seconds, cancelled once it reports progress.
    const std::string id = c.submitOk(specimenSpec(R"({"box_m": [0.1, 0.1], "seed": 5})"));
    v1::WatchJobRequest req;
    req.set_id(id);
    auto ctx = c.context(120.0);
    auto reader = c.stub().WatchJob(ctx.get(), req);
    v1::JobEvent e;
    std::int64_t lastStep = 0;
    double lastFraction = 0.0;
    while (reader->Read(&e)) {
        if (e.has_job()) {
            ASSERT_FALSE(isFinalState(e.job().state())) << e.job().error();
            continue;
        }
        lastStep = e.progress().step();
        lastFraction = e.progress().fraction();
        if (lastStep >= 2000 && lastFraction > 0.0) break;
    }
    ASSERT_GE(lastStep, 2000) << "progress samples carry the preparation's step";
    EXPECT_GT(lastFraction, 0.0);
    EXPECT_LT(lastFraction, 1.0);
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(c.cancel(id).ok());
    v1::JobState final = v1::JOB_STATE_UNSPECIFIED;
    while (reader->Read(&e)) {
        if (e.has_job()) final = e.job().state();
    }
    EXPECT_TRUE(reader->Finish().ok());
    const double latency =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(final, v1::JOB_STATE_CANCELLED);
    const auto job = c.get(id);
    EXPECT_EQ(job.state(), v1::JOB_STATE_CANCELLED);
    EXPECT_NE(job.error().find("cancelled"), std::string::npos) << job.error();
    std::printf("specimen cancelled at step ~%lld, final state %.3f s after the request\n",
                static_cast<long long>(lastStep), latency);
    // The only slot is free again: the runner returned.
    const std::string after =
        c.submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "max_steps": 10})"));
    EXPECT_TRUE(isFinalState(c.waitFinal(after, 30.0)));
}

TEST(Operations, ManyClientsSubmittingAndWatchingSeeEveryJobEndExactlyOnce) {
    ServerConfig config;
    config.slots = 2;
    TestServer server(config);
    constexpr int kClients = 6, kJobsEach = 6;
    std::mutex mutex;
    std::vector<std::string> accepted;
    std::vector<std::thread> clients;
    std::atomic<int> notFinal{0};
    for (int t = 0; t < kClients; ++t) {
        clients.emplace_back([&, t] {
            Client c(server.port());
            for (int k = 0; k < kJobsEach; ++k) {
                // A step budget far too small: each job fails fast ("budget spent"), which is
                // a final state like any other. Seeds repeat across clients: those reuse.
                const int seed = (t * kJobsEach + k) % 20;
                const auto spec =
                    specimenSpec(R"({"box_m": [0.02, 0.02], "max_steps": 20, "seed": )" +
                                 std::to_string(seed + 100) + "}");
                v1::SubmitJobResponse resp;
                if (!c.submit(spec, &resp).ok()) continue;
                {
                    std::lock_guard lock(mutex);
                    accepted.push_back(resp.job().id());
                }
                if (!isFinalState(c.waitFinal(resp.job().id(), 60.0))) ++notFinal;
            }
        });
    }
    for (auto& t : clients) t.join();
    EXPECT_EQ(notFinal.load(), 0);
    EXPECT_EQ(accepted.size(), static_cast<std::size_t>(kClients * kJobsEach));
    Client c(server.port());
    v1::ListJobsRequest req;
    req.set_page_size(7);  // several pages
    const auto jobs = c.list(req);
    std::set<std::string> listed;
    for (const auto& j : jobs) {
        EXPECT_TRUE(listed.insert(j.id()).second) << j.id() << " listed twice";
        EXPECT_TRUE(isFinalState(j.state())) << j.id();
    }
    const std::set<std::string> distinct(accepted.begin(), accepted.end());
    EXPECT_EQ(listed, distinct);
    // Repeats of a spec still queued or running were reused (not failed ones): never more
    // jobs than submissions, never fewer than distinct specs.
    EXPECT_GE(distinct.size(), 20u);
    EXPECT_LE(distinct.size(), accepted.size());
}

TEST(Operations, AStalledWatcherDoesNotHoldTheSimulationBack) {
    TestServer server;
    Client c(server.port());
    const std::string id = c.submitOk(growthSpec());
    // A watcher that never reads: its stream is open while the job runs to its end.
    v1::WatchJobRequest req;
    req.set_id(id);
    auto stalledCtx = c.context(120.0);
    auto stalled = c.stub().WatchJob(stalledCtx.get(), req);
    EXPECT_EQ(c.waitFinal(id, 120.0), v1::JOB_STATE_SUCCEEDED);  // another watcher, reading
    EXPECT_EQ(c.get(id).state(), v1::JOB_STATE_SUCCEEDED);
    // The job ended while that watcher had read nothing; reading now, it still gets the end.
    v1::JobEvent e;
    std::vector<v1::JobEvent> late;
    while (stalled->Read(&e)) late.push_back(e);
    EXPECT_TRUE(stalled->Finish().ok());
    ASSERT_FALSE(late.empty());
    EXPECT_EQ(late.back().job().state(), v1::JOB_STATE_SUCCEEDED);
}

}  // namespace
}  // namespace rhizo::server::testing
