// Restart after kill -9 of a real rhizod process while a job runs: the new process re-queues
// it, it resumes from its latest checkpoint and finishes; nothing submitted is missing. Then a
// clean stop on SIGTERM.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

using namespace std::chrono_literals;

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
