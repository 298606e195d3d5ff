#pragma once
// The CLI's connection to rhizod: channel (plaintext or TLS), bearer token, deadlines.
#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "rhizo/v1/service.grpc.pb.h"

namespace rhizo::cli {

struct ConnectionOptions {
    std::string server = "127.0.0.1:50051";
    std::string tokenFile;  ///< file with the bearer token; or $RHIZO_TOKEN
    std::string tlsCa;      ///< PEM of the CA to trust; empty = plaintext
    double timeoutSeconds = 30.0;
};

class Connection {
  public:
    explicit Connection(const ConnectionOptions& options);
    v1::Simulations::Stub& stub() { return *stub_; }
    std::shared_ptr<grpc::Channel> channel() { return channel_; }
    /// A context with the token and, unless `stream`, the deadline.
    std::unique_ptr<grpc::ClientContext> context(bool stream = false) const;

  private:
    std::shared_ptr<grpc::Channel> channel_;
    std::unique_ptr<v1::Simulations::Stub> stub_;
    std::string token_;
    double timeout_;
};

}  // namespace rhizo::cli
