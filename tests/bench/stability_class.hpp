#pragma once
/// The stability map's classification (issue 17 §2): each run of the map is stable, stopped by
/// the watchdog (with its named cause), blew up undetected (a defect of the watchdog), or a false
/// alarm (the watchdog stopped a run that was stable: also a defect).
///
/// Whether a run was unstable is decided by a ground truth that does not use the watchdog: the
/// run goes on after the watchdog's first alarm (the watchdog reads the state, it does not change
/// it) to its step budget, and over all of it
///   - every position, velocity and spin stayed finite;
///   - the total energy E = kinetic + elastic + gravitational [J] (2D: J/m) of the closed box
///     (fixed walls, no prescribed body: no external work) rose above its starting value by at
///     most `kEnergyGrowth` × the physical scale S = E_kin,0 + E_el,0 + M·g·R̄ (the bed lifted by
///     one mean radius). Dissipation only lowers E; a stable explicit scheme keeps it within
///     O(Δt²) of E_0, far below S; an unstable mode multiplies it;
///   - no body moved faster than the free fall over the box height plus the fastest body at the
///     start, √(2·g·H) + v_max,0 [m/s], times `kSpeedMargin`;
///   - no body left the wall box by more than its radius.
/// Thread-safety: pure functions.

#include <cstdint>
#include <string>

namespace rhizo::bench {

/// Allowed energy growth over the run, in units of the physical scale S [-].
inline constexpr double kEnergyGrowth = 1.0;
/// Margin on the free-fall speed bound [-].
inline constexpr double kSpeedMargin = 2.0;

/// What one run of the map measured.
struct RunRecord {
    std::int64_t stepsAsked = 0;     ///< the run's step budget
    std::int64_t stepsRun = 0;       ///< steps taken (fewer when the state went non-finite)
    bool finite = true;              ///< the state stayed finite
    double energyStart = 0.0;        ///< E_0 [J] (2D: J/m)
    double energyMax = 0.0;          ///< the largest E sampled [J]
    double energyScale = 0.0;        ///< S [J], > 0
    double maxSpeed = 0.0;           ///< the largest body speed sampled [m/s]
    double speedBound = 0.0;         ///< √(2gH) + v_max,0 [m/s]
    std::int64_t outOfBox = 0;       ///< bodies found outside the wall box (largest count)
    std::int64_t breachStep = -1;    ///< the first sampled step that broke the ground truth
    bool watchdogStopped = false;    ///< World::step returned kUnstable at least once
    std::int64_t watchdogStep = -1;  ///< the step of the first alarm, −1 = none
    std::string watchdogMessage;     ///< the first alarm's message
};

enum class RunClass {
    kStable,             ///< ran its steps, energy bounded, no watchdog alarm
    kStoppedByWatchdog,  ///< unstable by the ground truth, and the watchdog stopped it
    kUndetected,         ///< unstable by the ground truth, no alarm: a defect
    kFalseAlarm,         ///< stable by the ground truth, but the watchdog stopped it: a defect
};

inline const char* runClassName(RunClass c) noexcept {
    switch (c) {
        case RunClass::kStable:
            return "stable";
        case RunClass::kStoppedByWatchdog:
            return "stopped";
        case RunClass::kUndetected:
            return "undetected";
        case RunClass::kFalseAlarm:
            return "false_alarm";
    }
    return "?";
}

/// The ground truth: which of its criteria the run broke ("" when none), the first of
/// "non-finite", "energy", "speed", "out of box".
inline std::string groundTruthBreach(const RunRecord& r) {
    if (!r.finite) return "non-finite";
    if (r.energyMax - r.energyStart > kEnergyGrowth * r.energyScale) return "energy";
    if (r.maxSpeed > kSpeedMargin * r.speedBound) return "speed";
    if (r.outOfBox > 0) return "out of box";
    return "";
}

inline bool groundTruthUnstable(const RunRecord& r) { return !groundTruthBreach(r).empty(); }

inline RunClass classify(const RunRecord& r) {
    const bool unstable = groundTruthUnstable(r);
    if (unstable) return r.watchdogStopped ? RunClass::kStoppedByWatchdog : RunClass::kUndetected;
    return r.watchdogStopped ? RunClass::kFalseAlarm : RunClass::kStable;
}

/// The watchdog's named cause, from its message: "non-finite", "overlap", "energy" (energy grew
/// without work), "period-2" (a period-2 oscillation, the watchdog's check 4), "rebuild" (the
/// neighbour build refused a non-finite position), else "other"; "" when it did not stop the run.
inline std::string watchdogCause(const RunRecord& r) {
    if (!r.watchdogStopped) return "";
    const std::string& m = r.watchdogMessage;
    if (m.find("non-finite state of") != std::string::npos) return "non-finite";
    if (m.find("overlap") != std::string::npos) return "overlap";
    if (m.find("energy grew without work") != std::string::npos) return "energy";
    if (m.find("period-2 oscillation") != std::string::npos) return "period-2";
    if (m.find("blew up before the neighbour-list build") != std::string::npos) return "rebuild";
    return "other";
}

/// True when the watchdog's message blames the time step (its "likely cause: time step ... x
/// the critical estimate" when Δt is above the estimate).
inline bool watchdogBlamesTimeStep(const RunRecord& r) {
    return r.watchdogMessage.find("likely cause: time step") != std::string::npos;
}

}  // namespace rhizo::bench
