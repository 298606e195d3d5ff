// rhizod: the rhizo simulation service. Flags (or a config file of the same names, --config),
// wiring, and signals: SIGINT/SIGTERM stop it cleanly (running jobs are checkpointed where they
// can be and re-queued, never lost).
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "server/rhizo_server.hpp"

namespace {

void addFlags(CLI::App& app, rhizo::server::ServerConfig& c) {
    app.set_config("--config", "", "read flags from this file (INI/TOML: name = value)");
    app.add_option("--listen", c.listen, "address to listen on")->capture_default_str();
    app.add_option("--db", c.db, "SQLite results database (local disk)")->capture_default_str();
    app.add_option("--artefacts", c.artefactDir,
                   "directory of checkpoint files (default: <db>.artefacts)");
    app.add_option("--slots", c.slots, "jobs run at once")
        ->capture_default_str()
        ->check(CLI::Range(1, 256));
    app.add_option("--threads-per-job", c.threadsPerJob, "threads of each job (0 = cores / slots)")
        ->capture_default_str()
        ->check(CLI::Range(0, 1024));
    app.add_option("--max-particles", c.limits.maxParticles, "largest scene accepted")
        ->capture_default_str();
    app.add_option("--max-steps", c.limits.maxSteps, "largest step budget accepted")
        ->capture_default_str();
    app.add_option("--max-series-points", c.limits.maxSeriesPoints, "points kept per series")
        ->capture_default_str();
    app.add_option("--max-queued-jobs", c.limits.maxQueuedJobs, "jobs waiting at most")
        ->capture_default_str();
    app.add_option("--tls-cert", c.tlsCert, "PEM certificate (with --tls-key)");
    app.add_option("--tls-key", c.tlsKey, "PEM private key (with --tls-cert)");
    app.add_option(
        "--token-file", c.tokenFile,
        "token file: one bare token, or lines 'name token' / 'name token admin'; every call "
        "sends 'authorization: Bearer <token>'");
    app.add_option("--checkpoint-every-s", c.checkpointEverySeconds,
                   "checkpoint interval [s] of long jobs")
        ->capture_default_str();
    app.add_option("--checkpoint-every-steps", c.checkpointEverySteps,
                   "checkpoint interval [steps] (0 = by wall time only)")
        ->capture_default_str();
    app.add_option("--progress-interval-ms", c.progressIntervalMs,
                   "minimum interval between progress samples of a job [ms]")
        ->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"rhizod: the rhizo simulation service (gRPC rhizo.v1.Simulations)"};
    rhizo::server::ServerConfig config;
    addFlags(app, config);
    app.set_version_flag("--version", std::string("rhizod ") + RHIZO_MODEL_VERSION);
    CLI11_PARSE(app, argc, argv);

    // Block the stop signals before any thread starts, then wait for one on this thread.
    sigset_t stops;
    sigemptyset(&stops);
    sigaddset(&stops, SIGINT);
    sigaddset(&stops, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stops, nullptr);
    // A file-size limit (ulimit -f) fails the write (EFBIG) like a full disk, instead of killing
    // the server: the job that wrote is re-queued (server/jobs/executor.hpp).
    std::signal(SIGXFSZ, SIG_IGN);

    auto server = rhizo::server::RhizoServer::start(config);
    if (!server) {
        std::fprintf(stderr, "rhizod: %s\n", server.status().message().c_str());
        return 1;
    }
    std::printf("%s\n", (*server)->banner().c_str());
    std::fflush(stdout);
    int signal = 0;
    sigwait(&stops, &signal);
    std::printf("rhizod: %s received, stopping (running jobs are re-queued)\n",
                signal == SIGINT ? "SIGINT" : "SIGTERM");
    std::fflush(stdout);
    (*server)->stop();
    server.value().reset();
    std::printf("rhizod: stopped\n");
    std::fflush(stdout);
    // An abandoned specimen preparation (see server/run/runners.hpp) may still be computing on a
    // detached thread: leave without running static destructors under it.
    std::_Exit(0);
}
