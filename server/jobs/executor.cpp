#include "server/jobs/executor.hpp"

#include <pthread.h>

#include <chrono>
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

RunContext Executor::makeContext(const RunTicket& ticket) {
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
    ctx.checkpoint = [this, id](std::int64_t step, auto files) -> Status {
        std::vector<Artefact> rows;
        for (auto& [role, bytes] : files) {
            auto a = files_.write(id, role, step, bytes);
            if (!a) return a.status();
            rows.push_back(*a);
        }
        return store_.addArtefacts(rows, unixNow());
    };
    ctx.artefact = [this](JobId job, const std::string& role)
        -> std::optional<std::pair<Artefact, std::vector<std::byte>>> {
        auto row = store_.latestArtefact(job, role);
        if (!row) return std::nullopt;
        auto bytes = files_.read(*row);
        if (!bytes) return std::nullopt;
        return std::make_pair(*row, std::move(*bytes));
    };
    ctx.record = [this](JobId job) { return store_.get(job); };
    ctx.metrics = [this](JobId job) { return store_.metrics(job); };
    ctx.finalArtefact = [this, id](const std::string& role, std::int64_t step,
                                   std::span<const std::byte> bytes) {
        return files_.write(id, role, step, bytes);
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
    RunContext ctx = makeContext(ticket);
    RunResult result;
    try {
        result = it->second->run(ctx);
    } catch (const std::exception& e) {  // third-party code: caught here, DESIGN §1.5
        result = {Outcome::kFailed, {}, std::string("internal error: ") + e.what()};
    }
    (void)scheduler_.finish(ticket.job.id, result.outcome, result.output, result.error);
}

}  // namespace rhizo::server
