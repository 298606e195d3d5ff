// Idempotency that cannot lie: the same key with the same spec returns the job it made; the same
// key with another spec is refused (FAILED_PRECONDITION) naming the job the key belongs to, and
// stores nothing.
#include <gtest/gtest.h>

#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

TEST(Idempotency, AKeyReusedWithAnotherSpecIsRefusedNamingTheJobItBelongsTo) {
    TestServer server;
    Client c(server.port());
    const v1::JobSpec spec = specimenSpec(R"({"box_m": [0.02, 0.02], "seed": 51})");
    v1::SubmitJobResponse first, again;
    ASSERT_TRUE(c.submit(spec, &first, "study-key").ok());
    const std::string id = first.job().id();
    // The same spec, written differently (a default spelled out): the same submission.
    const v1::JobSpec spelledOut =
        specimenSpec(R"({"box_m": [0.02, 0.02], "seed": 51, "dimension": 2})");
    ASSERT_TRUE(c.submit(spelledOut, &again, "study-key").ok());
    EXPECT_TRUE(again.deduplicated());
    EXPECT_EQ(again.job().id(), id);

    for (const char* other : {R"({"specimen": {"box_m": [0.02, 0.02], "seed": 52}})",
                              R"({"growth": {"specimen": {"spec": {"box_m": [0.02, 0.02],
                                 "seed": 51}}, "roots": [{"diameter_m": 0.002,
                                 "total_length_m": 0.004}]}})"}) {
        v1::SubmitJobResponse refused;
        const grpc::Status s = c.submit(parseSpec(other), &refused, "study-key");
        EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << s.error_message();
        EXPECT_NE(s.error_message().find("idempotency key 'study-key' belongs to job " + id),
                  std::string::npos)
            << s.error_message();
        EXPECT_TRUE(refused.job().id().empty());
    }
    EXPECT_EQ(c.list({}).size(), 1u) << "a refused submission stores nothing";
    // Without the key the other spec is a new job.
    const std::string fresh =
        c.submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "seed": 52})"), "another-key");
    EXPECT_NE(fresh, id);
    c.cancel(fresh);
    c.cancel(id);
}

}  // namespace
}  // namespace rhizo::server::testing
