#pragma once
/// A bounded number of job slots, each a thread that takes ready jobs from the scheduler and
/// runs them with the runner of their kind. A runner makes its own World, and so its own TBB
/// arena of the job's thread budget (core/exec/exec.hpp). A kind without a runner fails with a
/// message saying so. An artefact that cannot be read back (missing, truncated, bit-flipped: its
/// hash differs) is never handed to a runner: the runner sees none (a checkpoint: it starts
/// over; an input's final state: it fails), the server's log names the file, and a job that
/// fails says which file it could not read.
/// A run that fails because the server's storage refused a write (a full disk, a file-size
/// limit: kResourceExhausted from the artefact files or the database) has not failed the job:
/// its slot pauses (0.5 s, doubling per failure of that job, at most 30 s; a cancel or shutdown
/// ends the pause), then the job goes back to the queue (Outcome::kNoSpace) and resumes from
/// its latest checkpoint once a write succeeds again.
/// Thread-safety: start/stop from one thread.

#include <map>
#include <memory>
#include <mutex>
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
    /// What went wrong with the server's files during a run (each message names its file).
    struct Trouble {
        std::vector<std::string> unreadable;  ///< artefacts that failed their read
        std::string noSpace;                  ///< the first write refused for want of space
    };
    RunContext makeContext(const RunTicket& ticket, Trouble& trouble);
    /// Pauses the slot (see the class comment), then re-queues the job (or ends it as its stop
    /// flag asks: a cancellation the full disk refuses to record pauses again).
    void requeueForSpace(const RunTicket& ticket, std::string why);

    Scheduler& scheduler_;
    ProgressBus& bus_;
    JobStore& store_;
    const ArtefactFiles& files_;
    ExecutorConfig config_;
    std::map<JobKind, std::unique_ptr<JobRunner>> runners_;
    std::vector<std::thread> slots_;
    std::mutex failuresMutex_;
    std::map<JobId, int> spaceFailures_;  ///< storage failures in a row, per job
};

}  // namespace rhizo::server
