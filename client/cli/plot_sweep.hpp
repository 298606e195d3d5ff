#pragma once
/// A sweep's summary (its "axis:<field>" and "metric:<name>" series, joined on the child job)
/// as one chart: the metric against one axis, mean ± standard error over the children that
/// share that axis value (the other axes: the seeds). Thread-safety: pure.

#include <string>
#include <vector>

#include "client/cli/plot_chart.hpp"
#include "rhizo/v1/service.pb.h"

namespace rhizo::cli {

/// `metric` ("peak_force" or "metric:peak_force"; "" = the first metric); `axis` a field path
/// ("" = the first axis whose field does not end in "seed"). False, with `*error` naming the
/// choices, when either is not in the summary.
bool sweepPanel(const v1::GetSeriesResponse& summary, const std::string& metric,
                const std::string& axis, ChartPanel* out, std::string* error);

/// One panel per metric of `metrics`, a comma-separated list (`--series a,b`: a figure of a
/// study's responses stacked against the same axis; "" = the first metric alone). False, with
/// `*error` from sweepPanel, at the first metric or axis not in the summary; `*out` then holds
/// the panels before it.
bool sweepPanels(const v1::GetSeriesResponse& summary, const std::string& metrics,
                 const std::string& axis, std::vector<ChartPanel>* out, std::string* error);

}  // namespace rhizo::cli
