// Attempts (schema 4, table job_attempts): each start of a job is a row of its own with its
// host, and how it ended; jobs.started_at stays the first start. A version-3 database is
// migrated with each job's latest start as its attempt row.
#include <gtest/gtest.h>

#include "server/jobs/progress_bus.hpp"
#include "server/jobs/scheduler.hpp"
#include "server/store/job_store.hpp"
#include "server/store/migrations.hpp"
#include "tests/service/jobs/temp_dir.hpp"

namespace rhizo::server {
namespace {

using testing::TempDir;

TEST(Attempts, AVersionThreeDatabaseGetsEachJobsLatestStartAsItsAttempt) {
    TempDir dir;
    const std::string path = dir.file("v3.db");
    {
        auto db = openSchema(path, 3);  // a database as version 3 wrote it
        ASSERT_TRUE(db) << db.status().message();
        ASSERT_TRUE((*db)->exec(
            "INSERT INTO jobs (kind, state, spec_json, spec_hash, model_version, created_at, "
            "started_at, finished_at, attempts) VALUES "
            "('specimen', 'succeeded', '{}', 'h1', 'old', 1.0, 2.0, 3.0, 1), "
            "('growth', 'running', '{}', 'h2', 'old', 1.0, 5.0, NULL, 2), "
            "('growth', 'queued', '{}', 'h3', 'old', 1.0, 6.0, NULL, 1), "
            "('growth', 'queued', '{}', 'h4', 'old', 1.0, NULL, NULL, 0)"));
    }
    auto store = JobStore::open(path);
    ASSERT_TRUE(store) << store.status().message();
    const auto done = (*store)->attempts(1);
    ASSERT_EQ(done.size(), 1u);
    EXPECT_EQ(done[0].attempt, 1);
    EXPECT_EQ(done[0].startedAt, 2.0);
    EXPECT_EQ(done[0].endedAt, 3.0);
    EXPECT_EQ(done[0].endReason, "finished");
    EXPECT_EQ(done[0].host, "");  // not recorded by version 3
    const auto running = (*store)->attempts(2);
    ASSERT_EQ(running.size(), 1u);
    EXPECT_EQ(running[0].attempt, 2);  // version 3 kept the latest start only
    EXPECT_EQ(running[0].endReason, "");
    EXPECT_EQ((*store)->attempts(3).at(0).endReason, "unknown");
    EXPECT_TRUE((*store)->attempts(4).empty());

    // The scheduler's recovery closes the open one as killed, and the next run is attempt 3.
    ProgressBus bus(std::chrono::milliseconds(0));
    Scheduler scheduler(**store, bus, [] { return 10.0; });
    ASSERT_TRUE(scheduler.recover());
    const auto killed = (*store)->attempts(2);
    ASSERT_EQ(killed.size(), 1u);
    EXPECT_EQ(killed[0].endReason, "killed");
    EXPECT_EQ(killed[0].endedAt, 10.0);
    ASSERT_TRUE((*store)->transition(2, JobState::kRunning, "", 11.0));
    ASSERT_TRUE((*store)->transition(2, JobState::kCancelled, "", 12.0));
    const auto all = (*store)->attempts(2);
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[1].attempt, 3);
    EXPECT_EQ(all[1].startedAt, 11.0);
    EXPECT_EQ(all[1].endReason, "cancelled");
    EXPECT_FALSE(all[1].host.empty());
    EXPECT_GT(all[1].pid, 0);
    EXPECT_EQ((*store)->get(2)->startedAt, 5.0) << "started_at stays the first start";
}

TEST(Attempts, EachStartIsARowAndEndsAsTheRunDid) {
    TempDir dir;
    auto store = JobStore::open(dir.file("a.db"));
    ASSERT_TRUE(store) << store.status().message();
    JobRecord job;
    job.kind = JobKind::kSpecimen;
    job.specJson = "{}";
    job.specHash = "h";
    job.modelVersion = "test";
    std::vector<JobRecord> batch{job};
    ASSERT_TRUE((*store)->insertJobs(batch));
    const JobId id = batch[0].id;
    ASSERT_TRUE((*store)->transition(id, JobState::kRunning, "", 1.0));
    ASSERT_TRUE((*store)->transition(id, JobState::kQueued, "", 2.0));  // a clean stop
    ASSERT_TRUE((*store)->transition(id, JobState::kRunning, "", 3.0));
    ASSERT_TRUE((*store)->finish(id, JobOutput{}, JobState::kSucceeded, "", 4.0));
    const auto rows = (*store)->attempts(id);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].attempt, 1);
    EXPECT_EQ(rows[0].startedAt, 1.0);
    EXPECT_EQ(rows[0].endedAt, 2.0);
    EXPECT_EQ(rows[0].endReason, "shutdown");
    EXPECT_EQ(rows[1].attempt, 2);
    EXPECT_EQ(rows[1].startedAt, 3.0);
    EXPECT_EQ(rows[1].endedAt, 4.0);
    EXPECT_EQ(rows[1].endReason, "finished");
    const auto stored = (*store)->get(id);
    EXPECT_EQ(stored->startedAt, 1.0) << "started_at stays the first start";
    EXPECT_EQ(stored->attempts, 2);
}

}  // namespace
}  // namespace rhizo::server
