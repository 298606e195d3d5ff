// Content-addressed reuse under a hash collision (server/jobs/submitter.hpp): the spec hash
// is 64 bits, so a stored job with the same hash is reused only when its normalised spec, kind,
// model version and inputs' hashes are the new job's too. A collision is forged by storing a job
// under the new spec's hash with another spec.
#include <gtest/gtest.h>

#include "server/jobs/progress_bus.hpp"
#include "server/jobs/scheduler.hpp"
#include "server/jobs/submitter.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

struct Planner {
    Planner() {
        auto opened = JobStore::open(dir.file("plan.db"));
        EXPECT_TRUE(opened) << opened.status().message();
        store = std::move(*opened);
        scheduler = std::make_unique<Scheduler>(*store, bus);
        submitter = std::make_unique<Submitter>(*store, *scheduler, Limits{}, "rhizo-test", 1);
    }
    /// A stored job like `planned` (same hash and model) but with `specJson` and `state`.
    JobId forge(const JobRecord& planned, const std::string& specJson, const char* state) {
        std::vector<JobRecord> rows{planned};
        rows[0].specJson = specJson;
        rows[0].inputs.clear();
        EXPECT_TRUE(store->insertJobs(rows).isOk());
        EXPECT_TRUE(store->transition(rows[0].id, JobState::kRunning, "", 1.0).isOk());
        if (std::string(state) == "succeeded") {
            EXPECT_TRUE(store->finish(rows[0].id, {}, JobState::kSucceeded, "", 2.0).isOk());
        }
        return rows[0].id;
    }
    TempDir dir;
    ProgressBus bus;
    std::unique_ptr<JobStore> store;
    std::unique_ptr<Scheduler> scheduler;
    std::unique_ptr<Submitter> submitter;
};

v1::SubmitJobRequest request(const std::string& specimen) {
    v1::SubmitJobRequest req;
    *req.mutable_spec() = specimenSpec(specimen);
    return req;
}

TEST(Submission, AStoredJobWhoseHashCollidesButWhoseSpecDiffersIsNotReused) {
    Planner p;
    const auto req = request(kSoilSpecimen);
    auto first = p.submitter->plan(req);
    ASSERT_TRUE(first) << first.status().message();
    ASSERT_EQ(first->batch.size(), 1u);
    const JobRecord planned = first->batch[0];
    // Another spec stored under this spec's hash: a collision.
    const std::string other = R"({"specimen":{"box_m":[0.05,0.05],"seed":"4"}})";
    ASSERT_NE(other, planned.specJson);
    const JobId collided = p.forge(planned, other, "succeeded");
    auto second = p.submitter->plan(req);
    ASSERT_TRUE(second) << second.status().message();
    EXPECT_FALSE(second->reused);
    EXPECT_NE(second->existing, collided);
    ASSERT_EQ(second->batch.size(), 1u) << "the job is planned anew";
    EXPECT_EQ(second->batch[0].specHash, planned.specHash);
    // Committed, it is a new job beside the colliding one; resubmitted, the new one is reused.
    auto done = p.submitter->commit(*second, req);
    ASSERT_TRUE(done) << done.status().message();
    EXPECT_FALSE(done->reused);
    EXPECT_NE(done->id, collided);
    auto third = p.submitter->plan(req);
    ASSERT_TRUE(third);
    EXPECT_TRUE(third->reused);
    EXPECT_EQ(third->existing, done->id);
}

TEST(Submission, AStoredJobWithTheSameSpecAndHashIsReused) {
    Planner p;
    const auto req = request(kFastSpecimen);
    auto first = p.submitter->plan(req);
    ASSERT_TRUE(first) << first.status().message();
    const JobId stored = p.forge(first->batch.at(0), first->batch.at(0).specJson, "succeeded");
    auto second = p.submitter->plan(req);
    ASSERT_TRUE(second);
    EXPECT_TRUE(second->reused);
    EXPECT_EQ(second->existing, stored);
}

TEST(Submission, ACollidingDependentIsNotReusedWhenItsInputsDiffer) {
    // A growth whose stored twin (same hash, same spec JSON) grew in another specimen: its
    // inputs' hashes differ, so it is not the requested job.
    Planner p;
    v1::SubmitJobRequest req;
    *req.mutable_spec() = growthSpec();
    auto first = p.submitter->plan(req);
    ASSERT_TRUE(first) << first.status().message();
    ASSERT_EQ(first->batch.size(), 2u);  // the specimen, then the growth
    JobRecord otherSpecimen = first->batch[0];
    otherSpecimen.specHash = "0123456789abcdef";
    otherSpecimen.specJson = "{}";
    const JobId specimen = p.forge(otherSpecimen, otherSpecimen.specJson, "succeeded");
    std::vector<JobRecord> rows{first->batch[1]};
    rows[0].inputs = {specimen};
    ASSERT_TRUE(p.store->insertJobs(rows).isOk());
    auto second = p.submitter->plan(req);
    ASSERT_TRUE(second);
    EXPECT_FALSE(second->reused);
    EXPECT_EQ(second->batch.size(), 2u);
}

}  // namespace
}  // namespace rhizo::server::testing
