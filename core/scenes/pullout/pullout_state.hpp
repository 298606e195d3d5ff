#pragma once
/// The state of a pull in progress (internal to core/scenes): what PulloutRun<D> holds, saves and
/// restores. Plain data; the bodies are named by stable id.

#include <cstdint>
#include <vector>

#include "core/observe/body_forces.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/pullout/pullout_analysis.hpp"

namespace rhizo {

/// Everything the pull resolves once at the start.
template <int D>
struct PullSetup {
    std::vector<ParticleId> nodes;  ///< the pulled root's nodes, base first
    BodySet clamp;
    BodySet roots;                           ///< every node of every root
    std::vector<std::int32_t> segmentBonds;  ///< bond per consecutive pair, −1 if none intact
    std::vector<double> arcLength;           ///< of each segment's midpoint from the base [m]
    Vec<D> direction = Vec<D>::Zero();
    SoilState soil;
    double segmentLength = 0.0;  ///< [m]
    double diameter = 0.0;       ///< [m]
    Vec<D> clampStart = Vec<D>::Zero();
    Vec<D> tipStart = Vec<D>::Zero();
    std::uint64_t breaksAtStart = 0;
    PulloutEstimates estimates;
};

template <int D>
struct PullState {
    PulloutSpec<D> spec;
    PullSetup<D> setup;
    PulloutResult<D> result;   ///< the curve and the running sums; finalised by result()
    double u = 0.0;            ///< clamp displacement [m]
    double sampleStart = 0.0;  ///< u at the start of the interval [m]
    double forceSum = 0.0;     ///< Σ pull force over the interval [N]
    std::int64_t count = 0;    ///< steps in the interval
    double lastForce = 0.0;    ///< pull force of the previous step [N]
    std::uint64_t seenBreaks = 0;
    bool finished = false;
};

/// The clamped ids of a valid spec.
template <int D>
inline std::vector<ParticleId> clampedIds(const RootTrajectory<D>& root, const ClampSpec& c) {
    if (!c.particles.empty()) return c.particles;
    return {root.nodes.begin(), root.nodes.begin() + c.nodes};
}

}  // namespace rhizo
