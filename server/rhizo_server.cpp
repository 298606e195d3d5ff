#include "server/rhizo_server.hpp"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "server/jobs/executor.hpp"
#include "server/jobs/submitter.hpp"
#include "server/rpc/simulations_service.hpp"
#include "server/run/runners.hpp"
#include "server/store/artefact_files.hpp"
#include "server/store/db_lock.hpp"
#include "server/store/migrations.hpp"

#ifndef RHIZO_MODEL_VERSION
#define RHIZO_MODEL_VERSION "rhizo-dev"
#endif

namespace rhizo::server {

struct RhizoServer::Parts {
    ServerConfig config;
    std::unique_ptr<DbLock> lock;  ///< first in, last out: held while anything else lives
    std::unique_ptr<JobStore> store;
    std::unique_ptr<ArtefactFiles> files;
    std::unique_ptr<ProgressBus> bus;
    std::unique_ptr<Scheduler> scheduler;
    std::unique_ptr<Executor> executor;
    std::unique_ptr<Submitter> submitter;
    std::unique_ptr<SimulationsService> service;
    std::unique_ptr<grpc::Server> server;
    int port = 0;
    bool stopped = false;
};

namespace {

Result<std::string> readText(const std::string& path, const std::string& what) {
    std::ifstream in(path);
    if (!in) return Status(StatusCode::kNotFound, "cannot read " + what + " " + path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

Result<std::shared_ptr<grpc::ServerCredentials>> credentials(const ServerConfig& c) {
    if (c.tlsCert.empty() != c.tlsKey.empty()) {
        return invalidArgument("--tls-cert and --tls-key go together");
    }
    if (c.tlsCert.empty()) return grpc::InsecureServerCredentials();
    auto cert = readText(c.tlsCert, "TLS certificate");
    if (!cert) return cert.status();
    auto key = readText(c.tlsKey, "TLS key");
    if (!key) return key.status();
    grpc::SslServerCredentialsOptions options;
    options.pem_key_cert_pairs.push_back({*key, *cert});
    return grpc::SslServerCredentials(options);
}

/// The address a listener on `listen` got, with its real port.
std::string listenAddress(const std::string& listen, int port) {
    return listen.substr(0, listen.rfind(':')) + ":" + std::to_string(port);
}

ServerConfig normalised(ServerConfig c) {
    if (c.artefactDir.empty()) c.artefactDir = c.db + ".artefacts";
    c.slots = std::max(1, c.slots);
    if (c.threadsPerJob <= 0) {
        const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
        c.threadsPerJob = std::max(1, cores / c.slots);
    }
    return c;
}

}  // namespace

Result<std::unique_ptr<RhizoServer>> RhizoServer::start(const ServerConfig& input) {
    auto p = std::make_unique<Parts>();
    p->config = normalised(input);
    const ServerConfig& c = p->config;
    auto creds = credentials(c);
    if (!creds) return creds.status();
    Result<Users> users = c.tokenFile.empty() ? Result<Users>(Users()) : Users::load(c.tokenFile);
    if (!users) return users.status();
    // One writer per database: the lock comes before the database is opened (or migrated).
    auto lock = DbLock::acquire(c.db, c.listen);
    if (!lock) return lock.status();
    p->lock = std::move(*lock);
    auto store = JobStore::open(c.db);
    if (!store) return store.status();
    p->store = std::move(*store);
    p->files = std::make_unique<ArtefactFiles>(c.artefactDir);
    RHIZO_RETURN_IF_ERROR(p->files->prepare());
    p->bus = std::make_unique<ProgressBus>(std::chrono::milliseconds(c.progressIntervalMs));
    p->scheduler = std::make_unique<Scheduler>(*p->store, *p->bus);
    RHIZO_RETURN_IF_ERROR(p->scheduler->recover());
    p->executor = std::make_unique<Executor>(
        *p->scheduler, *p->bus, *p->store, *p->files,
        ExecutorConfig{c.slots, c.threadsPerJob, c.checkpointEverySteps, c.checkpointEverySeconds});
    p->executor->addRunner(JobKind::kSpecimen, makeSpecimenRunner());
    p->executor->addRunner(JobKind::kGrowth, makeGrowthRunner(c.limits));
    p->executor->addRunner(JobKind::kPullout, makePulloutRunner(c.limits));
    p->executor->addRunner(JobKind::kShear, makeShearRunner(c.limits));
    p->executor->addRunner(JobKind::kSweep, makeSweepRunner());
    p->submitter = std::make_unique<Submitter>(*p->store, *p->scheduler, c.limits,
                                               RHIZO_MODEL_VERSION, c.threadsPerJob);
    p->service = std::make_unique<SimulationsService>(
        ServiceDeps{*p->store, *p->scheduler, *p->submitter, std::move(*users), *p->files});

    grpc::EnableDefaultHealthCheckService(true);
    grpc::reflection::InitProtoReflectionServerBuilderPlugin();
    grpc::ServerBuilder builder;
    builder.AddListeningPort(c.listen, *creds, &p->port);
    builder.SetMaxReceiveMessageSize(c.maxMessageBytes);
    builder.RegisterService(p->service.get());
    p->server = builder.BuildAndStart();
    if (!p->server || p->port == 0) {
        return Status(StatusCode::kFailedPrecondition, "cannot listen on " + c.listen);
    }
    p->lock->describe(listenAddress(c.listen, p->port));
    p->executor->start();
    return std::unique_ptr<RhizoServer>(new RhizoServer(std::move(p)));
}

RhizoServer::RhizoServer(std::unique_ptr<Parts> parts) : parts_(std::move(parts)) {}

RhizoServer::~RhizoServer() { stop(); }

int RhizoServer::port() const noexcept { return parts_->port; }

std::string RhizoServer::banner() const {
    const ServerConfig& c = parts_->config;
    return "rhizod " RHIZO_MODEL_VERSION ": listening on " + listenAddress(c.listen, parts_->port) +
           (c.tlsCert.empty() ? " (plaintext)" : " (TLS)") +
           (c.tokenFile.empty() ? "" : ", bearer token required (token file " + c.tokenFile + ")") +
           "; database " + c.db + " (schema v" + std::to_string(latestSchemaVersion()) +
           "); artefacts " + c.artefactDir + "; " + std::to_string(c.slots) + " slot(s) x " +
           std::to_string(c.threadsPerJob) + " thread(s)";
}

void RhizoServer::stop() {
    if (!parts_ || parts_->stopped) return;
    parts_->stopped = true;
    parts_->executor->stop();  // running jobs checkpoint and go back to QUEUED
    parts_->bus->closeAll();
    parts_->server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
    parts_->server->Wait();
}

}  // namespace rhizo::server
