// Attempts through a real rhizod process: a growth stopped by SIGTERM while it runs, started
// again, killed with SIGKILL while it runs, and finished by a third server has three attempt
// rows — ended "shutdown", "killed" (closed by the server that found it), "finished" — and its
// started_at is still the first start.
#include <gtest/gtest.h>

#include <thread>

#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

using namespace std::chrono_literals;

/// Waits (bounded) until the job has `count` attempt rows and the latest is open (running).
bool runningAttempt(const std::string& db, const std::string& id, int count) {
    const char* sql =
        "SELECT count(*) FROM job_attempts WHERE job_id = ?1 AND attempt = (SELECT "
        "attempts FROM jobs WHERE id = ?1 AND state = 'running') AND ended_at IS NULL";
    for (int k = 0; k < 6000; ++k) {
        if (queryInt(db, "SELECT count(*) FROM job_attempts WHERE job_id = ?", id) == count &&
            queryInt(db, sql, id) == 1) {
            return true;
        }
        std::this_thread::sleep_for(5ms);
    }
    return false;
}

/// How a job's attempt ended: its end_reason, "open" while unset, "" when there is no such row.
std::string endReason(const std::string& db, const std::string& job, int attempt) {
    sqlite3* h = nullptr;
    std::string value;
    if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
        sqlite3_stmt* st = nullptr;
        const char* sql =
            "SELECT coalesce(end_reason, 'open') FROM job_attempts WHERE job_id = ? AND "
            "attempt = ?";
        if (sqlite3_prepare_v2(h, sql, -1, &st, nullptr) == SQLITE_OK) {
            sqlite3_bind_text(st, 1, job.c_str(), -1, SQLITE_TRANSIENT);
            sqlite3_bind_int(st, 2, attempt);
            if (sqlite3_step(st) == SQLITE_ROW) {
                value = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
            }
        }
        sqlite3_finalize(st);
    }
    sqlite3_close(h);
    return value;
}

TEST(Attempts, ShutdownThenKillNineThenFinishAreThreeAttemptsOfOneJob) {
    TempDir dir;
    const std::string db = dir.file("lab.db");
    std::string id, job;
    double firstStart = 0.0;
    {
        ChildServer first(oneSlotArgs(db));
        ASSERT_GT(first.port(), 0) << first.banner();
        id = Client(first.port()).submitOk(growthSpec());  // ~120,000 steps, a few seconds
        job = numericId(id);
        ASSERT_TRUE(runningAttempt(db, job, 1));
        firstStart = Client(first.port()).get(id).started_at().seconds();
        const int status = first.signalAndWait(SIGTERM);
        ASSERT_TRUE(WIFEXITED(status));
        EXPECT_EQ(WEXITSTATUS(status), 0);
    }
    EXPECT_EQ(endReason(db, job, 1), "shutdown");
    {
        ChildServer second(oneSlotArgs(db));
        ASSERT_GT(second.port(), 0) << second.banner();
        ASSERT_TRUE(runningAttempt(db, job, 2));
        const int status = second.signalAndWait(SIGKILL);
        ASSERT_TRUE(WIFSIGNALED(status));
    }
    EXPECT_EQ(endReason(db, job, 2), "open") << "open until a server finds it";
    ChildServer third(oneSlotArgs(db));
    ASSERT_GT(third.port(), 0) << third.banner();
    Client c(third.port());
    EXPECT_EQ(c.waitFinal(id), v1::JOB_STATE_SUCCEEDED) << c.get(id).error();
    EXPECT_EQ(endReason(db, job, 2), "killed");
    EXPECT_EQ(endReason(db, job, 3), "finished");
    EXPECT_EQ(queryInt(db, "SELECT count(*) FROM job_attempts WHERE job_id = ?", job), 3);
    EXPECT_EQ(queryInt(db,
                       "SELECT count(*) FROM job_attempts WHERE job_id = ? AND host != '' AND "
                       "pid > 0 AND ended_at >= started_at",
                       job),
              3);
    const v1::Job done = c.get(id);
    EXPECT_EQ(done.attempts(), 3);
    EXPECT_EQ(done.started_at().seconds(), firstStart) << "started_at stays the first start";
    EXPECT_EQ(queryInt(db,
                       "SELECT count(*) FROM jobs j JOIN job_attempts a ON a.job_id = j.id AND "
                       "a.attempt = 1 WHERE j.id = ? AND j.started_at = a.started_at",
                       job),
              1);
}

}  // namespace
}  // namespace rhizo::server::testing
