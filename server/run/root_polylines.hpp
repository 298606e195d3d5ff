#pragma once
/// A growth's roots as polylines (TrajectoryData, the trajectories table GetTrajectory reads):
/// at the end of the growth, and in a later state of that growth's world — a pulled or sheared
/// one, which keeps every particle id of the grown world — so that a pullout's or a shear's
/// export (VTK roots, CSV trajectories) shows the root as it ends, not as it was grown.
/// Thread-safety: pure functions over the run's context.

#include <vector>

#include "core/scenes/growth/root_growth.hpp"
#include "server/jobs/job_runner.hpp"

namespace rhizo::server {

/// The trajectories as stored: nodes x, y, z (0 in 2D) and radius, in the grower's root order.
template <int D>
std::vector<TrajectoryData> toTrajectoryData(const std::vector<RootTrajectory<D>>& roots);

/// The roots of growth job `growth` (its "grower" artefact) at their nodes in `world`, a state
/// descended from that growth's world; kFailedPrecondition when the growth has no readable
/// grower.
template <int D>
Result<std::vector<TrajectoryData>> rootsIn(RunContext& ctx, JobId growth, const World<D>& world);

}  // namespace rhizo::server
