#pragma once
// The speed–accuracy chart of `rhizo-speed-accuracy` (speed_accuracy.cpp): its rows, the chaos
// floor of the replicas, the Pareto front, and the CSV and SVG it writes. Pure functions of the
// rows (no simulation here).

#include <string>
#include <vector>

namespace rhizo::bench {

/// One pull of the chart: a knob at one value (or a preset, the reference, a replica).
struct ChartPoint {
    std::string knob;          ///< "reference", "replica", "preset", or the knob's spec field name
    std::string value;         ///< the knob's value as text ("16", "balanced")
    double wallSeconds = 0.0;  ///< wall time of the pull [s]
    double cpuSeconds = 0.0;   ///< CPU time of the pull, all threads [s] (a loaded machine)
    double peakForce = 0.0;    ///< [N] (2D: N/m)
    double error = 0.0;        ///< |peak − reference peak| / reference peak [-]
    std::string mode;          ///< failure mode ("sliding", ...)
    bool sameMode = true;      ///< the reference's failure mode
    long long steps = 0;
    long long activeBodies = 0;
    bool failed = false;  ///< the pull failed (watchdog, ...): `mode` holds the message
};

/// The replicas' scatter: the sample standard deviation of the peaks of the reference and its
/// replicas over their mean [-] (0 with fewer than two).
double chaosFloor(const std::vector<ChartPoint>& rows);

/// Indices of the rows on the Pareto front (no other row both faster and more accurate), knob
/// points and presets only, fastest first.
std::vector<std::size_t> paretoFront(const std::vector<ChartPoint>& rows);

std::string chartCsv(const std::vector<ChartPoint>& rows, double floor);

/// Error against wall time, log–log: every knob's points, the presets, the Pareto front, the
/// chaos floor as a band, the reference's wall time as a line.
std::string chartSvg(const std::vector<ChartPoint>& rows, double floor, const std::string& title);

}  // namespace rhizo::bench
