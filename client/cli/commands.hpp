#pragma once
/// The subcommands of `rhizo`, each one or two RPCs; every one returns the process's exit code
/// (client/cli/errors.hpp) and prints failures to stderr.

#include <map>
#include <string>
#include <vector>

#include "client/cli/connection.hpp"
#include "client/cli/output.hpp"

namespace rhizo::cli {

struct SubmitOptions {
    std::string file;
    std::vector<std::string> labels;  ///< key=value
    std::string idempotencyKey;
    bool watch = false;
};

/// Reads the spec file and the labels into `req` (before any connection); the exit code.
int prepareSubmit(const SubmitOptions& o, v1::SubmitJobRequest* req);
int submitJob(Connection& c, const v1::SubmitJobRequest& req, bool watch);
/// Streams the job's events until it ends; kExitJobUnsuccessful unless it SUCCEEDED.
int watchJob(Connection& c, const std::string& id);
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
