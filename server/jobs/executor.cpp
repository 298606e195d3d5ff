#include "server/jobs/executor.hpp"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>

namespace rhizo::server {

namespace {
double unixNow() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}
}  // namespace

Executor::Executor(Scheduler& scheduler, ProgressBus& bus, JobStore& store,
                   const ArtefactFiles& files, ExecutorConfig config)
    : scheduler_(scheduler), bus_(bus), store_(store), files_(files), config_(config) {}

Executor::~Executor() { stop(); }

void Executor::addRunner(JobKind kind, std::unique_ptr<JobRunner> runner) {
    runners_[kind] = std::move(runner);
}

void Executor::start() {
    for (int k = 0; k < config_.slots; ++k) {
        slots_.emplace_back([this, k] {
            // Named so that tools (and the service benchmark) can tell job CPU from server CPU.
            const std::string name = "rhizo-slot-" + std::to_string(k);
            pthread_setname_np(pthread_self(), name.c_str());
            slotLoop();
        });
    }
}

void Executor::stop() {
    if (slots_.empty()) return;
    scheduler_.stop();
    for (auto& t : slots_) t.join();
    slots_.clear();
}

void Executor::slotLoop() {
    while (auto ticket = scheduler_.take()) runOne(*ticket);
}

RunContext Executor::makeContext(const RunTicket& ticket, Trouble& trouble) {
    const JobId id = ticket.job.id;
    RunContext ctx{ticket.job,
                   config_.threadsPerJob,
                   config_.checkpointEverySteps,
                   config_.checkpointEverySeconds,
                   *ticket.stop,
                   {},
                   {},
                   {},
                   {},
                   {},
                   {}};
    ctx.progress = [this, id](const ProgressSample& s) { bus_.publishProgress(id, s); };
    const auto noted = [&trouble](Status s) {
        if (s.code() == StatusCode::kResourceExhausted && trouble.noSpace.empty()) {
            trouble.noSpace = s.message();
        }
        return s;
    };
    ctx.checkpoint = [this, id, noted](std::int64_t step, auto files) -> Status {
        std::vector<Artefact> rows;
        for (auto& [role, bytes] : files) {
            auto a = files_.write(id, role, step, bytes);
            if (!a) return noted(a.status());
            rows.push_back(*a);
        }
        return noted(store_.addArtefacts(rows, unixNow()));
    };
    ctx.artefact = [this, id, &trouble](JobId job, const std::string& role)
        -> std::optional<std::pair<Artefact, std::vector<std::byte>>> {
        auto row = store_.latestArtefact(job, role);
        if (!row) return std::nullopt;
        auto bytes = files_.read(*row);
        if (!bytes) {
            trouble.unreadable.push_back(bytes.status().message());
            std::fprintf(stderr, "rhizod: %s: %s; not used\n", formatJobId(id).c_str(),
                         bytes.status().message().c_str());
            return std::nullopt;
        }
        return std::make_pair(*row, std::move(*bytes));
    };
    ctx.record = [this](JobId job) { return store_.get(job); };
    ctx.metrics = [this](JobId job) { return store_.metrics(job); };
    ctx.finalArtefact = [this, id, noted](const std::string& role, std::int64_t step,
                                          std::span<const std::byte> bytes) -> Result<Artefact> {
        auto a = files_.write(id, role, step, bytes);
        if (!a) return noted(a.status());
        return a;
    };
    return ctx;
}

void Executor::runOne(RunTicket& ticket) {
    auto it = runners_.find(ticket.job.kind);
    if (it == runners_.end()) {
        (void)scheduler_.finish(ticket.job.id, Outcome::kFailed, {},
                                std::string(kindName(ticket.job.kind)) +
                                    " jobs are not available in this build of rhizod");
        return;
    }
    Trouble trouble;
    RunContext ctx = makeContext(ticket, trouble);
    RunResult result;
    try {
        result = it->second->run(ctx);
    } catch (const std::exception& e) {  // third-party code: caught here, DESIGN §1.5
        result = {Outcome::kFailed, {}, std::string("internal error: ") + e.what()};
    }
    if (result.outcome == Outcome::kFailed && !trouble.noSpace.empty()) {
        requeueForSpace(ticket, trouble.noSpace);
        return;
    }
    if (result.outcome == Outcome::kFailed) {
        for (const std::string& why : trouble.unreadable) result.error += " (" + why + ")";
    }
    const Status stored =
        scheduler_.finish(ticket.job.id, result.outcome, result.output, result.error);
    if (stored.code() == StatusCode::kResourceExhausted) {
        requeueForSpace(ticket, stored.message());
        return;
    }
    std::lock_guard lock(failuresMutex_);
    spaceFailures_.erase(ticket.job.id);
}

void Executor::requeueForSpace(const RunTicket& ticket, std::string why) {
    const JobId id = ticket.job.id;
    while (true) {
        int failures = 0;
        {
            std::lock_guard lock(failuresMutex_);
            failures = ++spaceFailures_[id];
        }
        const double pause = std::min(30.0, 0.5 * std::pow(2.0, std::min(failures - 1, 10)));
        std::fprintf(stderr, "rhizod: %s: %s; re-queued, retried in %.1f s\n",
                     formatJobId(id).c_str(), why.c_str(), pause);
        const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(pause);
        auto stop = StopReason::kNone;
        while (std::chrono::steady_clock::now() < until && stop == StopReason::kNone) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            stop = static_cast<StopReason>(ticket.stop->load());
        }
        // Only a cancellation stores results (none) and so may meet the full disk again.
        const Status s =
            stop == StopReason::kCancel
                ? scheduler_.finish(id, Outcome::kCancelled, {}, "cancelled by request")
                : scheduler_.finish(
                      id, stop == StopReason::kShutdown ? Outcome::kInterrupted : Outcome::kNoSpace,
                      {}, why);
        if (s.code() != StatusCode::kResourceExhausted) return;
        why = s.message();
    }
}

}  // namespace rhizo::server
