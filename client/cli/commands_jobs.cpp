// The commands that change jobs: submit, cancel (watch is commands_watch.cpp).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <thread>
#include <vector>

#include "client/cli/commands.hpp"
#include "client/cli/enum_text.hpp"
#include "client/cli/errors.hpp"
#include "client/cli/spec_file.hpp"
#include "client/cli/spec_override.hpp"
#include "client/cli/warnings_text.hpp"

namespace rhizo::cli {

namespace {

bool isFinal(v1::JobState s) {
    return s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED ||
           s == v1::JOB_STATE_CANCELLED;
}

bool getQuietly(Connection& c, const std::string& id, v1::Job* job) {
    v1::GetJobRequest r;
    r.set_id(id);
    auto ctx = c.context();
    return c.stub().GetJob(ctx.get(), r, job).ok();
}

/// The cancelled jobs that depend on `id` (its inputs' dependents, a sweep's children),
/// transitively; at most kPages pages of cancelled jobs are read.
std::vector<v1::Job> cancelledDependents(Connection& c, const std::string& id) {
    constexpr int kPages = 20;
    std::vector<v1::Job> cancelled;
    v1::ListJobsRequest req;
    req.set_state(v1::JOB_STATE_CANCELLED);
    req.set_page_size(1000);
    for (int page = 0; page < kPages; ++page) {
        v1::ListJobsResponse resp;
        auto ctx = c.context();
        if (!c.stub().ListJobs(ctx.get(), req, &resp).ok()) break;
        for (const auto& j : resp.jobs()) cancelled.push_back(j);
        if (resp.next_page_token().empty()) break;
        req.set_page_token(resp.next_page_token());
    }
    std::set<std::string> reached = {id};
    std::vector<v1::Job> dependents;
    for (bool grew = true; grew;) {
        grew = false;
        for (const auto& j : cancelled) {
            if (reached.count(j.id())) continue;
            bool depends = reached.count(j.parent_id()) > 0;
            for (const auto& input : j.input_ids()) depends = depends || reached.count(input);
            if (!depends) continue;
            reached.insert(j.id());
            dependents.push_back(j);
            grew = true;
        }
    }
    return dependents;
}

}  // namespace

int prepareSubmit(const SubmitOptions& o, v1::SubmitJobRequest* req) {
    std::string error;
    if (!readSpecFile(o.file, req->mutable_spec(), &error)) return fail(kExitInvalid, error);
    if (!applyOverrides(o.sets, req->mutable_spec(), &error)) return fail(kExitInvalid, error);
    for (const auto& l : o.labels) {
        const auto eq = l.find('=');
        if (eq == std::string::npos || eq == 0)
            return fail(kExitUsage, "--label " + l + ": expected key=value");
        (*req->mutable_labels())[l.substr(0, eq)] = l.substr(eq + 1);
    }
    req->set_idempotency_key(o.idempotencyKey);
    return kExitOk;
}

int submitJob(Connection& c, const v1::SubmitJobRequest& req, bool watch, const WatchOptions& w) {
    v1::SubmitJobResponse resp;
    auto ctx = c.context();
    if (auto s = c.stub().SubmitJob(ctx.get(), req, &resp); !s.ok()) return failed(s, c.server());
    std::printf("%s %s%s\n", resp.job().id().c_str(), stateText(resp.job().state()).c_str(),
                resp.reused()         ? " (reused an identical job)"
                : resp.deduplicated() ? " (same idempotency key)"
                                      : "");
    std::fflush(stdout);
    return watch ? watchJob(c, resp.job().id(), w) : kExitOk;
}

int cancelJob(Connection& c, const std::string& id) {
    v1::CancelJobRequest r;
    r.set_id(id);
    v1::Job job;
    auto ctx = c.context();
    if (auto s = c.stub().CancelJob(ctx.get(), r, &job); !s.ok()) return failed(s, c.server());
    // A running job stops at its next slice: wait for it, bounded by the call deadline.
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<long>(c.timeoutSeconds() * 1000));
    while (!isFinal(job.state()) && std::chrono::steady_clock::now() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (!getQuietly(c, id, &job)) break;
    }
    if (isFinal(job.state())) {
        std::printf("%s %s\n", job.id().c_str(), stateText(job.state()).c_str());
    } else {
        std::printf("%s cancelling (still %s; it stops at its next slice)\n", job.id().c_str(),
                    stateText(job.state()).c_str());
    }
    const auto dependents = cancelledDependents(c, id);
    if (!dependents.empty()) {
        std::printf("cancelled with it:");
        for (const auto& d : dependents)
            std::printf(" %s (%s)", d.id().c_str(), kindText(d.kind()).c_str());
        std::printf("\n");
    }
    return kExitOk;
}

}  // namespace rhizo::cli
