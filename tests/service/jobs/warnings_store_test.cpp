// The job_warnings table (schema version 5): migrated onto a version-3 database keeping its jobs,
// written with a job's results whatever its final state, read back with the job in order.
#include <gtest/gtest.h>

#include "server/store/job_store.hpp"
#include "server/store/migrations.hpp"
#include "tests/service/jobs/temp_dir.hpp"

namespace rhizo::server {
namespace {

using testing::TempDir;

JobRecord specimenJob(const std::string& hash) {
    JobRecord j;
    j.kind = JobKind::kSpecimen;
    j.specJson = R"({"specimen":{}})";
    j.specHash = hash;
    j.modelVersion = "test";
    j.createdAt = 100.0;
    return j;
}

TEST(JobWarnings, AVersion3DatabaseIsMigratedAndKeepsItsJobsWithNoWarnings) {
    TempDir dir;
    const std::string path = dir.file("v3.db");
    {
        auto db = openSchema(path, 3);  // a database as version 3 wrote it
        ASSERT_TRUE(db) << db.status().message();
        ASSERT_TRUE(
            (*db)->exec("INSERT INTO jobs (kind, state, spec_json, spec_hash, "
                        "model_version, created_at, error) VALUES ('pullout', 'succeeded', "
                        "'{}', 'h1', 'old', 1.0, 'the pull was not quasi-static')"));
    }
    auto store = JobStore::open(path);
    ASSERT_TRUE(store) << store.status().message();
    auto old = (*store)->get(1);
    ASSERT_TRUE(old);
    EXPECT_EQ(old->state, JobState::kSucceeded);
    EXPECT_TRUE(old->warnings.empty());
    EXPECT_EQ(old->error, "the pull was not quasi-static");  // history is not rewritten
    auto db = Db::open(path, true);
    ASSERT_TRUE(db);
    auto v = (*db)->prepare("SELECT version FROM schema_version");
    ASSERT_TRUE(v && v->step());
    EXPECT_GE(v->columnInt(0), 5);
    auto t = (*db)->prepare("SELECT count(*) FROM job_warnings");
    ASSERT_TRUE(t && t->step()) << "the table exists";
    EXPECT_EQ(t->columnInt(0), 0);
}

TEST(JobWarnings, AreStoredWithTheResultsOfAnyFinalStateAndReadBackInOrder) {
    TempDir dir;
    auto store = JobStore::open(dir.file("w.db"));
    ASSERT_TRUE(store) << store.status().message();
    std::vector<JobRecord> jobs = {specimenJob("h1"), specimenJob("h2")};
    ASSERT_TRUE((*store)->insertJobs(jobs));
    JobOutput ok;
    ok.warnings = {{"servo_off_target", "", "first", 0.08, 0.05, "1"},
                   {"within_chaos_floor", "", "second", 12.0, 40.0, "Pa"}};
    ASSERT_TRUE((*store)->finish(jobs[0].id, ok, JobState::kSucceeded, "", 200.0));
    JobOutput failed;
    failed.warnings = {{"root_short", "step_budget", "short", 0.001, 0.0051, "m"}};
    ASSERT_TRUE((*store)->finish(jobs[1].id, failed, JobState::kFailed, "out of steps", 201.0));
    auto a = (*store)->get(jobs[0].id);
    ASSERT_TRUE(a);
    ASSERT_EQ(a->warnings.size(), 2u);
    EXPECT_EQ(a->warnings[0].code, "servo_off_target");
    EXPECT_EQ(a->warnings[0].value, 0.08);
    EXPECT_EQ(a->warnings[0].limit, 0.05);
    EXPECT_EQ(a->warnings[1].code, "within_chaos_floor");
    EXPECT_EQ(a->warnings[1].unit, "Pa");
    EXPECT_EQ(a->error, "");
    auto b = (*store)->list({});
    ASSERT_EQ(b.size(), 2u);
    const JobRecord& second = b[0].id == jobs[1].id ? b[0] : b[1];
    ASSERT_EQ(second.warnings.size(), 1u);
    EXPECT_EQ(second.warnings[0].reason, "step_budget");
    EXPECT_EQ(second.warnings[0].message, "short");
    EXPECT_EQ(second.state, JobState::kFailed);
}

}  // namespace
}  // namespace rhizo::server
