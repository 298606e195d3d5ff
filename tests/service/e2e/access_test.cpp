// How clients reach rhizod: TLS (a self-signed certificate made at test time with the openssl
// command line), gRPC server reflection listing rhizo.v1.Simulations, and the `rhizo` command
// line end to end as a child process (submit --watch, result, list, watch, health).
#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>
#include <google/protobuf/text_format.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/support/byte_buffer.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "grpc/health/v1/health.grpc.pb.h"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

/// Runs a shell command; its exit status and everything it printed (stdout and stderr).
std::pair<int, std::string> run(const std::string& command) {
    std::string out;
    FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
    if (pipe == nullptr) return {-1, out};
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
    const int status = ::pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

grpc::Status checkHealth(const std::shared_ptr<grpc::Channel>& channel) {
    auto health = grpc::health::v1::Health::NewStub(channel);
    grpc::health::v1::HealthCheckRequest req;
    grpc::health::v1::HealthCheckResponse resp;
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    return health->Check(&ctx, req, &resp);
}

TEST(Access, OverTlsATrustingClientConnectsAndAPlaintextOneIsRefused) {
    TempDir dir;
    const std::string cert = dir.file("cert.pem"), key = dir.file("key.pem");
    const auto made =
        run("openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
            "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
            key + " -out " + cert);
    ASSERT_EQ(made.first, 0) << made.second;
    ServerConfig config;
    config.tlsCert = cert;
    config.tlsKey = key;
    TestServer server(config);
    ASSERT_GT(server.port(), 0);
    const std::string target = "127.0.0.1:" + std::to_string(server.port());
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = readFile(cert);
    auto tls = grpc::CreateChannel(target, grpc::SslCredentials(ssl));
    EXPECT_TRUE(checkHealth(tls).ok()) << checkHealth(tls).error_message();
    // A real call over TLS: submit and follow a tiny job.
    auto stub = v1::Simulations::NewStub(tls);
    v1::SubmitJobRequest req;
    *req.mutable_spec() = specimenSpec(R"({"box_m": [0.02, 0.02], "max_steps": 10})");
    v1::SubmitJobResponse resp;
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub->SubmitJob(&ctx, req, &resp).ok());
    EXPECT_EQ(resp.job().id(), "j-1");
    // Plaintext to the TLS port: no connection.
    auto plain = grpc::CreateChannel(target, grpc::InsecureChannelCredentials());
    const grpc::Status refused = checkHealth(plain);
    EXPECT_FALSE(refused.ok());
    EXPECT_EQ(refused.error_code(), grpc::StatusCode::UNAVAILABLE) << refused.error_message();
    // A TLS client that does not trust the certificate is refused as well.
    auto untrusting = grpc::CreateChannel(target, grpc::SslCredentials({}));
    EXPECT_FALSE(checkHealth(untrusting).ok());
    // The command line with --tls-ca reaches it.
    const auto cli =
        run(std::string(RHIZO_CLI_PATH) + " --server " + target + " --tls-ca " + cert + " health");
    EXPECT_EQ(cli.first, 0) << cli.second;
    EXPECT_NE(cli.second.find("SERVING"), std::string::npos) << cli.second;
}

/// The part of grpc.reflection.v1alpha (grpc-proto's reflection.proto, same names and field
/// numbers) this test speaks, as dynamic messages in a pool of its own: the generated classes
/// live inside libgrpc++_reflection and their headers are not installed.
constexpr const char* kReflectionSubset = R"pb(
    name: "reflection_subset.proto"
    package: "grpc.reflection.v1alpha"
    syntax: "proto3"
    message_type {
      name: "ServerReflectionRequest"
      field { name: "file_containing_symbol" number: 4 label: LABEL_OPTIONAL type: TYPE_STRING }
      field { name: "list_services" number: 7 label: LABEL_OPTIONAL type: TYPE_STRING }
    }
    message_type {
      name: "ServerReflectionResponse"
      field {
        name: "file_descriptor_response"
        number: 4
        label: LABEL_OPTIONAL
        type: TYPE_MESSAGE
        type_name: ".grpc.reflection.v1alpha.FileDescriptorResponse"
      }
      field {
        name: "list_services_response"
        number: 6
        label: LABEL_OPTIONAL
        type: TYPE_MESSAGE
        type_name: ".grpc.reflection.v1alpha.ListServiceResponse"
      }
    }
    message_type {
      name: "FileDescriptorResponse"
      field { name: "file_descriptor_proto" number: 1 label: LABEL_REPEATED type: TYPE_BYTES }
    }
    message_type {
      name: "ListServiceResponse"
      field {
        name: "service"
        number: 1
        label: LABEL_REPEATED
        type: TYPE_MESSAGE
        type_name: ".grpc.reflection.v1alpha.ServiceResponse"
      }
    }
    message_type {
      name: "ServiceResponse"
      field { name: "name" number: 1 label: LABEL_OPTIONAL type: TYPE_STRING }
    }
)pb";

class ReflectionMessages {
  public:
    ReflectionMessages() {
        google::protobuf::FileDescriptorProto file;
        if (google::protobuf::TextFormat::ParseFromString(kReflectionSubset, &file)) {
            file_ = pool_.BuildFile(file);
        }
    }
    bool ok() const { return file_ != nullptr; }
    std::unique_ptr<google::protobuf::Message> make(const std::string& name) {
        const auto* d = pool_.FindMessageTypeByName("grpc.reflection.v1alpha." + name);
        return d ? std::unique_ptr<google::protobuf::Message>(factory_.GetPrototype(d)->New())
                 : nullptr;
    }

  private:
    google::protobuf::DescriptorPool pool_;
    google::protobuf::DynamicMessageFactory factory_;
    const google::protobuf::FileDescriptor* file_ = nullptr;
};

grpc::ByteBuffer toBuffer(const google::protobuf::Message& m) {
    const std::string bytes = m.SerializeAsString();
    grpc::Slice slice(bytes);
    return grpc::ByteBuffer(&slice, 1);
}

std::string toBytes(const grpc::ByteBuffer& buffer) {
    std::vector<grpc::Slice> slices;
    std::string bytes;
    if (!buffer.Dump(&slices).ok()) return bytes;
    for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
    return bytes;
}

/// One ServerReflectionInfo stream (bidirectional): each request in turn, its answer read.
std::vector<std::string> reflect(const std::shared_ptr<grpc::Channel>& channel,
                                 const std::vector<const google::protobuf::Message*>& requests,
                                 grpc::Status* status) {
    grpc::GenericStub stub(channel);
    grpc::CompletionQueue cq;
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    auto call = stub.PrepareCall(
        &ctx, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
    std::intptr_t next = 1;
    auto step = [&](auto&& op) {
        const std::intptr_t tag = next++;
        op(reinterpret_cast<void*>(tag));
        void* got = nullptr;
        bool ok = false;
        return cq.Next(&got, &ok) && got == reinterpret_cast<void*>(tag) && ok;
    };
    std::vector<std::string> answers;
    bool ok = step([&](void* t) { call->StartCall(t); });
    for (const auto* request : requests) {
        grpc::ByteBuffer answer;
        ok = ok && step([&](void* t) { call->Write(toBuffer(*request), t); }) &&
             step([&](void* t) { call->Read(&answer, t); });
        if (ok) answers.push_back(toBytes(answer));
    }
    if (ok) step([&](void* t) { call->WritesDone(t); });
    step([&](void* t) { call->Finish(status, t); });
    cq.Shutdown();
    void* tag = nullptr;
    bool more = false;
    while (cq.Next(&tag, &more)) {
    }
    return answers;
}

TEST(Access, ServerReflectionListsTheSimulationsServiceAndDescribesIt) {
    ReflectionMessages messages;
    ASSERT_TRUE(messages.ok());
    TestServer server;
    Client c(server.port());
    auto list = messages.make("ServerReflectionRequest");
    list->GetReflection()->SetString(list.get(),
                                     list->GetDescriptor()->FindFieldByName("list_services"), "*");
    auto describe = messages.make("ServerReflectionRequest");
    describe->GetReflection()->SetString(
        describe.get(), describe->GetDescriptor()->FindFieldByName("file_containing_symbol"),
        "rhizo.v1.Simulations");
    grpc::Status status;
    const auto answers = reflect(c.channel(), {list.get(), describe.get()}, &status);
    EXPECT_TRUE(status.ok()) << status.error_message();
    ASSERT_EQ(answers.size(), 2u);
    // list_services: the service names.
    auto listed = messages.make("ServerReflectionResponse");
    ASSERT_TRUE(listed->ParseFromString(answers[0]));
    const auto* r = listed->GetReflection();
    const auto& services =
        r->GetMessage(*listed, listed->GetDescriptor()->FindFieldByName("list_services_response"));
    const auto* field = services.GetDescriptor()->FindFieldByName("service");
    std::set<std::string> names;
    for (int k = 0; k < services.GetReflection()->FieldSize(services, field); ++k) {
        const auto& s = services.GetReflection()->GetRepeatedMessage(services, field, k);
        names.insert(s.GetReflection()->GetString(s, s.GetDescriptor()->FindFieldByName("name")));
    }
    EXPECT_TRUE(names.count("rhizo.v1.Simulations")) << listed->DebugString();
    EXPECT_TRUE(names.count("grpc.health.v1.Health")) << listed->DebugString();
    // file_containing_symbol: the file that defines it, with its methods.
    auto described = messages.make("ServerReflectionResponse");
    ASSERT_TRUE(described->ParseFromString(answers[1]));
    const auto& files = described->GetReflection()->GetMessage(
        *described, described->GetDescriptor()->FindFieldByName("file_descriptor_response"));
    const auto* protos = files.GetDescriptor()->FindFieldByName("file_descriptor_proto");
    std::set<std::string> methods;
    for (int k = 0; k < files.GetReflection()->FieldSize(files, protos); ++k) {
        google::protobuf::FileDescriptorProto file;
        ASSERT_TRUE(
            file.ParseFromString(files.GetReflection()->GetRepeatedString(files, protos, k)));
        for (const auto& service : file.service()) {
            if (file.package() + "." + service.name() != "rhizo.v1.Simulations") continue;
            for (const auto& m : service.method()) methods.insert(m.name());
        }
    }
    for (const char* m : {"SubmitJob", "GetJob", "ListJobs", "CancelJob", "WatchJob", "GetResult",
                          "GetSeries", "GetTrajectory"}) {
        EXPECT_TRUE(methods.count(m)) << m;
    }
}

TEST(Access, TheCommandLineSubmitsWatchesAndReadsTheResult) {
    TestServer server;
    Client c(server.port());
    const std::string cli =
        std::string(RHIZO_CLI_PATH) + " --server 127.0.0.1:" + std::to_string(server.port());
    const std::string spec = server.dir.file("spec.json");
    std::ofstream(spec) << R"({"specimen": )" << kFastSpecimen << "}\n";
    const auto health = run(cli + " health");
    EXPECT_EQ(health.first, 0) << health.second;
    EXPECT_NE(health.second.find("SERVING"), std::string::npos);
    // submit --watch: the id and state first, progress lines, the final state; exit 0.
    const auto submitted = run(cli + " submit " + spec + " --watch -o text --label who=cli-test");
    ASSERT_EQ(submitted.first, 0) << submitted.second;
    std::istringstream lines(submitted.second);
    std::string first;
    std::getline(lines, first);
    ASSERT_EQ(first.rfind("j-", 0), 0u) << submitted.second;
    const std::string id = first.substr(0, first.find(' '));
    EXPECT_TRUE(first.find("QUEUED") != std::string::npos ||
                first.find("RUNNING") != std::string::npos)
        << first;
    EXPECT_NE(submitted.second.find("step "), std::string::npos) << "progress lines";
    EXPECT_NE(submitted.second.find(id + " SUCCEEDED"), std::string::npos) << submitted.second;
    EXPECT_EQ(c.get(id).state(), v1::JOB_STATE_SUCCEEDED);
    EXPECT_EQ(c.get(id).labels().at("who"), "cli-test");
    // result: the metrics the API returns, as printed (%.6g).
    const auto result = run(cli + " result " + id);
    ASSERT_EQ(result.first, 0) << result.second;
    int seen = 0;
    const v1::JobResult api = c.result(id);
    for (const auto& m : api.metrics()) {
        char value[32];
        std::snprintf(value, sizeof value, "%14.6g", m.value());
        const std::string line = m.name();
        const auto at = result.second.find("  " + line + " ");
        ASSERT_NE(at, std::string::npos) << line << " in\n" << result.second;
        EXPECT_NE(result.second.find(value, at), std::string::npos) << line << " = " << value;
        ++seen;
    }
    EXPECT_GE(seen, 5);
    // get prints the job (JSON), list shows it, watch of a finished job prints its final
    // state; an unknown id fails.
    const auto got = run(cli + " get " + id);
    EXPECT_EQ(got.first, 0) << got.second;
    EXPECT_NE(got.second.find("\"" + id + "\""), std::string::npos) << got.second;
    EXPECT_NE(got.second.find("SUCCEEDED"), std::string::npos) << got.second;
    const auto listed = run(cli + " list --kind specimen");
    EXPECT_EQ(listed.first, 0) << listed.second;
    EXPECT_NE(listed.second.find(id), std::string::npos) << listed.second;
    const auto watched = run(cli + " watch -o text " + id);
    EXPECT_EQ(watched.first, 0) << watched.second;
    EXPECT_NE(watched.second.find(id + " SUCCEEDED"), std::string::npos) << watched.second;
    const auto missing = run(cli + " result j-999");
    EXPECT_NE(missing.first, 0);
    EXPECT_NE(missing.second.find("no job"), std::string::npos) << missing.second;
}

}  // namespace
}  // namespace rhizo::server::testing
