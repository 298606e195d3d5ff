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

/// A watcher that never reads until told to, on its own connection with a small receive window
/// (no BDP growth), so that its stream backs up after a few samples and stays backed up.
class StalledWatcher {
  public:
    StalledWatcher(int port, const std::string& id) {
        grpc::ChannelArguments args;
        args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
        args.SetInt(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, 1024);
        args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
        channel_ = grpc::CreateCustomChannel("127.0.0.1:" + std::to_string(port),
                                             grpc::InsecureChannelCredentials(), args);
        stub_ = v1::Simulations::NewStub(channel_);
        ctx_.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
        v1::WatchJobRequest req;
        req.set_id(id);
        reader_ = stub_->WatchJob(&ctx_, req);
    }
    /// Reads the whole stream now.
    std::vector<v1::JobEvent> readAll() {
        std::vector<v1::JobEvent> events;
        v1::JobEvent e;
        while (reader_->Read(&e)) events.push_back(e);
        status_ = reader_->Finish();
        return events;
    }
    const grpc::Status& status() const { return status_; }

  private:
    std::shared_ptr<grpc::Channel> channel_;
    std::unique_ptr<v1::Simulations::Stub> stub_;
    grpc::ClientContext ctx_;
    std::unique_ptr<grpc::ClientReader<v1::JobEvent>> reader_;
    grpc::Status status_;
};

std::size_t progressCount(const std::vector<v1::JobEvent>& events) {
    std::size_t n = 0;
    for (const auto& e : events) n += e.has_progress() ? 1 : 0;
    return n;
}

TEST(Operations, StalledWatchersNeitherHoldBackNorChangeTheSimulation) {
    // A specimen publishes a sample every 50 steps; with no rate bound at the bus, hundreds of
    // samples, far more than a stalled stream's window holds.
    ServerConfig config;
    config.progressIntervalMs = 0;
    const auto spec = specimenSpec(kSoilSpecimen);
    // Without a stalled watcher (one watcher that reads).
    std::map<std::string, double> alone;
    std::size_t published = 0;
    {
        TestServer server(config);
        Client c(server.port());
        const std::string id = c.submitOk(spec);
        const auto events = c.watch(id);
        ASSERT_FALSE(events.empty());
        EXPECT_EQ(events.back().job().state(), v1::JOB_STATE_SUCCEEDED);
        published = progressCount(events);
        alone = metricsOf(c, id);
    }
    // With three watchers that read nothing until the job has ended.
    TestServer server(config);
    Client c(server.port());
    const std::string id = c.submitOk(spec);
    std::vector<std::unique_ptr<StalledWatcher>> stalled;
    for (int k = 0; k < 3; ++k)
        stalled.push_back(std::make_unique<StalledWatcher>(server.port(), id));
    const auto events = c.watch(id);  // a reading watcher beside them
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.back().job().state(), v1::JOB_STATE_SUCCEEDED) << events.back().job().error();
    std::int64_t lastStep = -1;
    for (const auto& e : events) {
        if (!e.has_progress()) continue;
        EXPECT_GE(e.progress().step(), lastStep) << "the job's own steps go on";
        lastStep = e.progress().step();
    }
    EXPECT_EQ(c.get(id).state(), v1::JOB_STATE_SUCCEEDED);  // ended while they read nothing
    // The same simulation, step for step: the job's own reported steps and state.
    const auto watched = metricsOf(c, id);
    for (const char* name : {"steps", "simulated_time_s", "porosity", "mean_stress_pa"}) {
        EXPECT_EQ(watched.at(name), alone.at(name)) << name;
    }
    EXPECT_EQ(static_cast<double>(lastStep), watched.at("steps"));
    // Reading now, each stalled watcher gets the end, having lost intermediate samples: its
    // stream was really backed up (a window of ~1 KB against the reader's samples).
    const std::size_t read = progressCount(events);
    for (auto& w : stalled) {
        const auto late = w->readAll();
        EXPECT_TRUE(w->status().ok()) << w->status().error_message();
        ASSERT_FALSE(late.empty());
        EXPECT_EQ(late.back().job().state(), v1::JOB_STATE_SUCCEEDED);
        EXPECT_LT(progressCount(late), read / 2) << "samples were dropped, not queued";
        std::printf("stalled watcher: %zu samples of the reader's %zu\n", progressCount(late),
                    read);
    }
    std::printf("specimen: %.0f steps; %zu samples without, %zu with stalled watchers\n",
                watched.at("steps"), published, read);
}

}  // namespace
}  // namespace rhizo::server::testing
