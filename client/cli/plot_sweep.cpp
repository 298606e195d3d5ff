#include "client/cli/plot_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace rhizo::cli {

namespace {

constexpr const char* kAxis = "axis:";
constexpr const char* kMetric = "metric:";

bool startsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

/// The series named `prefix + want`, or the first with `prefix` accepted by `fallback`.
template <class Accept>
const v1::Series* pick(const v1::GetSeriesResponse& summary, const std::string& prefix,
                       std::string want, const Accept& fallback, std::string* names) {
    if (startsWith(want, prefix)) want = want.substr(prefix.size());
    const v1::Series* first = nullptr;
    for (const auto& s : summary.series()) {
        if (!startsWith(s.name(), prefix)) continue;
        const std::string name = s.name().substr(prefix.size());
        *names += (names->empty() ? "" : ", ") + name;
        if (!want.empty() && name == want) return &s;
        if (want.empty() && !first && fallback(name)) first = &s;
    }
    if (want.empty() && !first) {
        for (const auto& s : summary.series()) {
            if (startsWith(s.name(), prefix)) return &s;
        }
    }
    return want.empty() ? first : nullptr;
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

bool sweepPanel(const v1::GetSeriesResponse& summary, const std::string& metric,
                const std::string& axis, ChartPanel* out, std::string* error) {
    std::string metrics, axes;
    const v1::Series* m = pick(
        summary, kMetric, metric, [](const std::string&) { return true; }, &metrics);
    if (!m) {
        *error = "the sweep has no metric '" + metric + "' (its metrics: " + metrics + ")";
        return false;
    }
    const v1::Series* a = pick(
        summary, kAxis, axis, [](const std::string& f) { return !endsWith(f, "seed"); }, &axes);
    if (!a) {
        *error = "the sweep has no axis '" + axis + "' (its axes: " + axes + ")";
        return false;
    }
    std::map<double, double> axisOfChild;
    for (const auto& p : a->points()) axisOfChild[p.x()] = p.y();
    std::map<double, std::vector<double>> groups;  // axis value → the children's metric values
    for (const auto& p : m->points()) {
        auto it = axisOfChild.find(p.x());
        if (it != axisOfChild.end() && std::isfinite(p.y())) groups[it->second].push_back(p.y());
    }
    ChartSeries s;
    s.name = m->name().substr(std::string(kMetric).size());
    s.markers = true;
    for (const auto& [x, ys] : groups) {
        double mean = 0.0;
        for (double y : ys) mean += y;
        mean /= static_cast<double>(ys.size());
        double var = 0.0;
        for (double y : ys) var += (y - mean) * (y - mean);
        const double n = static_cast<double>(ys.size());
        s.points.emplace_back(x, mean);
        s.errors.push_back(ys.size() > 1 ? std::sqrt(var / (n - 1.0) / n) : 0.0);
    }
    out->xLabel = a->name().substr(std::string(kAxis).size());
    out->yLabel = axisLabel(s.name, m->y_unit()) + ", mean ± s.e.";
    out->title = s.name + " against " + out->xLabel;
    out->series.push_back(std::move(s));
    return true;
}

bool sweepPanels(const v1::GetSeriesResponse& summary, const std::string& metrics,
                 const std::string& axis, std::vector<ChartPanel>* out, std::string* error) {
    std::size_t begin = 0;
    do {
        const std::size_t comma = std::min(metrics.find(',', begin), metrics.size());
        ChartPanel panel;
        if (!sweepPanel(summary, metrics.substr(begin, comma - begin), axis, &panel, error)) {
            return false;
        }
        out->push_back(std::move(panel));
        begin = comma + 1;
    } while (begin <= metrics.size());
    return true;
}

}  // namespace rhizo::cli
