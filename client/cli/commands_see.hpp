#pragma once
/// `rhizo plot` and `rhizo export`: what a job's results look like (SVG drawn by the client)
/// and the files other tools read (RSML, VTK XML, CSV). Both read the service only: GetJob,
/// GetSeries, GetTrajectory and the StreamState stream. Each returns the process's exit code
/// (client/cli/errors.hpp) and prints failures to stderr.

#include <CLI/CLI.hpp>
#include <string>

#include "client/cli/connection.hpp"
#include "rhizo/v1/jobs.pb.h"

namespace rhizo::cli {

struct PlotOptions {
    std::string id;
    std::string series;  ///< a series name, "roots", "displacement", or a sweep's metric
    std::string x;       ///< a sweep's axis field (default: its first axis that is no seed)
    std::string output;  ///< the SVG file; "" = <id>.svg, "-" = stdout
    /// Other jobs whose same series are drawn in each panel beside the job's (a,b): curves only.
    std::string with;
};

struct ExportOptions {
    std::string id;
    std::string format;  ///< rsml, vtk or csv
    std::string output;  ///< the file (rsml, csv) or directory (vtk); "" = named after the job
    std::string series;  ///< csv: one series, "trajectory" or "" (every series, long form)
};

/// Adds `plot` / `export` with their options and help (an example each) to `app`.
CLI::App* addPlotCommand(CLI::App& app, PlotOptions& o);
CLI::App* addExportCommand(CLI::App& app, ExportOptions& o);

int plotJob(Connection& c, const PlotOptions& o);
int exportJob(Connection& c, const ExportOptions& o);

/// kExitOk when `job` succeeded; else prints that it has nothing to `what` yet (or ever, when
/// it failed or was cancelled) and returns kExitNotFound.
int requireSucceeded(const v1::Job& job, const std::string& what);

/// Writes `text` to `path` ("-" = stdout); false with `*error` naming the file and why.
bool writeText(const std::string& path, const std::string& text, std::string* error);

}  // namespace rhizo::cli
