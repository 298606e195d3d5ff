#include "client/cli/connection.hpp"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace rhizo::cli {

namespace {
std::string readTrimmed(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) {
        text.pop_back();
    }
    return text;
}
}  // namespace

Connection::Connection(const ConnectionOptions& o) : timeout_(o.timeoutSeconds) {
    std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
    if (!o.tlsCa.empty()) {
        grpc::SslCredentialsOptions ssl;
        ssl.pem_root_certs = readTrimmed(o.tlsCa);
        creds = grpc::SslCredentials(ssl);
    }
    channel_ = grpc::CreateChannel(o.server, creds);
    stub_ = v1::Simulations::NewStub(channel_);
    if (!o.tokenFile.empty()) {
        token_ = readTrimmed(o.tokenFile);
    } else if (const char* env = std::getenv("RHIZO_TOKEN")) {
        token_ = env;
    }
}

std::unique_ptr<grpc::ClientContext> Connection::context(bool stream) const {
    auto ctx = std::make_unique<grpc::ClientContext>();
    if (!token_.empty()) ctx->AddMetadata("authorization", "Bearer " + token_);
    if (!stream) {
        ctx->set_deadline(std::chrono::system_clock::now() +
                          std::chrono::milliseconds(static_cast<long>(timeout_ * 1000)));
    }
    return ctx;
}

}  // namespace rhizo::cli
