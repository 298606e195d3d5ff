// The chart's arithmetic and drawing (speed_accuracy_chart.hpp).

#include "tests/bench/speed_accuracy_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace rhizo::bench {

namespace {

bool isKnobPoint(const ChartPoint& r) {
    return !r.failed && r.knob != "reference" && r.knob != "replica";
}

std::string num(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", v);
    return text;
}

/// Log axis from 10^lo to 10^hi onto [a, b] pixels.
struct LogAxis {
    double lo, hi, a, b;
    double at(double v) const { return a + (std::log10(v) - lo) / (hi - lo) * (b - a); }
};

LogAxis decades(double vmin, double vmax, double a, double b) {
    double lo = std::floor(std::log10(vmin));
    double hi = std::ceil(std::log10(vmax));
    if (hi <= lo) hi = lo + 1.0;
    return {lo, hi, a, b};
}

const char* colourOf(const std::string& knob) {
    static const std::map<std::string, const char*> kColours = {
        {"preset", "#000000"},
        {"replica", "#999999"},
        {"time_step_fraction", "#1f77b4"},
        {"mass_scale", "#d62728"},
        {"stiffness_scale", "#2ca02c"},
        {"dormant_margin_m", "#9467bd"},
        {"skin_m", "#8c564b"},
        {"pull_velocity_m_per_s", "#ff7f0e"}};
    const auto it = kColours.find(knob);
    return it == kColours.end() ? "#17becf" : it->second;
}

void axisTicks(std::ostringstream& s, const LogAxis& x, const LogAxis& y, double x0, double y0) {
    for (double e = x.lo; e <= x.hi + 1e-9; e += 1.0) {
        const double px = x.at(std::pow(10.0, e));
        s << "<line x1='" << px << "' y1='" << y0 << "' x2='" << px << "' y2='" << y0 + 5
          << "' stroke='black'/><text x='" << px << "' y='" << y0 + 18
          << "' text-anchor='middle' font-size='11'>" << num(std::pow(10.0, e)) << "</text>\n";
    }
    for (double e = y.lo; e <= y.hi + 1e-9; e += 1.0) {
        const double py = y.at(std::pow(10.0, e));
        s << "<line x1='" << x0 - 5 << "' y1='" << py << "' x2='" << x0 << "' y2='" << py
          << "' stroke='black'/><text x='" << x0 - 8 << "' y='" << py + 4
          << "' text-anchor='end' font-size='11'>" << num(std::pow(10.0, e)) << "</text>\n";
    }
}

}  // namespace

double chaosFloor(const std::vector<ChartPoint>& rows) {
    std::vector<double> peaks;
    for (const auto& r : rows) {
        if (!r.failed && (r.knob == "reference" || r.knob == "replica"))
            peaks.push_back(r.peakForce);
    }
    if (peaks.size() < 2) return 0.0;
    double mean = 0.0;
    for (double p : peaks) mean += p;
    mean /= static_cast<double>(peaks.size());
    double var = 0.0;
    for (double p : peaks) var += (p - mean) * (p - mean);
    var /= static_cast<double>(peaks.size() - 1);
    return mean != 0.0 ? std::sqrt(var) / std::fabs(mean) : 0.0;
}

std::vector<std::size_t> paretoFront(const std::vector<ChartPoint>& rows) {
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < rows.size(); ++k) {
        if (isKnobPoint(rows[k])) order.push_back(k);
    }
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return rows[a].wallSeconds < rows[b].wallSeconds;
    });
    // Fastest first, a point is on the front when it is more accurate than every faster one.
    std::vector<std::size_t> front;
    double best = INFINITY;
    for (std::size_t k : order) {
        if (rows[k].error < best) {
            front.push_back(k);
            best = rows[k].error;
        }
    }
    return front;
}

std::string chartCsv(const std::vector<ChartPoint>& rows, double floor) {
    std::ostringstream s;
    s << "knob,value,wall_s,cpu_s,peak_force,rel_error,failure_mode,same_mode,steps,active_bodies,"
         "chaos_floor\n";
    for (const auto& r : rows) {
        s << r.knob << ',' << r.value << ',' << num(r.wallSeconds) << ',' << num(r.cpuSeconds)
          << ',' << num(r.peakForce) << ',' << num(r.error) << ',' << (r.failed ? "failed" : r.mode)
          << ',' << (r.sameMode ? 1 : 0) << ',' << r.steps << ',' << r.activeBodies << ','
          << num(floor) << '\n';
    }
    return s.str();
}

std::string chartSvg(const std::vector<ChartPoint>& rows, double floor, const std::string& title) {
    constexpr double kW = 760, kH = 500, x0 = 70, x1 = 560, y0 = 440, y1 = 50;
    constexpr double kMinError = 1e-4;  // errors below it are drawn at it
    double tmin = INFINITY, tmax = 0.0, emax = floor;
    double refTime = 0.0;
    for (const auto& r : rows) {
        if (r.failed) continue;
        tmin = std::min(tmin, r.wallSeconds);
        tmax = std::max(tmax, r.wallSeconds);
        emax = std::max(emax, r.error);
        if (r.knob == "reference") refTime = r.wallSeconds;
    }
    if (!(tmax > 0.0)) return "<svg xmlns='http://www.w3.org/2000/svg'/>\n";
    const LogAxis x = decades(tmin, tmax, x0, x1);
    const LogAxis y = decades(kMinError, std::max(emax, 10 * kMinError), y0, y1);
    std::ostringstream s;
    s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kW << "' height='" << kH
      << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='white'/>\n";
    s << "<text x='" << (x0 + x1) / 2 << "' y='25' text-anchor='middle' font-size='14'>" << title
      << "</text>\n";
    if (floor > 0.0) {  // the chaos floor: errors below it are the replicas' own scatter
        const double py = y.at(std::max(floor, kMinError));
        s << "<rect x='" << x0 << "' y='" << py << "' width='" << x1 - x0 << "' height='" << y0 - py
          << "' fill='#dddddd' opacity='0.6'/>\n<text x='" << x1 - 4 << "' y='" << py - 4
          << "' text-anchor='end' font-size='11' fill='#555'>chaos floor " << num(100 * floor)
          << " %</text>\n";
    }
    s << "<rect x='" << x0 << "' y='" << y1 << "' width='" << x1 - x0 << "' height='" << y0 - y1
      << "' fill='none' stroke='black'/>\n";
    axisTicks(s, x, y, x0, y0);
    s << "<text x='" << (x0 + x1) / 2 << "' y='" << kH - 20
      << "' text-anchor='middle' font-size='12'>wall time of the pull [s], 2 threads</text>\n"
      << "<text x='18' y='" << (y0 + y1) / 2 << "' transform='rotate(-90 18 " << (y0 + y1) / 2
      << ")' text-anchor='middle' font-size='12'>relative error of the peak force [-]</text>\n";
    if (refTime > 0.0) {
        const double px = x.at(refTime);
        s << "<line x1='" << px << "' y1='" << y1 << "' x2='" << px << "' y2='" << y0
          << "' stroke='#444' stroke-dasharray='4 3'/><text x='" << px + 3 << "' y='" << y1 + 12
          << "' font-size='10'>converged reference</text>\n";
    }
    const auto front = paretoFront(rows);
    s << "<polyline fill='none' stroke='#000' stroke-width='1.5' points='";
    for (std::size_t k : front)
        s << x.at(rows[k].wallSeconds) << ',' << y.at(std::max(rows[k].error, kMinError)) << ' ';
    s << "'/>\n";
    std::vector<std::string> legend;
    for (const auto& r : rows) {
        if (r.failed || r.knob == "reference") continue;
        const double px = x.at(r.wallSeconds), py = y.at(std::max(r.error, kMinError));
        const char* c = colourOf(r.knob);
        if (r.knob == "preset") {
            s << "<rect x='" << px - 5 << "' y='" << py - 5 << "' width='10' height='10' fill='"
              << c << "'/><text x='" << px + 7 << "' y='" << py - 6 << "' font-size='10'>"
              << r.value << "</text>\n";
        } else {
            s << "<circle cx='" << px << "' cy='" << py << "' r='4' fill='"
              << (r.sameMode ? c : "white") << "' stroke='" << c << "'/>\n";
        }
        if (std::find(legend.begin(), legend.end(), r.knob) == legend.end())
            legend.push_back(r.knob);
    }
    double ly = y1 + 10;
    for (const auto& knob : legend) {
        s << "<circle cx='" << x1 + 20 << "' cy='" << ly << "' r='4' fill='" << colourOf(knob)
          << "'/><text x='" << x1 + 30 << "' y='" << ly + 4 << "' font-size='11'>" << knob
          << "</text>\n";
        ly += 18;
    }
    s << "<text x='" << x1 + 12 << "' y='" << ly + 8
      << "' font-size='10'>open: other failure mode</text>\n"
      << "<text x='" << x1 + 12 << "' y='" << ly + 22
      << "' font-size='10'>line: Pareto front</text>\n</svg>\n";
    return s.str();
}

}  // namespace rhizo::bench
