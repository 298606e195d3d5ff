#pragma once
/// VTK XML files for ParaView (ASCII, VTKFile version 0.1, PolyData):
/// - grains: one vertex per grain, points at the grains' centres (z = 0 in 2D), point data
///   "id" (Int32), "radius" [m], "velocity" [m/s] and, when known, "displacement" [m] (three
///   components each);
/// - roots: one poly-line per root through its nodes, point data "radius" [m], cell data
///   "root", "parent" and "order" (Int32);
/// - a .pvd collection listing the pieces at their states' simulated times (the specimen's
///   grains, then the job's grains and roots: ParaView steps from one state to the other).
/// Thread-safety: pure (the writers write their one file).

#include <string>
#include <vector>

#include "client/cli/state_reader.hpp"
#include "rhizo/v1/service.pb.h"

namespace rhizo::cli {

std::string grainsVtp(const StateData& state);
std::string rootsVtp(const v1::GetTrajectoryResponse& roots);

struct PvdPart {
    std::string file;   ///< relative to the .pvd
    double time = 0.0;  ///< [s]
    int part = 0;
};
std::string pvdCollection(const std::vector<PvdPart>& parts);

}  // namespace rhizo::cli
