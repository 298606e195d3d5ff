// Owners and a study's labels in the store (schema version 7): a job records its owner, a list
// filters by it; a submission's labels are recorded against every job upstream of the one it
// submitted (reused ones too), and an older database keeps its labels as its jobs' own
// submissions'.
#include <gtest/gtest.h>

#include "server/store/job_store.hpp"
#include "server/store/migrations.hpp"
#include "tests/service/jobs/temp_dir.hpp"

namespace rhizo::server {
namespace {

using testing::TempDir;

JobRecord job(JobKind kind, const std::string& hash, const std::string& owner) {
    JobRecord j;
    j.kind = kind;
    j.specJson = "{}";
    j.specHash = hash;
    j.modelVersion = "test";
    j.createdAt = 100.0;
    j.owner = owner;
    return j;
}

std::vector<JobId> ids(const std::vector<JobRecord>& jobs) {
    std::vector<JobId> out;
    for (const auto& j : jobs) out.push_back(j.id);
    return out;
}

TEST(OwnersStore, AJobKeepsItsOwnerAndAListFiltersByIt) {
    TempDir dir;
    auto store = JobStore::open(dir.file("o.db"));
    ASSERT_TRUE(store) << store.status().message();
    std::vector<JobRecord> batch = {job(JobKind::kSpecimen, "a", "alice"),
                                    job(JobKind::kSpecimen, "b", "bob"),
                                    job(JobKind::kSpecimen, "c", "alice")};
    ASSERT_TRUE((*store)->insertJobs(batch));
    EXPECT_EQ((*store)->get(2)->owner, "bob");
    JobFilter f;
    f.owner = "alice";
    EXPECT_EQ(ids((*store)->list(f)), (std::vector<JobId>{1, 3}));
    f.owner = "carol";
    EXPECT_TRUE((*store)->list(f).empty());
}

TEST(OwnersStore, ASubmissionsLabelsReachEveryJobUpstreamOfItReusedOnesToo) {
    TempDir dir;
    auto store = JobStore::open(dir.file("l.db"));
    ASSERT_TRUE(store) << store.status().message();
    // Study "diam": a specimen and a growth of it (both created with the label).
    std::vector<JobRecord> first = {job(JobKind::kSpecimen, "s", "alice"),
                                    job(JobKind::kGrowth, "g", "alice")};
    for (auto& j : first) j.labels = {{"study", "diam"}};
    first[1].inputs = {-1};
    ASSERT_TRUE((*store)->insertJobs(first));
    ASSERT_TRUE((*store)->recordSubmissionLabels(2, {{"study", "diam"}}));
    // Study "pull", by bob: a pullout reusing that growth (and so its specimen).
    std::vector<JobRecord> second = {job(JobKind::kPullout, "p", "bob")};
    second[0].labels = {{"study", "pull"}};
    second[0].inputs = {2};
    ASSERT_TRUE((*store)->insertJobs(second));
    ASSERT_TRUE((*store)->recordSubmissionLabels(3, {{"study", "pull"}}));
    ASSERT_TRUE((*store)->recordSubmissionLabels(3, {{"study", "pull"}}));  // a retry: no copy
    JobFilter f;
    f.labelKey = "study";
    f.labelValue = "pull";
    EXPECT_EQ(ids((*store)->list(f)), (std::vector<JobId>{1, 2, 3}));
    f.labelValue = "diam";
    EXPECT_EQ(ids((*store)->list(f)), (std::vector<JobId>{1, 2}));
    // A job's own labels stay those of the submission that created it.
    EXPECT_EQ((*store)->get(2)->labels.at("study"), "diam");
    EXPECT_EQ((*store)->get(2)->owner, "alice");
}

TEST(OwnersStore, AVersion5DatabaseIsMigratedWithNoOwnersAndItsLabelsKept) {
    TempDir dir;
    const std::string path = dir.file("v5.db");
    {
        auto db = openSchema(path, 5);  // a database as version 5 wrote it
        ASSERT_TRUE(db) << db.status().message();
        ASSERT_TRUE(
            (*db)->exec("INSERT INTO jobs (kind, state, spec_json, spec_hash, labels_json, "
                        "model_version, created_at) VALUES ('specimen', 'succeeded', '{}', 'h1', "
                        "'{\"study\":\"old\"}', 'old', 1.0);"
                        "INSERT INTO job_labels (job_id, key, value) VALUES (1, 'study', 'old');"));
    }
    auto store = JobStore::open(path);
    ASSERT_TRUE(store) << store.status().message();
    EXPECT_EQ((*store)->get(1)->owner, "");
    JobFilter f;
    f.labelKey = "study";
    f.labelValue = "old";
    EXPECT_EQ(ids((*store)->list(f)), (std::vector<JobId>{1}));
    auto db = Db::open(path, true);
    ASSERT_TRUE(db);
    auto rows = (*db)->prepare("SELECT count(*) FROM submission_labels WHERE submission = 1");
    ASSERT_TRUE(rows && rows->step());
    EXPECT_EQ(rows->columnInt(0), 1) << "the old label is its job's own submission's";
}

}  // namespace
}  // namespace rhizo::server
