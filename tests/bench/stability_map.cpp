// rhizo-stability-map: the stability map of issue 17 §2. A small dense bed with a bonded chain
// (tests/bench/stability_run.hpp), in 2D and 3D, run at Δt/Δt_bound ∈ {0.25 … 4} against one
// knob at a time (contact damping, k_t/k_n, rolling friction, bond stiffness; the others at
// their baseline), each run classified (tests/bench/stability_class.hpp) as stable, stopped by
// the watchdog (with its cause), blew up undetected or false alarm. Prints a table per
// dimension and one line per run; writes <figures>/stability_2d.svg and stability_3d.svg.
//
//   rhizo-stability-map [figures-dir = tests/bench/figures] [steps = 2000] [dims = 23]
//   rhizo-stability-map --point <2|3> <knob 0-3> <value> <fraction> <steps>
// The second form traces one run every 100 steps: the ground truth's energy growth over its
// scale S and speed over its bound, and the watchdog's own view: (H − H_min) over check 3's
// scale and over check 4's (the largest kinetic + elastic energy), and the reversal energy R
// (core/integrate/watchdog.hpp) over S. Its fraction is any number, e.g. a Δt in seconds over
// this build's Δt_bound.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "client/cli/svg_writer.hpp"
#include "core/integrate/watchdog.hpp"
#include "tests/bench/stability_run.hpp"

namespace rhizo::bench {
namespace {

const std::vector<double> kFractions = {0.25, 0.5, 0.75, 1.0, 1.25, 1.5,
                                        1.75, 2.0, 2.25, 2.5, 3.0,  4.0};

struct Axis {
    Knob knob;
    std::vector<double> values;
};

const std::vector<Axis> kAxes = {
    {Knob::kDamping, {0.0, 0.1, 0.2, 0.5, 0.9}},
    {Knob::kStiffnessRatio, {0.2, 0.4, 0.7, 1.0}},
    {Knob::kRollingFriction, {0.0, 0.1, 0.3, 1.0}},
    {Knob::kBondStiffness, {0.25, 1.0, 4.0, 16.0}},
};

struct MapRun {
    Knob knob;
    double value;
    double fraction;
    double bound;
    RunRecord record;
};

char classLetter(const RunRecord& r) {
    switch (classify(r)) {
        case RunClass::kStable:
            return 'S';
        case RunClass::kStoppedByWatchdog:
            return 'W';
        case RunClass::kUndetected:
            return 'U';
        case RunClass::kFalseAlarm:
            return 'F';
    }
    return '?';
}

/// "W:e" etc.: the class, and the watchdog's cause by its first letter.
std::string cell(const RunRecord& r) {
    std::string s(1, classLetter(r));
    const std::string cause = watchdogCause(r);
    if (!cause.empty()) s += ":" + cause.substr(0, 1);
    return s;
}

template <int D>
std::vector<MapRun> sweep(std::int64_t steps) {
    std::vector<MapRun> runs;
    std::printf("\n### %dD: %s\n\n| knob | value | Δt_bound [s] | binding |", D,
                D == 2 ? "300 disks" : "294 spheres");
    for (double f : kFractions) std::printf(" %g |", f);
    std::printf("\n|---|---|---|---|");
    for (std::size_t k = 0; k < kFractions.size(); ++k) std::printf("---|");
    std::printf("\n");
    for (const Axis& axis : kAxes) {
        for (double value : axis.values) {
            const SettledBed bed = settleBed<D>(axis.knob, value);
            if (!bed.error.empty()) {
                std::printf("| %s | %g | settling failed: %s |\n", knobName(axis.knob), value,
                            bed.error.c_str());
                continue;
            }
            std::printf("| %s | %g | %.3g | %s |", knobName(axis.knob), value, bed.bound,
                        bed.binding.c_str());
            for (double f : kFractions) {
                runs.push_back({axis.knob, value, f, bed.bound, runPoint<D>(bed, f, steps)});
                std::printf(" %s |", cell(runs.back().record).c_str());
                std::fflush(stdout);
            }
            std::printf("\n");
        }
    }
    return runs;
}

void printRuns(int dim, const std::vector<MapRun>& runs) {
    std::printf(
        "\n%dD runs: knob value fraction class cause alarm_step breach_step "
        "energy_growth/S max_speed/bound out_of_box | first alarm\n",
        dim);
    for (const MapRun& m : runs) {
        const RunRecord& r = m.record;
        std::printf("%dD %-16s %-5g %-5g %-11s %-10s %6lld %6lld %10.3g %10.3g %3lld | %.160s\n",
                    dim, knobName(m.knob), m.value, m.fraction, runClassName(classify(r)),
                    watchdogCause(r).c_str(), static_cast<long long>(r.watchdogStep),
                    static_cast<long long>(r.breachStep),
                    (r.energyMax - r.energyStart) / r.energyScale, r.maxSpeed / r.speedBound,
                    static_cast<long long>(r.outOfBox), r.watchdogMessage.c_str());
    }
}

void summary(int dim, const std::vector<MapRun>& runs) {
    int counts[4] = {0, 0, 0, 0};
    for (const MapRun& m : runs) ++counts[static_cast<int>(classify(m.record))];
    std::printf(
        "\n%dD: %zu runs: %d stable, %d stopped by the watchdog, %d undetected, "
        "%d false alarms\n",
        dim, runs.size(), counts[0], counts[1], counts[2], counts[3]);
}

// --- the figure ---------------------------------------------------------------------------

constexpr double kPanelW = 420, kPanelH = 250, kMarginL = 70, kMarginT = 50, kGap = 70;

struct Panel {
    double x0, y0;  // top-left of the plot area [px]
    std::vector<double> values;
    double xOf(double fraction) const {
        return x0 + (std::log2(fraction) + 2.2) / 4.4 * kPanelW;  // 0.25 … 4 on a log axis
    }
    double yOf(std::size_t row) const {
        return y0 + kPanelH - (static_cast<double>(row) + 0.5) / values.size() * kPanelH;
    }
};

void marker(cli::SvgWriter& svg, double x, double y, const RunRecord& r) {
    switch (classify(r)) {
        case RunClass::kStable:
            svg.circle(x, y, 6, "#2a9d3f", "stable");
            break;
        case RunClass::kStoppedByWatchdog:
            svg.rect(x - 6, y - 6, 12, 12, "#e07b00", "none", "stopped");
            svg.text(x, y + 4, watchdogCause(r).substr(0, 1), "cause", "middle", 10);
            break;
        case RunClass::kUndetected:
            svg.line(x - 8, y - 8, x + 8, y + 8, "#c00000", 3, "undetected");
            svg.line(x - 8, y + 8, x + 8, y - 8, "#c00000", 3, "undetected");
            break;
        case RunClass::kFalseAlarm:
            svg.polyline({{x, y - 8}, {x + 8, y + 6}, {x - 8, y + 6}, {x, y - 8}}, "#7b2cbf", 3,
                         "false_alarm");
            break;
    }
}

void drawPanel(cli::SvgWriter& svg, const Panel& p, const Axis& axis,
               const std::vector<MapRun>& runs) {
    svg.beginGroup("panel", {{"knob", knobName(axis.knob)}});
    svg.rect(p.x0, p.y0, kPanelW, kPanelH, "none", "#888888");
    for (double f : kFractions) {
        svg.line(p.xOf(f), p.y0 + kPanelH, p.xOf(f), p.y0 + kPanelH + 4, "#444444");
        svg.text(p.xOf(f), p.y0 + kPanelH + 16, cli::shortNumber(f), "tick", "middle", 10);
    }
    for (std::size_t k = 0; k < p.values.size(); ++k) {
        svg.text(p.x0 - 6, p.yOf(k) + 4, cli::shortNumber(p.values[k]), "tick", "end", 10);
    }
    // The bound (the critical estimate) and the world's limit, safetyFactor 0.8 × it.
    svg.line(p.xOf(1.0), p.y0, p.xOf(1.0), p.y0 + kPanelH, "#1f4e9c", 2, "bound");
    svg.line(p.xOf(0.8), p.y0, p.xOf(0.8), p.y0 + kPanelH, "#7fa6e0", 1, "limit");
    svg.text(p.xOf(1.0) + 3, p.y0 + 12, "Δt_bound", "label", "start", 10);
    svg.text(p.xOf(0.8) - 3, p.y0 + 12, "0.8×", "label", "end", 10);
    for (const MapRun& m : runs) {
        if (m.knob != axis.knob) continue;
        for (std::size_t k = 0; k < p.values.size(); ++k) {
            if (p.values[k] == m.value) marker(svg, p.xOf(m.fraction), p.yOf(k), m.record);
        }
    }
    svg.text(p.x0 + kPanelW / 2, p.y0 + kPanelH + 34, "Δt / Δt_bound", "axis", "middle", 11);
    svg.text(p.x0 - 48, p.y0 + kPanelH / 2, knobName(axis.knob), "axis", "middle", 11, -90);
    svg.endGroup();
}

void legend(cli::SvgWriter& svg, double y) {
    RunRecord stable, stopped, missed, alarm;
    stopped.watchdogStopped = alarm.watchdogStopped = true;
    stopped.finite = missed.finite = false;
    stopped.watchdogMessage = "energy grew without work";
    alarm.watchdogMessage = "overlap";
    const std::pair<const RunRecord*, const char*> items[] = {
        {&stable, "stable"},
        {&stopped,
         "stopped by the watchdog (e energy, p period-2, n non-finite, o overlap, r rebuild)"},
        {&missed, "blew up undetected"},
        {&alarm, "false alarm"}};
    double x = kMarginL;
    for (const auto& [r, label] : items) {
        marker(svg, x, y, *r);
        svg.text(x + 12, y + 4, label, "legend", "start", 11);
        x += std::string(label).size() * 6.2 + 40;
    }
}

void writeFigure(int dim, const std::vector<MapRun>& runs, std::int64_t steps,
                 const std::string& path) {
    const double width = kMarginL + 2 * kPanelW + kGap + 30;
    const double height = kMarginT + 2 * (kPanelH + kGap) + 30;
    cli::SvgWriter svg(width, height);
    svg.text(width / 2, 24,
             "Stability map, " + std::to_string(dim) +
                 "D: " + (dim == 2 ? "300 disks, an 8-disk" : "294 spheres, a 7-sphere") +
                 " bonded chain, " + std::to_string(steps) + " steps per run (rhizo-stability-map)",
             "title", "middle", 14);
    for (std::size_t k = 0; k < kAxes.size(); ++k) {
        Panel p{kMarginL + (k % 2) * (kPanelW + kGap), kMarginT + (k / 2) * (kPanelH + kGap),
                kAxes[k].values};
        drawPanel(svg, p, kAxes[k], runs);
    }
    legend(svg, height - 22);
    std::ofstream(path) << svg.finish();
    std::printf("wrote %s\n", path.c_str());
}

template <int D>
int tracePoint(Knob knob, double value, double fraction, std::int64_t steps) {
    const SettledBed bed = settleBed<D>(knob, value);
    if (!bed.error.empty()) {
        std::printf("settling failed: %s\n", bed.error.c_str());
        return 1;
    }
    auto world = World<D>::loadCheckpoint(bed.checkpoint, 1);
    if (!world || !world->setTimeStep(fraction * bed.bound)) return 1;
    RunRecord r;
    startRecord(*world, r);
    std::printf(
        "%dD %s = %g, dt = %g x %.4g s (%s); S = %.4g J, speed bound %.4g m/s, "
        "watchdog scale %.4g J\n",
        D, knobName(knob), value, fraction, bed.bound, bed.binding.c_str(), r.energyScale,
        r.speedBound, world->state().watchdog.energyScale);
    std::printf(
        "step (E-E0)/S max_speed/bound (H-Hmin)/wd_scale (H-Hmin)/spring_scale reversal/S "
        "dt/estimate\n");
    for (std::int64_t k = 1; k <= steps; ++k) {
        const Status s = world->step();
        if (!s)
            std::printf("alarm at step %lld: %.200s\n", static_cast<long long>(k),
                        s.message().c_str());
        if (k % 100 != 0 && s) continue;
        const auto& w = world->state();
        const EnergyReport e = world->energy();
        const double h = e.kinetic + e.contactElastic + e.bondElastic + e.gravitational -
                         w.watchdog.externalWork;
        const BedSample<D> b = sampleBed(*world);
        // Check 4's view: the growth over the springs' scale, and the reversal energy over S.
        const double springScale = std::fmax(w.watchdog.springScale, w.watchdog.externalWork);
        std::printf("%5lld %10.3g %10.3g %10.3g %10.3g %10.3g %8.3g\n", static_cast<long long>(k),
                    (b.energy - r.energyStart) / r.energyScale, b.maxSpeed / r.speedBound,
                    (h - w.watchdog.minHamiltonian) / w.watchdog.energyScale,
                    (h - w.watchdog.minHamiltonian) / springScale,
                    reversalEnergy(w) / r.energyScale, w.timeStep / world->criticalStep().timeStep);
        if (!b.finite) break;  // past an alarm, as runPoint goes on
    }
    return 0;
}

}  // namespace
}  // namespace rhizo::bench

int main(int argc, char** argv) {
    using namespace rhizo::bench;
    if (argc == 7 && std::string(argv[1]) == "--point") {
        const Knob knob = static_cast<Knob>(std::stoi(argv[3]));
        const double value = std::stod(argv[4]), fraction = std::stod(argv[5]);
        const std::int64_t steps = std::stoll(argv[6]);
        return argv[2][0] == '3' ? tracePoint<3>(knob, value, fraction, steps)
                                 : tracePoint<2>(knob, value, fraction, steps);
    }
    const std::string dir = argc > 1 ? argv[1] : "tests/bench/figures";
    const std::int64_t steps = argc > 2 ? std::stoll(argv[2]) : 2000;
    const std::string dims = argc > 3 ? argv[3] : "23";
    for (const char d : dims) {
        const int dim = d - '0';
        if (dim != 2 && dim != 3) continue;
        const auto runs = dim == 2 ? sweep<2>(steps) : sweep<3>(steps);
        summary(dim, runs);
        printRuns(dim, runs);
        writeFigure(dim, runs, steps, dir + "/stability_" + std::to_string(dim) + "d.svg");
    }
    return 0;
}
