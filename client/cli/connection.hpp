#pragma once
// The CLI's connection to rhizod: channel (plaintext or TLS), bearer token, deadlines.
#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "rhizo/v1/service.grpc.pb.h"

namespace rhizo::cli {

struct ConnectionOptions {
    std::string server = "127.0.0.1:50051";
    std::string tokenFile;               ///< file with the bearer token; or $RHIZO_TOKEN
    std::string tlsCa;                   ///< PEM of the CA to trust; empty = plaintext
    double timeoutSeconds = 30.0;        ///< deadline of a unary call [s]
    double connectTimeoutSeconds = 5.0;  ///< how long to wait for the server to answer [s]
};

class Connection {
  public:
    /// The connection, or null with `*error` naming the file that cannot be read and why.
    static std::unique_ptr<Connection> open(const ConnectionOptions& options, std::string* error);
    /// Waits (at most the connect timeout) until the server answers; UNAVAILABLE naming the
    /// address when it does not.
    grpc::Status connect();
    v1::Simulations::Stub& stub() { return *stub_; }
    std::shared_ptr<grpc::Channel> channel() { return channel_; }
    const std::string& server() const { return server_; }
    double timeoutSeconds() const { return timeout_; }
    /// A context with the token and, unless `stream`, the deadline.
    std::unique_ptr<grpc::ClientContext> context(bool stream = false) const;

  private:
    Connection() = default;
    std::shared_ptr<grpc::Channel> channel_;
    std::unique_ptr<v1::Simulations::Stub> stub_;
    std::string server_;
    std::string token_;
    double timeout_ = 30.0;
    double connectTimeout_ = 5.0;
};

}  // namespace rhizo::cli
