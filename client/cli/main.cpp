// rhizo: the command-line client of rhizod. Thin: every subcommand is one or two RPCs whose
// answers are printed as protobuf JSON or as small tables. Exit status: 0 ok, 1 the call
// failed (the gRPC status is printed), 2 a watched job did not succeed.
#include <google/protobuf/util/json_util.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "client/cli/connection.hpp"
#include "client/cli/enum_text.hpp"
#include "client/cli/warnings_text.hpp"
#include "grpc/health/v1/health.grpc.pb.h"

namespace {

using namespace rhizo;
using cli::kindText;
using cli::stateText;

std::string json(const google::protobuf::Message& m) {
    google::protobuf::util::JsonPrintOptions o;
    o.preserve_proto_field_names = true;
    o.add_whitespace = true;
    std::string out;
    (void)google::protobuf::util::MessageToJsonString(m, &out, o);
    return out;
}

int failed(const grpc::Status& s) {
    std::fprintf(stderr, "rhizo: %d %s\n", static_cast<int>(s.error_code()),
                 s.error_message().c_str());
    return 1;
}

int submit(cli::Connection& c, const std::string& file, const std::vector<std::string>& labels,
           const std::string& key, bool watch);
int watchJob(cli::Connection& c, const std::string& id);

int submit(cli::Connection& c, const std::string& file, const std::vector<std::string>& labels,
           const std::string& key, bool watch) {
    std::ifstream in(file);
    if (!in) {
        std::fprintf(stderr, "rhizo: cannot read %s\n", file.c_str());
        return 1;
    }
    std::stringstream text;
    text << in.rdbuf();
    v1::SubmitJobRequest req;
    google::protobuf::util::JsonParseOptions o;
    const auto parsed =
        google::protobuf::util::JsonStringToMessage(text.str(), req.mutable_spec(), o);
    if (!parsed.ok()) {
        std::fprintf(stderr, "rhizo: %s: %s\n", file.c_str(),
                     std::string(parsed.message()).c_str());
        return 1;
    }
    for (const auto& l : labels) {
        const auto eq = l.find('=');
        if (eq == std::string::npos) {
            std::fprintf(stderr, "rhizo: --label %s: expected key=value\n", l.c_str());
            return 1;
        }
        (*req.mutable_labels())[l.substr(0, eq)] = l.substr(eq + 1);
    }
    req.set_idempotency_key(key);
    v1::SubmitJobResponse resp;
    auto ctx = c.context();
    if (auto s = c.stub().SubmitJob(ctx.get(), req, &resp); !s.ok()) return failed(s);
    std::printf("%s %s%s\n", resp.job().id().c_str(), stateText(resp.job().state()).c_str(),
                resp.reused()         ? " (reused an identical job)"
                : resp.deduplicated() ? " (same idempotency key)"
                                      : "");
    return watch ? watchJob(c, resp.job().id()) : 0;
}

int watchJob(cli::Connection& c, const std::string& id) {
    v1::WatchJobRequest req;
    req.set_id(id);
    auto ctx = c.context(true);
    auto reader = c.stub().WatchJob(ctx.get(), req);
    v1::JobEvent e;
    v1::JobState last = v1::JOB_STATE_UNSPECIFIED;
    int streamed = 0;  // warnings printed as they came; the final state lists the rest
    while (reader->Read(&e)) {
        if (e.has_job()) {
            last = e.job().state();
            std::printf("%s\n%s",
                        cli::stateLine(e.job().id(), last, e.job().warnings_size(), e.job().error())
                            .c_str(),
                        cli::warningLines(e.job().warnings(), streamed).c_str());
            streamed = std::max(streamed, e.job().warnings_size());
        } else if (e.has_warning()) {
            std::printf("%s\n", cli::warningLine(e.warning()).c_str());
            ++streamed;
        } else {
            const auto& p = e.progress();
            std::printf(
                "  %5.1f%%  step %lld  t = %.4g s  eta %s", 100.0 * p.fraction(),
                static_cast<long long>(p.step()), p.simulated_time_s(),
                p.eta_s() < 0 ? "?" : (std::to_string(static_cast<int>(p.eta_s())) + " s").c_str());
            for (const auto& [name, value] : p.values())
                std::printf("  %s = %.4g", name.c_str(), value);
            std::printf("\n");
        }
        std::fflush(stdout);
    }
    if (auto s = reader->Finish(); !s.ok()) return failed(s);
    return last == v1::JOB_STATE_SUCCEEDED ? 0 : 2;
}

int list(cli::Connection& c, v1::ListJobsRequest req, bool all) {
    int count = 0;
    do {
        v1::ListJobsResponse resp;
        auto ctx = c.context();
        if (auto s = c.stub().ListJobs(ctx.get(), req, &resp); !s.ok()) return failed(s);
        for (const auto& j : resp.jobs()) {
            std::printf("%-8s %-9s %-10s %s%s\n", j.id().c_str(), kindText(j.kind()).c_str(),
                        stateText(j.state()).c_str(), j.spec_hash().c_str(),
                        j.error().empty() ? "" : ("  " + j.error()).c_str());
            ++count;
        }
        req.set_page_token(resp.next_page_token());
    } while (all && !req.page_token().empty());
    if (!req.page_token().empty())
        std::printf("(more: --page-token %s)\n", req.page_token().c_str());
    return 0;
}

int health(cli::Connection& c) {
    auto stub = grpc::health::v1::Health::NewStub(c.channel());
    grpc::health::v1::HealthCheckRequest req;  // "" = the server as a whole
    grpc::health::v1::HealthCheckResponse resp;
    auto ctx = c.context();
    if (auto s = stub->Check(ctx.get(), req, &resp); !s.ok()) return failed(s);
    std::printf("%s\n", cli::enumText(resp.status(), "").c_str());
    return resp.status() == grpc::health::v1::HealthCheckResponse::SERVING ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"rhizo: submit, watch and read simulation jobs of a rhizod server"};
    app.require_subcommand(1);
    cli::ConnectionOptions conn;
    app.add_option("--server", conn.server, "rhizod address")
        ->envname("RHIZO_SERVER")
        ->capture_default_str();
    app.add_option("--token-file", conn.tokenFile, "bearer token file (or $RHIZO_TOKEN)");
    app.add_option("--tls-ca", conn.tlsCa, "CA certificate (PEM) for a TLS server");
    app.add_option("--timeout", conn.timeoutSeconds, "deadline of a call [s]")
        ->capture_default_str();

    std::string file, id, key, name;
    std::vector<std::string> labels;
    bool watch = false, all = false, csv = false;
    auto* sub = app.add_subcommand("submit", "submit a job spec (JSON of rhizo.v1.JobSpec)");
    sub->add_option("spec", file, "spec file")->required();
    sub->add_option("--label", labels, "key=value (repeatable)");
    sub->add_option("--idempotency-key", key, "a retried submission returns the same job");
    sub->add_flag("--watch", watch, "watch the job until it ends");
    std::vector<CLI::App*> byId;
    for (auto [cmd, help] :
         {std::pair{"get", "show a job"}, std::pair{"watch", "stream a job's progress"},
          std::pair{"cancel", "cancel a job and its dependents"},
          std::pair{"result", "metrics of a job"}, std::pair{"series", "named curves of a job"},
          std::pair{"trajectory", "root polylines of a growth job"}}) {
        auto* s = app.add_subcommand(cmd, help);
        s->add_option("id", id, "job id (j-N)")->required();
        byId.push_back(s);
    }
    byId[4]->add_option("--name", name, "one series only");
    byId[4]->add_flag("--csv", csv, "print x,y rows");
    byId[5]->add_flag("--csv", csv, "print root,idx,x,y,z,radius rows");
    v1::ListJobsRequest listReq;
    std::string kind, state, parent, label, token;
    int pageSize = 0;
    auto* ls = app.add_subcommand("list", "list jobs");
    ls->add_option("--kind", kind, "specimen|growth|pullout|shear|sweep");
    ls->add_option("--state", state, "queued|running|succeeded|failed|cancelled");
    ls->add_option("--label", label, "key=value");
    ls->add_option("--parent", parent, "children of this sweep");
    ls->add_option("--page-size", pageSize, "jobs per page");
    ls->add_option("--page-token", token, "continue a listing");
    ls->add_flag("--all", all, "every page");
    auto* hc = app.add_subcommand("health", "is the server reachable");
    CLI11_PARSE(app, argc, argv);

    cli::Connection c(conn);
    if (sub->parsed()) return submit(c, file, labels, key, watch);
    if (hc->parsed()) return health(c);
    if (ls->parsed()) {
        auto upper = [](std::string s) {
            for (auto& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
            return s;
        };
        v1::JobKind k{};
        v1::JobState st{};
        if (!kind.empty() && !v1::JobKind_Parse("JOB_KIND_" + upper(kind), &k)) {
            std::fprintf(stderr, "rhizo: unknown kind %s\n", kind.c_str());
            return 1;
        }
        if (!state.empty() && !v1::JobState_Parse("JOB_STATE_" + upper(state), &st)) {
            std::fprintf(stderr, "rhizo: unknown state %s\n", state.c_str());
            return 1;
        }
        listReq.set_kind(k);
        listReq.set_state(st);
        listReq.set_label(label);
        listReq.set_parent_id(parent);
        listReq.set_page_size(pageSize);
        listReq.set_page_token(token);
        return list(c, listReq, all);
    }
    if (byId[1]->parsed()) return watchJob(c, id);
    auto ctx = c.context();
    grpc::Status s;
    if (byId[0]->parsed()) {
        v1::GetJobRequest r;
        r.set_id(id);
        v1::Job job;
        s = c.stub().GetJob(ctx.get(), r, &job);
        if (s.ok()) {
            std::printf("%s\n", json(job).c_str());  // stdout stays JSON; the summary to stderr
            if (job.warnings_size() > 0) {
                std::fprintf(stderr, "%s\n%s",
                             cli::stateLine(job.id(), job.state(), job.warnings_size(), "").c_str(),
                             cli::warningLines(job.warnings()).c_str());
            }
        }
    } else if (byId[2]->parsed()) {
        v1::CancelJobRequest r;
        r.set_id(id);
        v1::Job job;
        s = c.stub().CancelJob(ctx.get(), r, &job);
        if (s.ok()) std::printf("%s %s\n", job.id().c_str(), stateText(job.state()).c_str());
    } else if (byId[3]->parsed()) {
        v1::GetResultRequest r;
        r.set_id(id);
        v1::JobResult res;
        s = c.stub().GetResult(ctx.get(), r, &res);
        if (s.ok()) {
            std::printf(
                "%s\n%s",
                cli::stateLine(res.job_id(), res.state(), res.warnings_size(), res.error()).c_str(),
                cli::warningLines(res.warnings()).c_str());
            for (const auto& m : res.metrics()) {
                std::printf("  %-32s %14.6g %s\n", m.name().c_str(), m.value(), m.unit().c_str());
            }
            if (!res.failure_mode().empty())
                std::printf("  failure mode: %s\n", res.failure_mode().c_str());
        }
    } else if (byId[4]->parsed()) {
        v1::GetSeriesRequest r;
        r.set_id(id);
        r.set_name(name);
        v1::GetSeriesResponse res;
        s = c.stub().GetSeries(ctx.get(), r, &res);
        if (s.ok() && csv) {
            for (const auto& ser : res.series()) {
                std::printf("# %s: %s [%s], %s [%s]\n", ser.name().c_str(), ser.x_name().c_str(),
                            ser.x_unit().c_str(), ser.y_name().c_str(), ser.y_unit().c_str());
                for (const auto& p : ser.points()) std::printf("%.9g,%.9g\n", p.x(), p.y());
            }
        } else if (s.ok()) {
            std::printf("%s\n", json(res).c_str());
        }
    } else if (byId[5]->parsed()) {
        v1::GetTrajectoryRequest r;
        r.set_id(id);
        v1::GetTrajectoryResponse res;
        s = c.stub().GetTrajectory(ctx.get(), r, &res);
        if (s.ok() && csv) {
            std::printf("root,parent,order,idx,x_m,y_m,z_m,radius_m\n");
            for (const auto& root : res.roots()) {
                for (int k = 0; k < root.nodes_size(); ++k) {
                    const auto& n = root.nodes(k);
                    std::printf("%d,%d,%d,%d,%.9g,%.9g,%.9g,%.9g\n", root.root(), root.parent(),
                                root.order(), k, n.x_m(), n.y_m(), n.z_m(), n.radius_m());
                }
            }
        } else if (s.ok()) {
            std::printf("%s\n", json(res).c_str());
        }
    }
    return s.ok() ? 0 : failed(s);
}
