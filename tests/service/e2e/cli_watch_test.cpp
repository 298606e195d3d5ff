// `rhizo watch` piped: one JSON event per line, the inputs it waits on rolled in, a stream cut
// by a server restart reconnected, and Ctrl-C that stops the watch and not the job. The real
// binary against a real rhizod child process on 127.0.0.1 with a temporary database.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/cli_harness.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> serverArgs(const std::string& listen, const std::string& db) {
    return {"--listen", listen, "--db", db, "--slots", "2", "--threads-per-job", "1"};
}

/// `rhizo <args>` as a child process with stdout to `out`; its pid.
pid_t spawnCli(const std::vector<std::string>& args, const std::string& out) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        ::dup2(fd, 1);
        std::vector<char*> argv;
        static std::string path = RHIZO_CLI_PATH;
        argv.push_back(path.data());
        std::vector<std::string> copy = args;
        for (auto& a : copy) argv.push_back(a.data());
        argv.push_back(nullptr);
        ::execv(path.c_str(), argv.data());
        ::_exit(127);
    }
    return pid;
}

/// Waits (at most `seconds`) for the child's exit; its exit code, or -1.
int waitExit(pid_t pid, int seconds = 60) {
    for (int k = 0; k < seconds * 100; ++k) {
        int status = 0;
        if (::waitpid(pid, &status, WNOHANG) == pid)
            return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        std::this_thread::sleep_for(10ms);
    }
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return -1;
}

/// Waits (at most 20 s) until `file` has a complete line.
bool waitForLine(const std::string& file) {
    for (int k = 0; k < 2000; ++k) {
        if (readAllText(file).find('\n') != std::string::npos) return true;
        std::this_thread::sleep_for(10ms);
    }
    return false;
}

std::vector<nlohmann::json> events(const std::string& text) {
    std::vector<nlohmann::json> out;
    for (const auto& line : textLines(text)) {
        auto e = nlohmann::json::parse(line, nullptr, false);
        EXPECT_FALSE(e.is_discarded()) << "not JSON: " << line;
        if (!e.is_discarded()) out.push_back(e);
    }
    return out;
}

TEST(CliWatch, PipedItIsOneJsonEventPerLineWithTheInputsItWaitsOn) {
    TempDir dir;
    ChildServer server(serverArgs("127.0.0.1:0", dir.file("lab.db")));
    ASSERT_GT(server.port(), 0) << server.banner();
    Client c(server.port());
    const std::string growth = c.submitOk(growthSpec());  // its specimen is a job of its own
    const std::string specimen = c.get(growth).input_ids(0);
    const CliRun watched = runCli(std::string(RHIZO_CLI_PATH) +
                                  " --server 127.0.0.1:" + std::to_string(server.port()) +
                                  " watch " + growth + " --refresh 0.2");
    EXPECT_EQ(watched.code, 0) << watched.err;
    const auto all = events(watched.out);
    ASSERT_FALSE(all.empty());
    std::set<std::string> ids;
    int progress = 0;
    for (const auto& e : all) {
        ASSERT_TRUE(e.contains("job_id")) << e.dump();
        ids.insert(e["job_id"].get<std::string>());
        progress += e.contains("progress") ? 1 : 0;
    }
    EXPECT_TRUE(ids.count(specimen)) << "the running input is followed too:\n" << watched.out;
    EXPECT_GT(progress, 0);
    const auto& last = all.back();
    EXPECT_EQ(last["job_id"], growth);
    EXPECT_EQ(last["job"]["state"], "JOB_STATE_SUCCEEDED") << last.dump();
}

TEST(CliWatch, ASweepsChildrenAreRolledUpIntoItsWatch) {
    TempDir dir;
    ChildServer server(serverArgs("127.0.0.1:0", dir.file("lab.db")));
    ASSERT_GT(server.port(), 0) << server.banner();
    const std::string sweep =
        Client(server.port())
            .submitOk(parseSpec(R"({"sweep": {"base": {"specimen": )" + std::string(kFastSpecimen) +
                                R"(}, "axes": [{"field": "specimen.seed",
                                                      "values": [6, 7]}]}})"));
    const CliRun watched = runCli(std::string(RHIZO_CLI_PATH) + " --server 127.0.0.1:" +
                                  std::to_string(server.port()) + " watch " + sweep + " -o json");
    EXPECT_EQ(watched.code, 0) << watched.err;
    const auto all = events(watched.out);
    ASSERT_FALSE(all.empty());
    nlohmann::json lastCount, lastState;
    for (const auto& e : all) {
        if (e.contains("children")) lastCount = e["children"];
        if (e["job_id"] == sweep && e.contains("job")) lastState = e["job"]["state"];
    }
    ASSERT_FALSE(lastCount.is_null()) << watched.out;
    EXPECT_EQ(lastCount["total"], 2);
    EXPECT_EQ(lastCount["succeeded"], 2) << "the sweep runs once its children succeeded";
    EXPECT_EQ(lastState, "JOB_STATE_SUCCEEDED") << watched.out;
}

TEST(CliWatch, AStreamCutByAServerRestartReconnectsAndSeesTheEnd) {
    TempDir dir;
    const std::string db = dir.file("lab.db");
    auto first = std::make_unique<ChildServer>(serverArgs("127.0.0.1:0", db));
    const int port = first->port();
    ASSERT_GT(port, 0) << first->banner();
    const std::string growth = Client(port).submitOk(growthSpec(0.003, 0.006, kFastSpecimen));
    const std::string out = dir.file("watch.jsonl");
    const pid_t cli = spawnCli(
        {"--server", "127.0.0.1:" + std::to_string(port), "watch", growth, "-o", "json"}, out);
    ASSERT_TRUE(waitForLine(out));  // connected: the job's state came
    ASSERT_TRUE(WIFSIGNALED(first->signalAndWait(SIGKILL)));
    first.reset();
    ChildServer second(serverArgs("127.0.0.1:" + std::to_string(port), db));
    ASSERT_EQ(second.port(), port) << second.banner();
    EXPECT_EQ(waitExit(cli), 0) << readAllText(out);
    const auto all = events(readAllText(out));
    ASSERT_FALSE(all.empty());
    bool reconnected = false;
    for (const auto& e : all)
        reconnected =
            reconnected || (e.contains("note") &&
                            e["note"].get<std::string>().find("reconnecting") != std::string::npos);
    EXPECT_TRUE(reconnected) << readAllText(out);
    EXPECT_EQ(all.back()["job"]["state"], "JOB_STATE_SUCCEEDED") << all.back().dump();
}

TEST(CliWatch, CtrlCStopsTheWatchAndNotTheJob) {
    TempDir dir;
    ChildServer server(serverArgs("127.0.0.1:0", dir.file("lab.db")));
    ASSERT_GT(server.port(), 0) << server.banner();
    Client c(server.port());
    const std::string growth = c.submitOk(growthSpec());
    const std::string out = dir.file("watch.jsonl");
    const pid_t cli =
        spawnCli({"--server", "127.0.0.1:" + std::to_string(server.port()), "watch", growth}, out);
    ASSERT_TRUE(waitForLine(out));
    ::kill(cli, SIGINT);
    EXPECT_EQ(waitExit(cli), 130);
    const v1::JobState state = c.get(growth).state();
    EXPECT_TRUE(state == v1::JOB_STATE_RUNNING || state == v1::JOB_STATE_QUEUED ||
                state == v1::JOB_STATE_SUCCEEDED)
        << v1::JobState_Name(state);
    (void)c.cancel(growth);
}

}  // namespace
}  // namespace rhizo::server::testing
