#pragma once
/// The subcommands of `rhizo`, each one or two RPCs; every one returns the process's exit code
/// (client/cli/errors.hpp) and prints failures to stderr.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "client/cli/connection.hpp"
#include "client/cli/output.hpp"

namespace CLI {
class App;
}

namespace rhizo::cli {

/// Subcommands kept in a file of their own (commands_spec.cpp, commands_table.cpp): main adds
/// them to the command line, then runs the one that was parsed.
class CommandGroup {
  public:
    virtual ~CommandGroup() = default;
    virtual void add(CLI::App& app) = 0;
    /// Whether one of the group's commands was on the command line.
    virtual bool parsed() const = 0;
    /// Its work before any connection (files, examples); the exit code, or −1 to go on to `run`.
    virtual int prepare() { return -1; }
    virtual int run(Connection& c) = 0;
};

/// `spec example|explain|check` (commands_spec.cpp).
std::unique_ptr<CommandGroup> makeSpecCommands();
/// `table SWEEP` and `compare JOB...` (commands_table.cpp).
std::unique_ptr<CommandGroup> makeTableCommands();

/// How `watch` shows a job (commands_watch.cpp).
struct WatchOptions {
    std::string output = "auto";  ///< auto (bars on a terminal, else json) | json | text
    double refreshSeconds = 0.0;  ///< 0 = 0.5 s for bars, 5 s for a line per job when piped
};

struct SubmitOptions {
    std::string file;                 ///< "-" = standard input
    std::vector<std::string> sets;    ///< path=value (spec_override.hpp)
    std::vector<std::string> labels;  ///< key=value
    std::string idempotencyKey;
    bool watch = false;
    WatchOptions watchOptions;
};

/// Reads the spec file and the labels into `req` (before any connection); the exit code.
int prepareSubmit(const SubmitOptions& o, v1::SubmitJobRequest* req);
int submitJob(Connection& c, const v1::SubmitJobRequest& req, bool watch,
              const WatchOptions& w = {});
/// Follows the job (and the inputs it waits on, a sweep's children) until it ends;
/// kExitJobUnsuccessful unless it SUCCEEDED, 130 when stopped by Ctrl-C.
int watchJob(Connection& c, const std::string& id, const WatchOptions& o = {});
/// Cancels and prints the state after the cancel (waiting a little for a running job to stop).
int cancelJob(Connection& c, const std::string& id);

int getJob(Connection& c, const std::string& id, Format f);
/// Every page when `all`; the listing is printed once, as one table.
int listJobs(Connection& c, v1::ListJobsRequest req, bool all, Format f);
int getResult(Connection& c, const std::string& id, Format f);
/// csv takes one series: refused (naming them) when the job has several and `name` is empty.
int getSeries(Connection& c, const std::string& id, const std::string& name, Format f);
/// NOT_FOUND (on stderr) when the job has no trajectories.
int getTrajectory(Connection& c, const std::string& id, Format f);
int health(Connection& c);

}  // namespace rhizo::cli
