#pragma once
/// A bounded number of job slots, each a thread that takes ready jobs from the scheduler and
/// runs them with the runner of their kind. A runner makes its own World, and so its own TBB
/// arena of the job's thread budget (core/exec/exec.hpp). A kind without a runner fails with a
/// message saying so. Thread-safety: start/stop from one thread.

#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "server/jobs/job_runner.hpp"
#include "server/jobs/scheduler.hpp"
#include "server/store/artefact_files.hpp"
#include "server/store/job_store.hpp"

namespace rhizo::server {

struct ExecutorConfig {
    int slots = 1;
    int threadsPerJob = 1;
    std::int64_t checkpointEverySteps = 0;
    double checkpointEverySeconds = 30.0;
};

class Executor {
  public:
    Executor(Scheduler& scheduler, ProgressBus& bus, JobStore& store, const ArtefactFiles& files,
             ExecutorConfig config);
    ~Executor();
    void addRunner(JobKind kind, std::unique_ptr<JobRunner> runner);
    void start();
    /// Asks running jobs to stop for a shutdown (they are re-queued) and joins the slots.
    void stop();

  private:
    void slotLoop();
    void runOne(RunTicket& ticket);
    RunContext makeContext(const RunTicket& ticket);

    Scheduler& scheduler_;
    ProgressBus& bus_;
    JobStore& store_;
    const ArtefactFiles& files_;
    ExecutorConfig config_;
    std::map<JobKind, std::unique_ptr<JobRunner>> runners_;
    std::vector<std::thread> slots_;
};

}  // namespace rhizo::server
