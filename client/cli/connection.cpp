#include "client/cli/connection.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace rhizo::cli {

namespace {

/// The file's text without trailing blanks, or false with `*error` saying why it cannot be read.
bool readTrimmed(const std::string& path, const char* what, std::string* text, std::string* error) {
    std::ifstream in(path);
    if (!in) {
        *error = std::string("cannot read ") + what + " " + path + ": " + std::strerror(errno);
        return false;
    }
    std::stringstream s;
    s << in.rdbuf();
    *text = s.str();
    while (!text->empty() &&
           (text->back() == '\n' || text->back() == '\r' || text->back() == ' ')) {
        text->pop_back();
    }
    return true;
}

std::chrono::system_clock::time_point after(double seconds) {
    return std::chrono::system_clock::now() +
           std::chrono::milliseconds(static_cast<long>(seconds * 1000));
}

}  // namespace

std::unique_ptr<Connection> Connection::open(const ConnectionOptions& o, std::string* error) {
    std::unique_ptr<Connection> c(new Connection());
    c->server_ = o.server;
    c->timeout_ = o.timeoutSeconds;
    c->connectTimeout_ = o.connectTimeoutSeconds;
    std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
    if (!o.tlsCa.empty()) {
        grpc::SslCredentialsOptions ssl;
        if (!readTrimmed(o.tlsCa, "--tls-ca", &ssl.pem_root_certs, error)) return nullptr;
        creds = grpc::SslCredentials(ssl);
    }
    if (!o.tokenFile.empty()) {
        if (!readTrimmed(o.tokenFile, "--token-file", &c->token_, error)) return nullptr;
        if (c->token_.empty()) {
            *error = "--token-file " + o.tokenFile + " is empty";
            return nullptr;
        }
    } else if (const char* env = std::getenv("RHIZO_TOKEN")) {
        c->token_ = env;
    }
    c->channel_ = grpc::CreateChannel(o.server, creds);
    c->stub_ = v1::Simulations::NewStub(c->channel_);
    return c;
}

grpc::Status Connection::connect() {
    // Refused at once (nothing listens) fails at once; a server that never answers, at the
    // deadline.
    const auto deadline = after(connectTimeout_);
    for (auto state = channel_->GetState(true); state != GRPC_CHANNEL_READY;
         state = channel_->GetState(true)) {
        if (state == GRPC_CHANNEL_TRANSIENT_FAILURE || state == GRPC_CHANNEL_SHUTDOWN)
            return {grpc::StatusCode::UNAVAILABLE, "failed to connect to " + server_};
        if (!channel_->WaitForStateChange(state, deadline)) {
            char seconds[32];
            std::snprintf(seconds, sizeof seconds, "%g", connectTimeout_);
            return {grpc::StatusCode::UNAVAILABLE,
                    "failed to connect to " + server_ + " within " + seconds + " s"};
        }
    }
    return grpc::Status::OK;
}

std::unique_ptr<grpc::ClientContext> Connection::context(bool stream) const {
    auto ctx = std::make_unique<grpc::ClientContext>();
    if (!token_.empty()) ctx->AddMetadata("authorization", "Bearer " + token_);
    if (!stream) ctx->set_deadline(after(timeout_));
    return ctx;
}

}  // namespace rhizo::cli
