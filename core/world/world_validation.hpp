#pragma once
/// Input validation for World creation and mutation. Every check returns a Status whose message
/// names the field path, its value and the allowed range, e.g.
/// "particles[12].radius = -0.001 m: must be finite and > 0".

#include <string>

#include "core/base/status.hpp"
#include "core/world/world.hpp"

namespace rhizo {

template <int D>
Status validateSettings(const WorldSettings<D>& s);
/// The table's shape and symmetry, every entry's bounds (validateContactParams) and, for a valid
/// `model`, its law's own rules (validateLawParams).
template <int D>
Status validateMaterials(const MaterialTable& m, ContactModel model);
template <int D>
Status validateParticle(const ParticleSpec<D>& p, const std::string& path, std::size_t materials);
template <int D>
Status validateWall(const WallSpec<D>& w, const std::string& path, std::size_t materials);
/// Every particle centre must lie on the inner side of every wall.
template <int D>
Status validateInside(const Vec<D>& x, const std::string& path, const WallStore<D>& walls);
/// No two listed pairs (so no two particles within the Verlet cutoff) share a centre: their
/// contact normal would be undefined. Run after a neighbour build.
template <int D>
Status validateDistinctCentres(const WorldState<D>& w);
/// kUnstable naming the first particle with a non-finite position or radius: a blown-up state
/// that must not reach the neighbour grid.
template <int D>
Status checkFiniteBeforeRebuild(const WorldState<D>& w);

}  // namespace rhizo
