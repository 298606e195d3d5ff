// Failures of the disk under a real rhizod (issue 19, point 7): a database truncated or with a
// bit flipped is refused naming the file (and left as it was); an artefact truncated or
// bit-flipped is never used — the job that needs it as its input fails naming the file while
// the rest still serves, and a job whose checkpoint it was starts over and ends as an
// uninterrupted run; a full disk (a file-size limit set on the running child: prlimit) fails the
// attempt that writes, re-queues the job with the reason, keeps the database sound, and the
// job resumes from its checkpoint once space returns, with the result of an uninterrupted run.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <thread>

#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/disk_state.hpp"

namespace rhizo::server::testing {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> childArgs(const std::string& db, const std::string& checkpointSteps) {
    auto args = oneSlotArgs(db);
    args.insert(args.end(), {"--checkpoint-every-steps", checkpointSteps});
    return args;
}

/// A database with a finished specimen, closed cleanly (its WAL folded in).
void makeDatabase(const std::string& db) {
    ChildServer server(childArgs(db, "0"));
    ASSERT_GT(server.port(), 0) << server.banner();
    Client c(server.port());
    const std::string id = c.submitOk(specimenSpec(kFastSpecimen));
    ASSERT_EQ(c.waitFinal(id), v1::JOB_STATE_SUCCEEDED);
    const int status = server.signalAndWait(SIGTERM);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    ASSERT_FALSE(std::filesystem::exists(db + "-wal")) << "closed cleanly";
}

/// Starts rhizod on `db`, expects it to refuse the file by name and exit 1 leaving it as it was.
void expectRefused(const std::string& db, const std::string& what) {
    const std::string before = fileBytes(db);
    ChildServer server({"--listen", "127.0.0.1:0", "--db", db});
    EXPECT_EQ(server.port(), 0) << what << ": it served";
    EXPECT_NE(server.banner().find("refusing database " + db), std::string::npos)
        << what << ": " << server.banner();
    const int status = server.signalAndWait(0);  // it exits by itself: reap it
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << what;
    EXPECT_EQ(fileBytes(db), before) << what << ": the file was modified";
}

/// The growth of `growthSpec()` run straight through on a fresh in-process server with the same
/// checkpoint interval: `resumed`'s length, tortuosity, work and step count equal its bit for bit.
void expectSameAsUninterrupted(const std::map<std::string, double>& resumed,
                               std::int64_t checkpointEverySteps) {
    ServerConfig config;
    config.checkpointEverySteps = checkpointEverySteps;
    TestServer fresh(config);
    Client f(fresh.port());
    const std::string again = f.submitOk(growthSpec());
    ASSERT_EQ(f.waitFinal(again), v1::JOB_STATE_SUCCEEDED);
    const auto straight = metricsOf(f, again);
    for (const char* name : {"root_length_m", "primary_tortuosity", "growth_work", "steps"}) {
        EXPECT_EQ(resumed.at(name), straight.at(name)) << name << ": bit for bit";
    }
}

TEST(Failure, ADatabaseTruncatedOrWithAFlippedBitIsRefusedNamingTheFile) {
    TempDir dir;
    const std::string good = dir.file("lab.db");
    makeDatabase(good);
    if (HasFatalFailure()) return;
    const std::string bytes = fileBytes(good);
    const std::size_t page =
        (static_cast<unsigned char>(bytes[16]) << 8) | static_cast<unsigned char>(bytes[17]);
    ASSERT_GE(bytes.size(), 4 * page);
    const auto copy = [&](const std::string& name, std::size_t size) {
        const std::string path = dir.file(name);
        std::ofstream(path, std::ios::binary) << bytes.substr(0, size);
        return path;
    };
    expectRefused(copy("half.db", bytes.size() / 2), "truncated to half");
    expectRefused(copy("torn.db", bytes.size() - page / 2), "its last page torn");
    // One bit of a b-tree page's header (its cell count, its first free block): seeded positions
    // over the file's pages after the first.
    std::mt19937 random(19);
    const std::size_t pages = bytes.size() / page;
    for (int k = 0; k < 4; ++k) {
        const std::size_t at = page * (1 + random() % (pages - 1)) + (k % 2 == 0 ? 3 : 1);
        const std::string path = copy("flip" + std::to_string(k) + ".db", bytes.size());
        flipBit(path, at, static_cast<int>(random() % 8));
        expectRefused(path, "bit flipped at byte " + std::to_string(at));
    }
    // The header's page size.
    const std::string header = copy("header.db", bytes.size());
    flipBit(header, 16, 3);
    expectRefused(header, "the page size flipped");
}

TEST(Failure, AnArtefactTruncatedOrFlippedFailsTheJobThatNeedsItNamingItAndTheRestServes) {
    ServerConfig config;
    config.slots = 1;
    TestServer server(config);
    Client c(server.port());
    const std::string a =
        c.submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "porosity": 0.25, "seed": 11})"));
    const std::string b =
        c.submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "porosity": 0.25, "seed": 12})"));
    ASSERT_EQ(c.waitFinal(a), v1::JOB_STATE_SUCCEEDED);
    ASSERT_EQ(c.waitFinal(b), v1::JOB_STATE_SUCCEEDED);
    const std::string truncated = artefactPath(server.dbPath(), a, "world");
    const std::string flipped = artefactPath(server.dbPath(), b, "world");
    ASSERT_FALSE(truncated.empty());
    ASSERT_FALSE(flipped.empty());
    std::filesystem::resize_file(truncated, std::filesystem::file_size(truncated) / 2);
    flipBit(flipped, std::filesystem::file_size(flipped) / 2, 5);
    const std::string growA = c.submitOk(growthOfJob(a));
    const std::string growB = c.submitOk(growthOfJob(b));
    const std::string other =
        c.submitOk(specimenSpec(R"({"box_m": [0.02, 0.02], "porosity": 0.25, "seed": 13})"));
    EXPECT_EQ(c.waitFinal(growA), v1::JOB_STATE_FAILED);
    EXPECT_EQ(c.waitFinal(growB), v1::JOB_STATE_FAILED);
    const std::string errorA = c.get(growA).error(), errorB = c.get(growB).error();
    EXPECT_NE(errorA.find(truncated), std::string::npos) << errorA;
    EXPECT_NE(errorA.find("truncated"), std::string::npos) << errorA;
    EXPECT_NE(errorB.find(flipped), std::string::npos) << errorB;
    EXPECT_NE(errorB.find("does not match its hash"), std::string::npos) << errorB;
    // The rest still serves: another job runs, the damaged jobs' records and results read.
    EXPECT_EQ(c.waitFinal(other), v1::JOB_STATE_SUCCEEDED);
    EXPECT_EQ(c.get(a).state(), v1::JOB_STATE_SUCCEEDED);
    EXPECT_FALSE(c.result(a).metrics().empty());
    EXPECT_EQ(c.list({}).size(), 5u);
    EXPECT_EQ(integrityCheck(server.dbPath()), "ok");
}

TEST(Failure, AJobWhoseCheckpointIsFlippedStartsOverAndEndsAsAnUninterruptedRun) {
    TempDir dir;
    const std::string db = dir.file("lab.db");
    const auto args = childArgs(db, "20000");
    std::string growth;
    {
        ChildServer first(args);
        ASSERT_GT(first.port(), 0) << first.banner();
        Client c(first.port());
        growth = c.submitOk(growthSpec());
        ASSERT_TRUE(waitFor([&] { return !artefactPath(db, growth, "ckpt-world").empty(); }));
        ASSERT_TRUE(WIFSIGNALED(first.signalAndWait(SIGKILL)));
    }
    const std::string checkpoint = artefactPath(db, growth, "ckpt-world");
    flipBit(checkpoint, std::filesystem::file_size(checkpoint) / 3, 2);
    ChildServer second(args);
    ASSERT_GT(second.port(), 0) << second.banner();
    Client c(second.port());
    ASSERT_EQ(c.waitFinal(growth), v1::JOB_STATE_SUCCEEDED) << c.get(growth).error();
    const auto resumed = metricsOf(c, growth);
    const std::string log = second.drain();
    EXPECT_NE(log.find(checkpoint), std::string::npos) << "the log names the file:\n" << log;
    EXPECT_NE(log.find("not used"), std::string::npos) << log;
    EXPECT_EQ(resumed.at("resumed_from_step"), 0.0) << "it started over";
    expectSameAsUninterrupted(resumed, 20000);
}

TEST(Failure, AFullDiskFailsTheAttemptThatWritesAndTheJobResumesOnceSpaceReturns) {
    TempDir dir;
    const std::string db = dir.file("lab.db");
    ChildServer server(childArgs(db, "10000"));
    ASSERT_GT(server.port(), 0) << server.banner();
    Client c(server.port());
    const std::string growth = c.submitOk(growthSpec());
    ASSERT_TRUE(waitFor([&] { return !artefactPath(db, growth, "ckpt-world").empty(); }));
    // The disk is full: no file of the server may be written past its first KiB.
    rlimit full{1024, RLIM_INFINITY}, before{};
    ASSERT_EQ(::prlimit(server.pid(), RLIMIT_FSIZE, &full, &before), 0);
    std::string reason;
    const bool refused = watchUntil(c, growth, [&](const v1::JobEvent& e) {
        if (!e.has_job() || e.job().state() != v1::JOB_STATE_QUEUED) return false;
        reason = e.job().error();
        return reason.find("waiting for storage") != std::string::npos;
    });
    EXPECT_TRUE(refused) << "the attempt that could not write went back to the queue";
    EXPECT_NE(reason.find("File too large"), std::string::npos) << reason;
    // The rest still serves and the database is sound while the disk is full.
    EXPECT_EQ(c.get(growth).id(), growth);
    EXPECT_EQ(c.list({}).size(), 2u);
    EXPECT_EQ(integrityCheck(db), "ok");
    // Space returns: the job resumes from its checkpoint and ends as an uninterrupted run.
    ASSERT_EQ(::prlimit(server.pid(), RLIMIT_FSIZE, &before, nullptr), 0);
    ASSERT_EQ(c.waitFinal(growth), v1::JOB_STATE_SUCCEEDED) << c.get(growth).error();
    const auto resumed = metricsOf(c, growth);
    EXPECT_GT(resumed.at("resumed_from_step"), 0.0);
    EXPECT_EQ(integrityCheck(db), "ok");
    // The attempts the database could record (those that began or ended while it was full
    // could not be), each closed, the last one finished.
    const auto attempts = attemptRows(db, growth);
    ASSERT_FALSE(attempts.empty());
    int storage = 0;
    for (std::size_t k = 0; k < attempts.size(); ++k) {
        EXPECT_EQ(attempts[k][0], std::to_string(k + 1)) << "numbered without gaps";
        EXPECT_EQ(attempts[k][2], "1") << "attempt " << k + 1 << " is closed";
        storage += attempts[k][1] == "storage";
    }
    EXPECT_EQ(attempts.back()[1], "finished");
    EXPECT_NE(server.drain().find("re-queued, retried in"), std::string::npos);
    EXPECT_EQ(c.get(growth).attempts(), static_cast<int>(attempts.size()));
    expectSameAsUninterrupted(resumed, 10000);
    std::printf("full disk: %zu attempts recorded (%d ended 'storage'), resumed from step %.0f\n",
                attempts.size(), storage, resumed.at("resumed_from_step"));
}

}  // namespace
}  // namespace rhizo::server::testing
