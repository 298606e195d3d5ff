// rhizo-service-bench (a benchmark, not a test): runs rhizod as a child process and measures
//   1. SubmitJob latency (p50, p99) for tiny jobs, one client, sequential calls;
//   2. throughput of tiny jobs (submitted back to back until all are final);
//   3. the CPU time of the server's own threads while one growth job runs with 50 watchers,
//      as a fraction of the job's CPU time (the slot thread "rhizo-slot-0"), from
//      /proc/<pid>/task/*/stat.
// Usage: rhizo-service-bench [jobs=300] [watchers=50] [root length m=0.006]
// (a longer root runs the watched growth longer, so that the watchers' connection set-up weighs
// less against the steady streaming)
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace t = rhizo::server::testing;
using Clock = std::chrono::steady_clock;

namespace {

/// utime + stime [s] of every thread of `pid`, by thread name.
std::vector<std::pair<std::string, double>> threadCpu(pid_t pid) {
    std::vector<std::pair<std::string, double>> out;
    const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
    const std::string dir = "/proc/" + std::to_string(pid) + "/task";
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        std::ifstream in(entry.path() / "stat");
        std::string line;
        std::getline(in, line);
        const auto open = line.find('('), close = line.rfind(')');
        const std::string name = line.substr(open + 1, close - open - 1);
        std::istringstream rest(line.substr(close + 2));
        std::string field;
        double utime = 0, stime = 0;
        for (int k = 3; k <= 15 && rest >> field; ++k) {
            if (k == 14) utime = std::stod(field);
            if (k == 15) stime = std::stod(field);
        }
        out.emplace_back(name, (utime + stime) / tick);
    }
    return out;
}

double percentile(std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(p * (v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
    const int jobs = argc > 1 ? std::atoi(argv[1]) : 300;
    const int watchers = argc > 2 ? std::atoi(argv[2]) : 50;
    const double rootLength = argc > 3 ? std::atof(argv[3]) : 0.006;  // [m]
    rhizo::server::testing::TempDir dir;
    t::ChildServer server({"--listen", "127.0.0.1:0", "--db", dir.file("bench.db"), "--slots", "1",
                           "--threads-per-job", "1"});
    if (server.port() == 0) {
        std::fprintf(stderr, "rhizod did not start: %s\n", server.banner().c_str());
        return 1;
    }
    t::Client c(server.port());
    // 1 + 2: tiny jobs (a specimen whose step budget of 1 is spent at once: it fails in ~ms).
    std::vector<double> latency;
    std::vector<std::string> ids;
    const auto t0 = Clock::now();
    for (int k = 0; k < jobs; ++k) {
        const auto spec = t::specimenSpec(R"({"box_m": [0.02, 0.02], "max_steps": 1, "seed": )" +
                                          std::to_string(k + 1) + "}");
        const auto s0 = Clock::now();
        rhizo::v1::SubmitJobResponse resp;
        if (!c.submit(spec, &resp).ok()) return 1;
        latency.push_back(std::chrono::duration<double>(Clock::now() - s0).count());
        ids.push_back(resp.job().id());
    }
    for (const auto& id : ids) c.waitFinal(id, 600.0);
    const double all = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("submit latency: p50 %.2f ms, p99 %.2f ms (%d sequential SubmitJob calls)\n",
                1e3 * percentile(latency, 0.5), 1e3 * percentile(latency, 0.99), jobs);
    std::printf("throughput: %d tiny jobs submitted and finished in %.2f s = %.1f jobs/s\n", jobs,
                all, jobs / all);
    // 3: one growth (~3.5 s for the default 6 mm root) with `watchers` streams reading.
    const auto spec = t::growthSpec(0.003, rootLength);
    const std::string specimen =
        c.submitOk(t::specimenSpec(t::kSoilSpecimen));  // prepared first, outside the measurement
    c.waitFinal(specimen);
    auto sum = [](const auto& cpu, bool slotThreads) {
        double total = 0.0;
        for (const auto& [name, seconds] : cpu) {
            if ((name.rfind("rhizo-slot", 0) == 0) == slotThreads) total += seconds;
        }
        return total;
    };
    const auto before = threadCpu(server.pid());
    std::atomic<int> events{0};
    const std::string id = c.submitOk(spec);
    std::vector<std::thread> readers;
    for (int w = 0; w < watchers; ++w) {
        readers.emplace_back([&] { events += static_cast<int>(c.watch(id).size()); });
    }
    for (auto& r : readers) r.join();
    const auto after = threadCpu(server.pid());
    const double job = sum(after, true) - sum(before, true);
    const double service = sum(after, false) - sum(before, false);
    std::printf(
        "growth with %d watchers: job (slot thread) CPU %.2f s, server threads CPU %.3f s "
        "= %.2f %% of the job's; %d events delivered in all\n",
        watchers, job, service, 100.0 * service / job, events.load());
    return 0;
}
