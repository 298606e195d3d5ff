#include "server/run/root_polylines.hpp"

namespace rhizo::server {

template <int D>
std::vector<TrajectoryData> toTrajectoryData(const std::vector<RootTrajectory<D>>& roots) {
    std::vector<TrajectoryData> out;
    for (const auto& t : roots) {
        TrajectoryData d{t.root,   t.parent,     t.attachNode, t.order,
                         t.length, t.tortuosity, {},           t.stoppedBySoil};
        for (std::size_t k = 0; k < t.positions.size(); ++k) {
            d.nodes.push_back({t.positions[k][0], t.positions[k][1],
                               D == 3 ? t.positions[k][D - 1] : 0.0, t.radii[k]});
        }
        out.push_back(std::move(d));
    }
    return out;
}

template <int D>
Result<std::vector<TrajectoryData>> rootsIn(RunContext& ctx, JobId growth, const World<D>& world) {
    auto bytes = ctx.artefact(growth, "grower");
    if (!bytes) {
        return failedPrecondition("growth " + formatJobId(growth) + " has no readable grower");
    }
    auto grower = GrowthRun<D>::load(bytes->second);
    if (!grower) return grower.status();
    return toTrajectoryData<D>(grower->trajectories(world));
}

template std::vector<TrajectoryData> toTrajectoryData<2>(const std::vector<RootTrajectory<2>>&);
template std::vector<TrajectoryData> toTrajectoryData<3>(const std::vector<RootTrajectory<3>>&);
template Result<std::vector<TrajectoryData>> rootsIn<2>(RunContext&, JobId, const World<2>&);
template Result<std::vector<TrajectoryData>> rootsIn<3>(RunContext&, JobId, const World<3>&);

}  // namespace rhizo::server
