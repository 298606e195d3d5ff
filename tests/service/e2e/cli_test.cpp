// The `rhizo` command line as a new user meets it: the real binary (popen) against a real rhizod
// child process on 127.0.0.1:0 with a temporary database; stdout, stderr and the exit code.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/cli_harness.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

/// One rhizod for this file's tests, with a finished specimen (labelled) and a finished sweep.
struct Lab {
    TempDir dir;
    std::unique_ptr<ChildServer> server;
    std::string cli, specimen, sweep;

    Lab() {
        server = std::make_unique<ChildServer>(std::vector<std::string>{
            "--listen", "127.0.0.1:0", "--db", dir.file("lab.db"), "--slots", "2"});
        cli = std::string(RHIZO_CLI_PATH) + " --server 127.0.0.1:" + std::to_string(server->port());
        Client c(server->port());
        v1::SubmitJobResponse resp;
        EXPECT_TRUE(c.submit(specimenSpec(kFastSpecimen), &resp, "", {{"who", "cli"}}).ok());
        specimen = resp.job().id();
        sweep = c.submitOk(
            parseSpec(R"({"sweep": {"base": {"specimen": )" + std::string(kFastSpecimen) +
                      R"(}, "axes": [{"field": "specimen.seed", "values": [4, 5]}]}})"));
        EXPECT_EQ(c.waitFinal(specimen), v1::JOB_STATE_SUCCEEDED);
        EXPECT_EQ(c.waitFinal(sweep), v1::JOB_STATE_SUCCEEDED);
    }
    std::string file(const std::string& name, const std::string& text) const {
        const std::string path = dir.file(name);
        std::ofstream(path) << text;
        return path;
    }
};

Lab& lab() {
    static Lab l;
    return l;
}

const std::regex kIsoTime("[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}Z");

TEST(Cli, ListHasAHeaderTimesAndLabelsInEveryFormat) {
    ASSERT_GT(lab().server->port(), 0) << lab().server->banner();
    const CliRun table = runCommand(lab().cli + " list");
    ASSERT_EQ(table.code, 0) << table.err;
    const auto rows = textLines(table.out);
    ASSERT_GE(rows.size(), 2u) << table.out;
    EXPECT_EQ(rows[0].rfind("ID", 0), 0u) << rows[0];
    EXPECT_NE(rows[0].find("CREATED (UTC)"), std::string::npos) << rows[0];
    bool seen = false;
    for (const auto& row : rows) {
        if (row.rfind(lab().specimen + " ", 0) != 0) continue;
        seen = true;
        EXPECT_TRUE(std::regex_search(row, kIsoTime)) << row;
        EXPECT_NE(row.find("who=cli"), std::string::npos) << row;
    }
    EXPECT_TRUE(seen) << table.out;

    const CliRun json = runCommand(lab().cli + " list -o json");
    ASSERT_EQ(json.code, 0) << json.err;
    v1::ListJobsResponse parsed;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(json.out, &parsed).ok()) << json.out;
    ASSERT_GE(parsed.jobs_size(), 4);  // the specimen, the sweep and its two children
    EXPECT_EQ(parsed.jobs(0).id(), lab().specimen);

    const CliRun csv = runCommand(lab().cli + " list --output csv --kind specimen");
    ASSERT_EQ(csv.code, 0) << csv.err;
    const auto csvRows = textLines(csv.out);
    ASSERT_EQ(csvRows.size(), 4u) << csv.out;  // header, the specimen, the sweep's two children
    EXPECT_EQ(csvRows[0].rfind("id,kind,state,parent_id,input_ids,created_at,", 0), 0u);
    EXPECT_EQ(csvRows[1].rfind(lab().specimen + ",SPECIMEN,SUCCEEDED,", 0), 0u) << csvRows[1];
    EXPECT_NE(csvRows[1].find(",who=cli,"), std::string::npos) << csvRows[1];
}

TEST(Cli, GetAndResultPrintJsonAndCsv) {
    const CliRun got = runCommand(lab().cli + " get -o json " + lab().specimen);
    ASSERT_EQ(got.code, 0) << got.err;
    v1::Job job;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(got.out, &job).ok()) << got.out;
    EXPECT_EQ(job.id(), lab().specimen);
    const CliRun gotTable = runCommand(lab().cli + " get -o table " + lab().specimen);
    ASSERT_EQ(gotTable.code, 0) << gotTable.err;
    EXPECT_NE(gotTable.out.find("state          SUCCEEDED"), std::string::npos) << gotTable.out;
    EXPECT_TRUE(std::regex_search(gotTable.out, kIsoTime)) << gotTable.out;

    const CliRun result = runCommand(lab().cli + " result -o json " + lab().specimen);
    ASSERT_EQ(result.code, 0) << result.err;
    v1::JobResult parsed;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(result.out, &parsed).ok());
    const CliRun csv = runCommand(lab().cli + " result -o csv " + lab().specimen);
    ASSERT_EQ(csv.code, 0) << csv.err;
    const auto rows = textLines(csv.out);
    ASSERT_EQ(rows.size(), static_cast<std::size_t>(parsed.metrics_size()) + 1) << csv.out;
    EXPECT_EQ(rows[0], "name,value,unit");
    for (int k = 0; k < parsed.metrics_size(); ++k) {
        const auto& m = parsed.metrics(k);
        const std::string& row = rows[static_cast<std::size_t>(k) + 1];
        EXPECT_EQ(row.rfind(m.name() + ",", 0), 0u) << row;
        const auto comma = row.find(',');
        EXPECT_EQ(std::stod(row.substr(comma + 1)), m.value()) << row;  // %.17g: exact
    }
}

TEST(Cli, SeriesCsvWritesOneTableAndNamesTheChoices) {
    const CliRun mixed = runCommand(lab().cli + " series -o csv " + lab().sweep);
    EXPECT_EQ(mixed.code, 2) << mixed.out;
    EXPECT_TRUE(mixed.out.empty()) << mixed.out;
    EXPECT_NE(mixed.err.find("--name"), std::string::npos) << mixed.err;
    EXPECT_NE(mixed.err.find("metric:porosity"), std::string::npos) << mixed.err;
    EXPECT_NE(mixed.err.find("metric:particles"), std::string::npos) << mixed.err;

    const CliRun one =
        runCommand(lab().cli + " series " + lab().sweep + " --csv --name metric:porosity");
    ASSERT_EQ(one.code, 0) << one.err;
    const auto rows = textLines(one.out);
    ASSERT_EQ(rows.size(), 3u) << one.out;  // header and one row per child
    EXPECT_EQ(rows[0].rfind("child_job", 0), 0u) << rows[0];
    for (std::size_t k = 1; k < rows.size(); ++k) {
        EXPECT_TRUE(std::regex_match(rows[k], std::regex("[0-9]+,0\\.2[0-9]*"))) << rows[k];
    }
    const CliRun table = runCommand(lab().cli + " series " + lab().sweep);
    ASSERT_EQ(table.code, 0) << table.err;
    EXPECT_NE(table.out.find("metric:porosity (2 points)"), std::string::npos) << table.out;
}

TEST(Cli, FailuresPrintTheCodeByNameAndExitByKind) {
    const CliRun missing = runCommand(lab().cli + " result j-999");
    EXPECT_EQ(missing.code, 4);
    EXPECT_NE(missing.err.find("rhizo: NOT_FOUND: no job 'j-999'"), std::string::npos)
        << missing.err;
    const std::string bad = lab().file("bad.json", R"({"specimen": {"porosity": 2.0}})");
    const CliRun invalid = runCommand(lab().cli + " submit " + bad);
    EXPECT_EQ(invalid.code, 3) << invalid.out;
    EXPECT_NE(invalid.err.find("rhizo: INVALID_ARGUMENT: specimen.porosity"), std::string::npos)
        << invalid.err;
    const CliRun help = runCommand(lab().cli + " --help");
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.out.find("Exit codes:"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("4  not found"), std::string::npos) << help.out;
    const CliRun noId = runCommand(lab().cli + " get");
    EXPECT_EQ(noId.code, 2) << noId.err;
}

TEST(Cli, MistakesGetASuggestionOrTheReason) {
    const CliRun typo = runCommand(lab().cli + " sumbit spec.json");
    EXPECT_EQ(typo.code, 2);
    EXPECT_NE(typo.err.find("unknown command 'sumbit'; did you mean 'submit'?"), std::string::npos)
        << typo.err;
    const std::string misspelt =
        lab().file("misspelt.json", R"({"growth": {"specimen": {"spec": {"box_m": [0.02, 0.02]}},
                             "roots": [{"diametre_m": 0.003}]}})");
    const CliRun field = runCommand(lab().cli + " submit " + misspelt);
    EXPECT_EQ(field.code, 3);
    EXPECT_NE(field.err.find("growth.roots[0].diametre_m"), std::string::npos) << field.err;
    EXPECT_NE(field.err.find("did you mean 'diameter_m'?"), std::string::npos) << field.err;
    const std::string broken =
        lab().file("broken.json", "{\"specimen\": {\n  \"porosity\" 0.25}}\n");
    const CliRun syntax = runCommand(lab().cli + " submit " + broken);
    EXPECT_EQ(syntax.code, 3);
    // Line 2, at the number where the ':' should be (nlohmann counts to the token's end).
    EXPECT_TRUE(std::regex_search(syntax.err, std::regex("broken\\.json:2:1[4-8]: syntax error")))
        << syntax.err;
    const CliRun absent = runCommand(lab().cli + " submit " + lab().dir.file("nosuch.json"));
    EXPECT_EQ(absent.code, 3);
    EXPECT_NE(absent.err.find("cannot read " + lab().dir.file("nosuch.json") +
                              ": No such file or directory"),
              std::string::npos)
        << absent.err;
}

TEST(Cli, AnUnreadableTokenFileIsAnErrorAndBothBinariesHaveAVersion) {
    const std::string token = lab().dir.file("no-token");
    const CliRun noToken = runCommand(lab().cli + " --token-file " + token + " health");
    EXPECT_EQ(noToken.code, 6) << noToken.out;
    EXPECT_NE(noToken.err.find("cannot read --token-file " + token + ": No such file"),
              std::string::npos)
        << noToken.err;
    const CliRun version = runCommand(std::string(RHIZO_CLI_PATH) + " --version");
    EXPECT_EQ(version.code, 0) << version.err;
    EXPECT_TRUE(std::regex_match(version.out, std::regex("rhizo rhizo-[0-9.]+\n"))) << version.out;
    const CliRun serverVersion = runCommand(std::string(RHIZOD_PATH) + " --version");
    EXPECT_EQ(serverVersion.code, 0) << serverVersion.err;
    EXPECT_TRUE(std::regex_match(serverVersion.out, std::regex("rhizod rhizo-[0-9.]+\n")))
        << serverVersion.out;
}

TEST(Cli, TrajectoryOfAJobWithoutRootsIsNotFound) {
    const CliRun r = runCommand(lab().cli + " trajectory --csv " + lab().specimen);
    EXPECT_EQ(r.code, 4);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find("NOT_FOUND: job " + lab().specimen +
                         " (SPECIMEN, SUCCEEDED) has no "
                         "root trajectories"),
              std::string::npos)
        << r.err;
}

TEST(Cli, CancelPrintsTheStateAfterTheCancelAndTheDependents) {
    Client c(lab().server->port());
    v1::JobSpec pullout;
    *pullout.mutable_pullout()->mutable_growth()->mutable_spec() =
        growthSpec(0.003, 0.02).growth();  // far longer than the test waits
    const std::string pull = c.submitOk(pullout);
    ASSERT_EQ(c.get(pull).input_ids_size(), 1);
    const std::string growth = c.get(pull).input_ids(0);
    for (int k = 0; k < 600 && c.get(growth).state() != v1::JOB_STATE_RUNNING; ++k) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ASSERT_EQ(c.get(growth).state(), v1::JOB_STATE_RUNNING);
    const CliRun r = runCommand(lab().cli + " cancel " + growth);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rows = textLines(r.out);
    ASSERT_EQ(rows.size(), 2u) << r.out;
    EXPECT_EQ(rows[0], growth + " CANCELLED");
    EXPECT_EQ(rows[1], "cancelled with it: " + pull + " (PULLOUT)");
    EXPECT_EQ(c.get(pull).state(), v1::JOB_STATE_CANCELLED);
}

/// A port on 127.0.0.1 that listens (the kernel completes the TCP handshake) but never speaks.
struct SilentListener {
    int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    int port = 0;
    SilentListener() {
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        socklen_t n = sizeof a;
        if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 4) != 0)
            return;
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
        port = ntohs(a.sin_port);
    }
    ~SilentListener() { ::close(fd); }
};

TEST(Cli, AServerThatIsDownOrSilentIsUnavailableWithinTheConnectTimeout) {
    int closedPort = 0;
    {
        SilentListener s;  // closed at the end of the block: nothing listens there any more
        closedPort = s.port;
    }
    const std::string down = "127.0.0.1:" + std::to_string(closedPort);
    const CliRun refused = runCommand(std::string(RHIZO_CLI_PATH) + " --server " + down + " list");
    EXPECT_EQ(refused.code, 5) << refused.out;
    EXPECT_NE(refused.err.find("rhizo: UNAVAILABLE: failed to connect to " + down),
              std::string::npos)
        << refused.err;
    EXPECT_NE(refused.err.find("is rhizod running?"), std::string::npos) << refused.err;
    // A stream has no call deadline: without the connect deadline this would wait forever (the
    // test's `timeout 60` would end it with 124).
    SilentListener silent;
    ASSERT_GT(silent.port, 0);
    const CliRun hung =
        runCommand(std::string(RHIZO_CLI_PATH) + " --connect-timeout 1 --server 127.0.0.1:" +
                   std::to_string(silent.port) + " watch j-1");
    EXPECT_EQ(hung.code, 5) << hung.out;
    EXPECT_NE(hung.err.find("within 1 s"), std::string::npos) << hung.err;
}

}  // namespace
}  // namespace rhizo::server::testing
