// The read commands: get, list, result, series, trajectory, health.
#include <cstdio>

#include "client/cli/commands.hpp"
#include "client/cli/enum_text.hpp"
#include "client/cli/errors.hpp"
#include "grpc/health/v1/health.grpc.pb.h"

namespace rhizo::cli {

int getJob(Connection& c, const std::string& id, Format f) {
    v1::GetJobRequest r;
    r.set_id(id);
    v1::Job job;
    auto ctx = c.context();
    if (auto s = c.stub().GetJob(ctx.get(), r, &job); !s.ok()) return failed(s, c.server());
    printJob(job, f);
    return kExitOk;
}

int listJobs(Connection& c, v1::ListJobsRequest req, bool all, Format f) {
    v1::ListJobsResponse listed;
    do {
        v1::ListJobsResponse page;
        auto ctx = c.context();
        if (auto s = c.stub().ListJobs(ctx.get(), req, &page); !s.ok())
            return failed(s, c.server());
        for (auto& j : *page.mutable_jobs()) *listed.add_jobs() = std::move(j);
        req.set_page_token(page.next_page_token());
    } while (all && !req.page_token().empty());
    listed.set_next_page_token(req.page_token());
    printJobs(listed, f);
    if (!req.page_token().empty() && f != Format::kJson)
        std::fprintf(stderr, "(more: --page-token %s, or --all)\n", req.page_token().c_str());
    return kExitOk;
}

int getResult(Connection& c, const std::string& id, Format f) {
    v1::GetResultRequest r;
    r.set_id(id);
    v1::JobResult res;
    auto ctx = c.context();
    if (auto s = c.stub().GetResult(ctx.get(), r, &res); !s.ok()) return failed(s, c.server());
    printResult(res, f);
    return kExitOk;
}

int getSeries(Connection& c, const std::string& id, const std::string& name, Format f) {
    v1::GetSeriesRequest r;
    r.set_id(id);
    r.set_name(name);
    v1::GetSeriesResponse res;
    auto ctx = c.context();
    if (auto s = c.stub().GetSeries(ctx.get(), r, &res); !s.ok()) return failed(s, c.server());
    if (res.series_size() == 0) {
        return fail(kExitNotFound, "NOT_FOUND: job " + id + " has no series" +
                                       (name.empty() ? "" : " named '" + name + "'"));
    }
    if (f == Format::kCsv && res.series_size() > 1) {
        std::string names;
        for (const auto& s : res.series()) names += (names.empty() ? "" : ", ") + s.name();
        return fail(kExitUsage, "job " + id + " has " + std::to_string(res.series_size()) +
                                    " series; --output csv writes one: choose it with --name (" +
                                    names + ")");
    }
    printSeries(res, f);
    return kExitOk;
}

int getTrajectory(Connection& c, const std::string& id, Format f) {
    v1::GetTrajectoryRequest r;
    r.set_id(id);
    v1::GetTrajectoryResponse res;
    auto ctx = c.context();
    if (auto s = c.stub().GetTrajectory(ctx.get(), r, &res); !s.ok()) return failed(s, c.server());
    if (res.roots_size() == 0) {
        v1::GetJobRequest jr;
        jr.set_id(id);
        v1::Job job;
        auto jctx = c.context();
        const bool known = c.stub().GetJob(jctx.get(), jr, &job).ok();
        return fail(
            kExitNotFound,
            "NOT_FOUND: job " + id +
                (known ? " (" + kindText(job.kind()) + ", " + stateText(job.state()) + ")" : "") +
                " has no root trajectories (a growth, pullout or rooted shear records them "
                "once it succeeded)");
    }
    printTrajectory(res, f);
    return kExitOk;
}

int health(Connection& c) {
    auto stub = grpc::health::v1::Health::NewStub(c.channel());
    grpc::health::v1::HealthCheckRequest req;  // "" = the server as a whole
    grpc::health::v1::HealthCheckResponse resp;
    auto ctx = c.context();
    if (auto s = stub->Check(ctx.get(), req, &resp); !s.ok()) return failed(s, c.server());
    std::printf("%s\n", enumText(resp.status(), "").c_str());
    return resp.status() == grpc::health::v1::HealthCheckResponse::SERVING ? kExitOk
                                                                           : kExitUnavailable;
}

}  // namespace rhizo::cli
