// One writer per database: a second rhizod on a database another one serves exits non-zero
// before touching it, naming the holder's PID and address; a read-only sqlite3 reader is still
// welcome; after kill -9 of the holder the kernel has released the lock and a new rhizod starts.
#include <gtest/gtest.h>

#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

TEST(DbLock, ASecondDaemonOnTheSameDatabaseExitsNamingTheHoldersPidAndAddress) {
    TempDir dir;
    const std::string db = dir.file("lab.db");
    auto first = std::make_unique<ChildServer>(oneSlotArgs(db));
    ASSERT_GT(first->port(), 0) << first->banner();
    const std::string id = Client(first->port()).submitOk(specimenSpec(kFastSpecimen));
    {
        ChildServer second(oneSlotArgs(db));
        EXPECT_EQ(second.port(), 0) << "a second writer must not start: " << second.banner();
        const std::string refusal = second.banner();
        EXPECT_NE(refusal.find("refusing database " + db), std::string::npos) << refusal;
        EXPECT_NE(refusal.find("pid " + std::to_string(first->pid())), std::string::npos)
            << refusal;
        EXPECT_NE(refusal.find("serving 127.0.0.1:" + std::to_string(first->port())),
                  std::string::npos)
            << refusal;
        const int status = second.signalAndWait(0);  // it has exited by itself: reap it
        ASSERT_TRUE(WIFEXITED(status));
        EXPECT_EQ(WEXITSTATUS(status), 1);
    }
    // A read-only reader is welcome while the writer runs.
    EXPECT_EQ(queryInt(db, "SELECT count(*) FROM jobs WHERE id = ?", numericId(id)), 1);
    // An in-process server is refused the same way (the lock is per open file, not per process).
    {
        ServerConfig config;
        config.listen = "127.0.0.1:0";
        config.db = db;
        config.threadsPerJob = 1;
        auto refused = RhizoServer::start(config);
        ASSERT_FALSE(refused);
        EXPECT_NE(refused.status().message().find("pid " + std::to_string(first->pid())),
                  std::string::npos)
            << refused.status().message();
    }
    // kill -9: the kernel releases the lock; a new daemon starts and serves the same jobs.
    const int killed = first->signalAndWait(SIGKILL);
    ASSERT_TRUE(WIFSIGNALED(killed));
    first.reset();
    ChildServer next(oneSlotArgs(db));
    ASSERT_GT(next.port(), 0) << next.banner();
    EXPECT_EQ(Client(next.port()).get(id).id(), id);
}

}  // namespace
}  // namespace rhizo::server::testing
