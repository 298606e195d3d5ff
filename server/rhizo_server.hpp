#pragma once
/// rhizod assembled: the store, scheduler, executor with the core's runners, and the gRPC
/// server (health checking and reflection on). Used by main.cpp and by the service tests.
/// Thread-safety: start/stop from one thread.

#include <memory>
#include <string>

#include "core/base/status.hpp"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

struct ServerConfig {
    std::string listen = "127.0.0.1:50051";
    std::string db = "./rhizo.db";
    std::string artefactDir;  ///< empty = "<db>.artefacts" beside the database
    int slots = 1;
    int threadsPerJob = 0;  ///< 0 = every core / slots
    Limits limits;
    std::string tlsCert, tlsKey;  ///< PEM files; both or neither
    std::string tokenFile;  ///< users and tokens (server/rpc/users.hpp); empty = no authentication
    double checkpointEverySeconds = 30.0;
    std::int64_t checkpointEverySteps = 0;
    int progressIntervalMs = 100;  ///< minimum interval of progress samples per job [ms]
    int maxMessageBytes = 4 << 20;
};

class RhizoServer {
  public:
    static Result<std::unique_ptr<RhizoServer>> start(const ServerConfig& config);
    ~RhizoServer();
    int port() const noexcept;
    /// A one-line summary: where it listens, the database, slots and threads.
    std::string banner() const;
    /// Re-queues running jobs (checkpointed where they can be), ends streams, stops gRPC.
    void stop();

    struct Parts;

  private:
    explicit RhizoServer(std::unique_ptr<Parts> parts);
    std::unique_ptr<Parts> parts_;
};

}  // namespace rhizo::server
