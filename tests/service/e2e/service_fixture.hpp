#pragma once
// A real rhizod (in process, or as a child process) on 127.0.0.1:0 with a temporary database,
// and a client for it. Every wait is bounded.
#include <google/protobuf/util/json_util.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rhizo/v1/service.grpc.pb.h"
#include "server/rhizo_server.hpp"
#include "tests/service/jobs/temp_dir.hpp"

namespace rhizo::server::testing {

/// Tiny scenes (core as of this writing; see the README's "Service" section):
/// ~94 disks, prepared in ~0.7 s; ~151 disks, ~1.4 s; a spec the preparation refuses in ~0.5 s
/// (porosity 0.20 cannot be reached in so small a box).
inline constexpr const char* kFastSpecimen =
    R"({"box_m": [0.02, 0.02], "porosity": 0.25, "seed": 3})";
inline constexpr const char* kSoilSpecimen =
    R"({"box_m": [0.025, 0.025], "porosity": 0.22, "seed": 3})";
inline constexpr const char* kFailingSpecimen = R"({"box_m": [0.02, 0.02], "seed": 3})";

inline bool isFinalState(v1::JobState s) {
    return s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED ||
           s == v1::JOB_STATE_CANCELLED;
}

inline v1::JobSpec parseSpec(const std::string& json) {
    v1::JobSpec spec;
    const auto s = google::protobuf::util::JsonStringToMessage(json, &spec);
    EXPECT_TRUE(s.ok()) << s.message() << " in " << json;
    return spec;
}
inline v1::JobSpec specimenSpec(const std::string& specimen) {
    return parseSpec(R"({"specimen": )" + specimen + "}");
}
/// A growth of one root of `diameter` [m] and `length` [m] in the embedded soil specimen, with
/// the core's own soil-growth test's faster elongation (0.1 m/s) and expansion (2e-5 per step):
/// ~120,000 steps, ~3.5 s.
inline v1::JobSpec growthSpec(double diameter = 0.003, double length = 0.006,
                              const std::string& specimen = kSoilSpecimen) {
    return parseSpec(
        R"({"growth": {"specimen": {"spec": )" + specimen + R"(}, "roots": [{"diameter_m": )" +
        std::to_string(diameter) + R"(, "total_length_m": )" + std::to_string(length) +
        R"(, "elongation_rate_m_per_s": 0.1, "expansion": {"max_strain_per_step": 2e-5}}]}})");
}

/// The tests' quick pull (fast clamp at 0.05 m/s, 3 mm: not quasi-static on purpose) of a root of
/// `diameter` [m] grown in the soil specimen.
inline v1::JobSpec fastPulloutSpec(double diameter = 0.003) {
    v1::JobSpec spec;
    auto* p = spec.mutable_pullout();
    *p->mutable_growth()->mutable_spec() = growthSpec(diameter).growth();
    p->set_pull_velocity_m_per_s(0.05);
    p->set_max_displacement_m(0.003);
    return spec;
}

class Client {
  public:
    explicit Client(int port, std::string token = "")
        : channel_(grpc::CreateChannel("127.0.0.1:" + std::to_string(port),
                                       grpc::InsecureChannelCredentials())),
          stub_(v1::Simulations::NewStub(channel_)),
          token_(std::move(token)) {}

    std::unique_ptr<grpc::ClientContext> context(double seconds = 30.0) const {
        auto ctx = std::make_unique<grpc::ClientContext>();
        ctx->set_deadline(std::chrono::system_clock::now() +
                          std::chrono::milliseconds(static_cast<long>(seconds * 1000)));
        if (!token_.empty()) ctx->AddMetadata("authorization", "Bearer " + token_);
        return ctx;
    }
    grpc::Status submit(const v1::JobSpec& spec, v1::SubmitJobResponse* out,
                        const std::string& key = "",
                        const std::map<std::string, std::string>& labels = {}) const {
        v1::SubmitJobRequest req;
        *req.mutable_spec() = spec;
        req.set_idempotency_key(key);
        for (const auto& [k, v] : labels) (*req.mutable_labels())[k] = v;
        auto ctx = context();
        return stub_->SubmitJob(ctx.get(), req, out);
    }
    /// Submits and expects success; returns the job id.
    std::string submitOk(const v1::JobSpec& spec, const std::string& key = "") const {
        v1::SubmitJobResponse resp;
        const auto s = submit(spec, &resp, key);
        EXPECT_TRUE(s.ok()) << s.error_message();
        return resp.job().id();
    }
    v1::Job get(const std::string& id) const {
        v1::GetJobRequest req;
        req.set_id(id);
        v1::Job job;
        auto ctx = context();
        const auto s = stub_->GetJob(ctx.get(), req, &job);
        EXPECT_TRUE(s.ok()) << s.error_message();
        return job;
    }
    v1::JobResult result(const std::string& id) const {
        v1::GetResultRequest req;
        req.set_id(id);
        v1::JobResult r;
        auto ctx = context();
        EXPECT_TRUE(stub_->GetResult(ctx.get(), req, &r).ok());
        return r;
    }
    std::vector<v1::Job> list(v1::ListJobsRequest req) const {
        std::vector<v1::Job> jobs;
        for (int page = 0; page < 1000; ++page) {
            v1::ListJobsResponse resp;
            auto ctx = context();
            EXPECT_TRUE(stub_->ListJobs(ctx.get(), req, &resp).ok());
            for (const auto& j : resp.jobs()) jobs.push_back(j);
            if (resp.next_page_token().empty()) break;
            req.set_page_token(resp.next_page_token());
        }
        return jobs;
    }
    grpc::Status cancel(const std::string& id) const {
        v1::CancelJobRequest req;
        req.set_id(id);
        v1::Job job;
        auto ctx = context();
        return stub_->CancelJob(ctx.get(), req, &job);
    }
    /// Every event of a watch until the stream ends (bounded by `seconds`).
    std::vector<v1::JobEvent> watch(const std::string& id, grpc::Status* status = nullptr,
                                    double seconds = 120.0) const {
        v1::WatchJobRequest req;
        req.set_id(id);
        auto ctx = context(seconds);
        auto reader = stub_->WatchJob(ctx.get(), req);
        std::vector<v1::JobEvent> events;
        v1::JobEvent e;
        while (reader->Read(&e)) events.push_back(e);
        const auto s = reader->Finish();
        if (status) *status = s;
        return events;
    }
    /// Watches to the end and returns the final state.
    v1::JobState waitFinal(const std::string& id, double seconds = 120.0) const {
        const auto events = watch(id, nullptr, seconds);
        return events.empty() || !events.back().has_job() ? v1::JOB_STATE_UNSPECIFIED
                                                          : events.back().job().state();
    }
    v1::Simulations::Stub& stub() { return *stub_; }
    std::shared_ptr<grpc::Channel> channel() { return channel_; }

  private:
    std::shared_ptr<grpc::Channel> channel_;
    std::unique_ptr<v1::Simulations::Stub> stub_;
    std::string token_;
};

/// A finished job's metrics by name (their values).
inline std::map<std::string, double> metricsOf(const Client& c, const std::string& id) {
    std::map<std::string, double> m;
    const v1::JobResult r = c.result(id);
    for (const auto& x : r.metrics()) m[x.name()] = x.value();
    return m;
}

/// An in-process server with its own temporary database.
struct TestServer {
    explicit TestServer(ServerConfig config = {}) {
        config.listen = "127.0.0.1:0";
        config.db = dir.file("rhizo.db");
        if (config.threadsPerJob == 0) config.threadsPerJob = 1;
        auto started = RhizoServer::start(config);
        EXPECT_TRUE(started) << started.status().message();
        if (started) server = std::move(*started);
    }
    int port() const { return server ? server->port() : 0; }
    std::string dbPath() const { return dir.file("rhizo.db"); }
    TempDir dir;
    std::unique_ptr<RhizoServer> server;
};

/// A server for a file's tests to share (each file keeps its own, so their job lists stay
/// apart): two slots and room for 50,000 particles.
inline std::unique_ptr<TestServer> labServer() {
    ServerConfig c;
    c.slots = 2;
    c.limits.maxParticles = 50'000;
    return std::make_unique<TestServer>(c);
}

/// One integer from a read-only sqlite3 query with an optional text parameter.
inline long long queryInt(const std::string& db, const char* sql, const std::string& param = "") {
    sqlite3* h = nullptr;
    long long value = -1;
    if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
        sqlite3_stmt* st = nullptr;
        if (sqlite3_prepare_v2(h, sql, -1, &st, nullptr) == SQLITE_OK) {
            if (!param.empty()) sqlite3_bind_text(st, 1, param.c_str(), -1, SQLITE_TRANSIENT);
            if (sqlite3_step(st) == SQLITE_ROW) value = sqlite3_column_int64(st, 0);
        }
        sqlite3_finalize(st);
    }
    sqlite3_close(h);
    return value;
}

inline std::string numericId(const std::string& id) { return id.substr(2); }

}  // namespace rhizo::server::testing
