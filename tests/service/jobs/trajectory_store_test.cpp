// The trajectories' stopped_by_soil column (schema version 6): written and read back per root,
// and 0 (not recorded) for the trajectories of a version-5 database, which is migrated keeping
// them.
#include <gtest/gtest.h>

#include "server/store/job_store.hpp"
#include "server/store/migrations.hpp"
#include "tests/service/jobs/temp_dir.hpp"

namespace rhizo::server {
namespace {

using testing::TempDir;

JobRecord growthJob() {
    JobRecord j;
    j.kind = JobKind::kGrowth;
    j.specJson = std::string(R"({"growth":{}})");  // (assigning a literal trips a GCC 12
    j.specHash = std::string("g");                 // -Wrestrict false positive at -O3)
    j.modelVersion = std::string("test");
    j.createdAt = 100.0;
    return j;
}

TEST(TrajectoryStore, StoppedBySoilIsStoredPerRootAndReadBack) {
    TempDir dir;
    auto store = JobStore::open(dir.file("t.db"));
    ASSERT_TRUE(store) << store.status().message();
    std::vector<JobRecord> jobs = {growthJob()};
    ASSERT_TRUE((*store)->insertJobs(jobs));
    JobOutput out;
    for (int root = 0; root < 3; ++root) {
        TrajectoryData t;
        t.root = root;
        t.nodes = {{0, 0.1, 0, 0.005}, {0, 0.09, 0, 0.005}};
        t.stoppedBySoil = root == 1;
        out.trajectories.push_back(t);
    }
    ASSERT_TRUE((*store)->finish(jobs[0].id, out, JobState::kSucceeded, "", 1.0));
    const auto back = (*store)->trajectories(jobs[0].id);
    ASSERT_EQ(back.size(), 3u);
    EXPECT_FALSE(back[0].stoppedBySoil);
    EXPECT_TRUE(back[1].stoppedBySoil);
    EXPECT_FALSE(back[2].stoppedBySoil);
}

TEST(TrajectoryStore, AVersion5DatabaseKeepsItsTrajectoriesAsNotStopped) {
    TempDir dir;
    const std::string path = dir.file("v5.db");
    {
        auto db = openSchema(path, 5);  // a database as version 5 wrote it
        ASSERT_TRUE(db) << db.status().message();
        ASSERT_TRUE((*db)->exec(
            "INSERT INTO jobs (kind, state, spec_json, spec_hash, model_version, created_at) "
            "VALUES ('growth', 'succeeded', '{}', 'h1', 'old', 1.0);"
            "INSERT INTO trajectories (job_id, root, parent, attach_node, branch_order, "
            "length_m, tortuosity) VALUES (1, 0, -1, -1, 0, 0.05, 1.01);"));
    }
    auto store = JobStore::open(path);
    ASSERT_TRUE(store) << store.status().message();
    const auto back = (*store)->trajectories(1);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].length, 0.05);
    EXPECT_FALSE(back[0].stoppedBySoil);
    EXPECT_GE(latestSchemaVersion(), 6);
}

}  // namespace
}  // namespace rhizo::server
