// Restart after kill -9 of a real rhizod process while a job runs (a growth, a pullout): the
// new process re-queues it, it resumes from its latest checkpoint and finishes, the pullout with
// the result of an uninterrupted run; nothing submitted is missing. Then a clean stop on
// SIGTERM.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

using namespace std::chrono_literals;

/// Pullout checkpoint interval [steps] for the pullout restart test.
constexpr const char* kPullCheckpointSteps = "20000";

TEST(Restart, AJobRunningAtKillNineResumesFromItsCheckpointAfterRestart) {
    TempDir dir;
    const std::string db = dir.file("lab.db");
    const std::vector<std::string> args = {"--listen",
                                           "127.0.0.1:0",
                                           "--db",
                                           db,
                                           "--slots",
                                           "1",
                                           "--threads-per-job",
                                           "1",
                                           "--checkpoint-every-steps",
                                           "40000"};
    std::string growth, other;
    {
        ChildServer first(args);
        ASSERT_GT(first.port(), 0) << first.banner();
        EXPECT_NE(first.banner().find(db), std::string::npos);  // it says which database
        Client c(first.port());
        growth = c.submitOk(growthSpec());  // ~120,000 steps: killed after the first 40,000
        other = c.submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "max_steps": 10})"));
        const std::string sql =
            "SELECT count(*) FROM artefacts WHERE job_id = ? AND role = 'ckpt-world'";
        for (int k = 0; k < 6000 && queryInt(db, sql.c_str(), numericId(growth)) < 1; ++k) {
            std::this_thread::sleep_for(5ms);
        }
        ASSERT_GE(queryInt(db, sql.c_str(), numericId(growth)), 1);
        const int status = first.signalAndWait(SIGKILL);
        ASSERT_TRUE(WIFSIGNALED(status));
    }
    ASSERT_EQ(queryInt(db, "SELECT count(*) FROM jobs WHERE state = 'running' AND id = ?",
                       numericId(growth)),
              1)
        << "the growth should have been running at the kill";
    ChildServer second(args);
    ASSERT_GT(second.port(), 0) << second.banner();
    Client c(second.port());
    EXPECT_EQ(c.waitFinal(growth), v1::JOB_STATE_SUCCEEDED) << c.get(growth).error();
    EXPECT_TRUE(isFinalState(c.waitFinal(other)));
    const auto job = c.get(growth);
    EXPECT_EQ(job.attempts(), 2);
    double resumed = -1.0;
    const v1::JobResult result = c.result(growth);
    for (const auto& m : result.metrics()) {
        if (m.name() == "resumed_from_step") resumed = m.value();
    }
    EXPECT_GT(resumed, 0.0) << "it resumed from a checkpoint, not from the specimen";
    // Nothing submitted is missing: specimen, growth and the other job.
    EXPECT_EQ(c.list({}).size(), 3u);
    // SIGTERM: a clean stop, exit status 0.
    const int status = second.signalAndWait(SIGTERM);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_NE(second.drain().find("stopped"), std::string::npos);
}

std::map<std::string, double> metricsOf(const Client& c, const std::string& id) {
    std::map<std::string, double> m;
    const v1::JobResult r = c.result(id);
    for (const auto& x : r.metrics()) m[x.name()] = x.value();
    return m;
}

/// A pullout of the restart growth, slow enough to be killed part way (the pull's steps are a
/// few checkpoint intervals).
v1::JobSpec slowPullout() {
    v1::JobSpec spec;
    auto* p = spec.mutable_pullout();
    *p->mutable_growth()->mutable_spec() = growthSpec().growth();
    p->set_pull_velocity_m_per_s(0.02);
    p->set_max_displacement_m(0.003);
    p->set_stop_force_fraction(0.0);  // to the full displacement
    return spec;
}

TEST(Restart, APulloutRunningAtKillNineResumesFromItsCheckpointAndMatchesAnUninterruptedOne) {
    TempDir dir;
    const std::string db = dir.file("lab.db");
    const std::vector<std::string> args = {"--listen",
                                           "127.0.0.1:0",
                                           "--db",
                                           db,
                                           "--slots",
                                           "1",
                                           "--threads-per-job",
                                           "1",
                                           "--checkpoint-every-steps",
                                           kPullCheckpointSteps};
    std::string pull;
    {
        ChildServer first(args);
        ASSERT_GT(first.port(), 0) << first.banner();
        Client c(first.port());
        pull = c.submitOk(slowPullout());
        const std::string sql =
            "SELECT count(*) FROM artefacts WHERE job_id = ? AND role = 'ckpt-pull'";
        for (int k = 0; k < 12000 && queryInt(db, sql.c_str(), numericId(pull)) < 1; ++k) {
            std::this_thread::sleep_for(5ms);
        }
        ASSERT_GE(queryInt(db, sql.c_str(), numericId(pull)), 1);
        const int status = first.signalAndWait(SIGKILL);
        ASSERT_TRUE(WIFSIGNALED(status));
    }
    ASSERT_EQ(queryInt(db, "SELECT count(*) FROM jobs WHERE state = 'running' AND id = ?",
                       numericId(pull)),
              1)
        << "the pullout should have been running at the kill";
    std::map<std::string, double> resumed;
    std::string growth;
    {
        ChildServer second(args);
        ASSERT_GT(second.port(), 0) << second.banner();
        Client c(second.port());
        EXPECT_EQ(c.waitFinal(pull), v1::JOB_STATE_SUCCEEDED) << c.get(pull).error();
        EXPECT_EQ(c.get(pull).attempts(), 2);
        growth = c.get(pull).input_ids(0);
        EXPECT_EQ(c.get(growth).attempts(), 1) << "the growth had finished: not rerun";
        resumed = metricsOf(c, pull);
        EXPECT_EQ(c.list({}).size(), 3u);  // specimen, growth, pullout: nothing missing
    }
    EXPECT_GT(resumed.at("resumed_from_step"), 0.0) << "resumed from its checkpoint";
    // The same pull uninterrupted (a new database), with the same checkpoint interval.
    ServerConfig config;
    config.checkpointEverySteps = std::stoll(kPullCheckpointSteps);
    TestServer fresh(config);
    Client c(fresh.port());
    const std::string again = c.submitOk(slowPullout());
    ASSERT_EQ(c.waitFinal(again), v1::JOB_STATE_SUCCEEDED) << c.get(again).error();
    const auto straight = metricsOf(c, again);
    EXPECT_EQ(straight.at("resumed_from_step"), 0.0);
    for (const char* name : {"peak_force_n", "displacement_at_peak_m", "pullout_energy_j",
                             "residual_force_n", "broken_bonds", "steps"}) {
        EXPECT_EQ(resumed.at(name), straight.at(name)) << name << ": bit for bit";
    }
    std::printf("pullout: %.0f steps, resumed from world step %.0f, peak %.6g N/m\n",
                resumed.at("steps"), resumed.at("resumed_from_step"), resumed.at("peak_force_n"));
}

TEST(Restart, ANewerOrCorruptDatabaseIsRefusedByTheDaemon) {
    TempDir dir;
    const std::string db = dir.file("bad.db");
    std::ofstream(db, std::ios::binary) << std::string(4096, 'x');
    ChildServer server({"--listen", "127.0.0.1:0", "--db", db});
    EXPECT_EQ(server.port(), 0);
    EXPECT_NE(server.banner().find("refusing database"), std::string::npos) << server.banner();
    const int status = server.signalAndWait(0);  // it has exited by itself: reap it
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1);
    EXPECT_EQ(std::filesystem::file_size(db), 4096u);
}

}  // namespace
}  // namespace rhizo::server::testing
