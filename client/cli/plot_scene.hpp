#pragma once
/// The scene views of `rhizo plot`, drawn to scale in the vertical plane of the box (axis 0
/// across, the last axis up; a 3D state is cut by the plane y = the roots' mean y, or the box's
/// middle: its roots are projected onto it, its grains drawn as their sections):
/// - the root system over the box outline, every root coloured by its order (the study's
///   Figure 1b), the grains faint behind it when the state is known;
/// - the soil displacement field as a colour map: every grain filled by |u| (viridis) with a
///   colour bar in metres, the roots drawn over it (Figure 3).
/// SVG structure the tests read: <rect class="box">, <g class="axis x-axis|y-axis"> with
/// <text class="axis-label">, <g class="roots" data-roots=N> of N <polyline class="root"
/// data-order=k>, <g class="grains" data-points=N> of N circles (the grains drawn), <g
/// class="colorbar">. Thread-safety: pure functions.

#include <string>

#include "client/cli/state_reader.hpp"
#include "rhizo/v1/service.pb.h"

namespace rhizo::cli {

/// `state` may be null (then the box is that of the roots and no grains are drawn).
std::string rootSystemSvg(const v1::GetTrajectoryResponse& roots, const StateData* state,
                          const std::string& title);

/// `roots` may be empty (a shear, or a pullout: only the grains are drawn).
std::string displacementSvg(const StateData& state, const v1::GetTrajectoryResponse& roots,
                            const std::string& title);

}  // namespace rhizo::cli
