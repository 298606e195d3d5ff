// Owners on a real rhizod with a token file of users: each job records who submitted it; a
// user cancels their own jobs only (PERMISSION_DENIED names the owner), not a job another user's
// unfinished job depends on, an admin any; `list --owner` (API and command line); a
// submission's labels reach every job it created and every job it reused; a malformed token
// file is refused naming its line.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>

#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

std::vector<std::string> idsOf(const std::vector<v1::Job>& jobs) {
    std::vector<std::string> out;
    for (const auto& j : jobs) out.push_back(j.id());
    return out;
}

class Owners : public ::testing::Test {
  protected:
    void SetUp() override {
        std::ofstream(tokens_.file("tokens")) << "# users of the test lab\n"
                                              << "alice a-secret\n"
                                              << "bob   b-secret\n\n"
                                              << "root  r-secret admin\n";
        ServerConfig config;
        config.tokenFile = tokens_.file("tokens");
        config.slots = 1;
        server_ = std::make_unique<TestServer>(config);
        alice_ = std::make_unique<Client>(server_->port(), "a-secret");
        bob_ = std::make_unique<Client>(server_->port(), "b-secret");
        root_ = std::make_unique<Client>(server_->port(), "r-secret");
        // A long specimen keeps the one slot busy: the jobs under test stay queued.
        blocker_ = root_->submitOk(specimenSpec(R"({"box_m": [0.05, 0.05], "porosity": 0.22})"));
    }
    void TearDown() override { (void)root_->cancel(blocker_); }

    TempDir tokens_;
    std::unique_ptr<TestServer> server_;
    std::unique_ptr<Client> alice_, bob_, root_;
    std::string blocker_;
};

TEST_F(Owners, AUserCancelsOnlyTheirOwnJobsAndAnAdminAny) {
    const std::string mine =
        alice_->submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "seed": 7})"));
    const std::string theirs =
        bob_->submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "seed": 8})"));
    EXPECT_EQ(alice_->get(mine).owner(), "alice");
    EXPECT_EQ(alice_->get(theirs).owner(), "bob");
    const grpc::Status denied = alice_->cancel(theirs);
    EXPECT_EQ(denied.error_code(), grpc::StatusCode::PERMISSION_DENIED);
    EXPECT_NE(denied.error_message().find("belongs to 'bob'"), std::string::npos)
        << denied.error_message();
    EXPECT_EQ(bob_->get(theirs).state(), v1::JOB_STATE_QUEUED) << "untouched";
    EXPECT_TRUE(alice_->cancel(mine).ok());
    EXPECT_EQ(alice_->get(mine).state(), v1::JOB_STATE_CANCELLED);
    EXPECT_TRUE(root_->cancel(theirs).ok()) << "an admin cancels any job";
    EXPECT_EQ(bob_->get(theirs).state(), v1::JOB_STATE_CANCELLED);
    // list by owner.
    v1::ListJobsRequest req;
    req.set_owner("alice");
    EXPECT_EQ(idsOf(bob_->list(req)), std::vector<std::string>{mine});
    req.set_owner("root");
    EXPECT_EQ(idsOf(bob_->list(req)), std::vector<std::string>{blocker_});
}

TEST_F(Owners, NoUserCancelsAJobAnotherUsersUnfinishedJobDependsOn) {
    // Bob's growth reuses the specimen alice submitted: cancelling it would cancel his growth.
    const v1::JobSpec growth = growthSpec(0.003, 0.006, kFastSpecimen);
    const std::string specimen = alice_->submitOk(specimenSpec(kFastSpecimen));
    const std::string grown = bob_->submitOk(growth);
    ASSERT_EQ(bob_->get(grown).input_ids(0), specimen) << "the specimen is reused";
    const grpc::Status denied = alice_->cancel(specimen);
    EXPECT_EQ(denied.error_code(), grpc::StatusCode::PERMISSION_DENIED);
    EXPECT_NE(denied.error_message().find(grown), std::string::npos) << denied.error_message();
    EXPECT_NE(denied.error_message().find("'bob'"), std::string::npos) << denied.error_message();
    EXPECT_EQ(alice_->get(specimen).state(), v1::JOB_STATE_QUEUED);
    EXPECT_TRUE(bob_->cancel(grown).ok());
    EXPECT_TRUE(alice_->cancel(specimen).ok()) << "nothing of another user depends on it now";
}

TEST_F(Owners, ASubmissionsLabelsFindItsWholeGraphReusedJobsIncluded) {
    v1::SubmitJobResponse grown, pulled;
    ASSERT_TRUE(alice_->submit(growthSpec(), &grown, "", {{"study", "diam"}}).ok());
    const std::string specimen = grown.job().input_ids(0);
    // Bob pulls the same growth: the pullout is new, the growth and specimen are reused.
    v1::JobSpec pull = fastPulloutSpec();
    ASSERT_TRUE(bob_->submit(pull, &pulled, "", {{"study", "pull"}}).ok());
    ASSERT_EQ(pulled.job().input_ids(0), grown.job().id());
    v1::ListJobsRequest req;
    req.set_label("study=diam");
    EXPECT_EQ(idsOf(alice_->list(req)), (std::vector<std::string>{specimen, grown.job().id()}))
        << "the embedded specimen carries its submission's labels";
    req.set_label("study=pull");
    EXPECT_EQ(idsOf(alice_->list(req)),
              (std::vector<std::string>{specimen, grown.job().id(), pulled.job().id()}))
        << "a label finds the jobs its submission reused";
    // A job's own labels and owner stay those of the submission that created it.
    EXPECT_EQ(alice_->get(grown.job().id()).labels().at("study"), "diam");
    EXPECT_EQ(alice_->get(grown.job().id()).owner(), "alice");
    EXPECT_EQ(alice_->get(pulled.job().id()).owner(), "bob");
    // A resubmission that reuses the top job records its labels too.
    v1::SubmitJobResponse again;
    ASSERT_TRUE(root_->submit(growthSpec(), &again, "", {{"study", "again"}}).ok());
    EXPECT_TRUE(again.reused());
    req.set_label("study=again");
    EXPECT_EQ(idsOf(alice_->list(req)), (std::vector<std::string>{specimen, grown.job().id()}));
    EXPECT_TRUE(root_->cancel(grown.job().id()).ok());
}

/// Runs a shell command; its exit status and everything it printed.
std::pair<int, std::string> run(const std::string& command) {
    std::string out;
    FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
    if (pipe == nullptr) return {-1, out};
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
    const int status = ::pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST_F(Owners, TheCommandLineListsByOwnerAndShowsItAndADenialExitsSix) {
    const std::string mine =
        alice_->submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "seed": 9})"));
    const std::string token = tokens_.file("bob.token");
    std::ofstream(token) << "b-secret\n";
    const std::string cli = std::string(RHIZO_CLI_PATH) +
                            " --server 127.0.0.1:" + std::to_string(server_->port()) +
                            " --token-file " + token;
    const auto listed = run(cli + " list --owner alice");
    EXPECT_EQ(listed.first, 0) << listed.second;
    EXPECT_NE(listed.second.find(mine), std::string::npos) << listed.second;
    EXPECT_EQ(listed.second.find(blocker_), std::string::npos) << listed.second;
    const auto got = run(cli + " get " + mine + " -o table");
    EXPECT_NE(got.second.find("alice"), std::string::npos) << got.second;
    const auto denied = run(cli + " cancel " + mine);
    EXPECT_EQ(denied.first, 6) << denied.second;
    EXPECT_NE(denied.second.find("belongs to 'alice'"), std::string::npos) << denied.second;
    EXPECT_TRUE(alice_->cancel(mine).ok());
}

TEST(OwnersTokenFile, AMalformedTokenFileIsRefusedNamingItsLine) {
    TempDir dir;
    const std::string path = dir.file("tokens");
    for (const std::string& text :
         {std::string("alice a1\nbob\n"), std::string("alice a1\nbob b1 root\n"),
          std::string("alice a1\nalice a2\n"), std::string("alice a1\nbob a1\n"),
          std::string("al!ce a1\nbob b1\n")}) {
        std::ofstream(path) << text;
        ServerConfig config;
        config.tokenFile = path;
        config.listen = "127.0.0.1:0";
        config.db = dir.file("never.db");
        auto started = RhizoServer::start(config);
        ASSERT_FALSE(started) << text;
        EXPECT_NE(started.status().message().find(path + ":"), std::string::npos)
            << started.status().message();
    }
    std::ofstream(path) << "# nobody\n\n";
    ServerConfig config;
    config.tokenFile = path;
    config.listen = "127.0.0.1:0";
    config.db = dir.file("never.db");
    auto started = RhizoServer::start(config);
    ASSERT_FALSE(started);
    EXPECT_NE(started.status().message().find("is empty"), std::string::npos);
}

TEST(OwnersTokenFile, ABareTokenIsTheDefaultUserWhoMayCancelAnything) {
    TempDir dir;
    std::ofstream(dir.file("token")) << "shared-secret\n";
    ServerConfig config;
    config.tokenFile = dir.file("token");
    TestServer server(config);
    Client c(server.port(), "shared-secret");
    const std::string id = c.submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "max_steps": 10})"));
    EXPECT_EQ(c.get(id).owner(), "default");
    EXPECT_TRUE(c.cancel(id).ok());
}

}  // namespace
}  // namespace rhizo::server::testing
