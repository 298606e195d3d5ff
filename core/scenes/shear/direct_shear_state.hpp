#pragma once
/// The state of a direct shear in progress (internal to core/scenes): what ShearRun<D> holds,
/// saves and restores. Plain data; the bodies are named by stable id.

#include <cstdint>
#include <vector>

#include "core/scenes/shear/direct_shear.hpp"
#include "core/scenes/shear/direct_shear_layout.hpp"

namespace rhizo {

template <int D>
struct ShearState {
    DirectShearSpec<D> spec;
    // The box, as start() found it.
    BodySet lowerFrame;
    BodySet upperFrame;
    std::uint64_t platen = 0;  ///< wall index
    double area = 0.0;         ///< [m²] (2D: m per m)
    double splitHeight = 0.0;  ///< [m]
    /// Bonded bodies (root nodes) above and below the plane at the start, and all of them, when
    /// a bond crosses it.
    BodySet rootAbove;
    BodySet rootBelow;
    BodySet rootAll;
    std::vector<Vec<D>> start;         ///< every body's position at the start, by stable id [m]
    Vec<D> rootAxis = Vec<D>::Zero();  ///< lowest root node to highest at the start, unit
    // Running state.
    DirectShearResult result;  ///< series, steps, crossing bonds, Wu–Waldron; finalised by result()
    double x0 = 0.0;           ///< the upper frame's first body at the start, axis 0 [m]
    double y0 = 0.0;           ///< the platen at the start, axis D−1 [m]
    double u = 0.0;            ///< horizontal displacement [m]
    double sampleStart = 0.0;    ///< u at the start of the interval [m]
    double tauSum = 0.0;         ///< Σ τ over the interval [Pa]
    double sigmaSum = 0.0;       ///< Σ σ over the interval [Pa]
    double bondShearSum = 0.0;   ///< Σ bondShearForce over the interval [N]
    double bondNormalSum = 0.0;  ///< Σ bondNormalForce over the interval [N]
    double rootShearSum = 0.0;   ///< Σ rootShearForce over the interval [N]
    double rootNormalSum = 0.0;  ///< Σ rootNormalForce over the interval [N]
    BodySet upper;               ///< scratch (not saved): the grains above the plane, by stable id
    std::int64_t count = 0;      ///< steps in the interval
    PlatenLoad load;             ///< the platen's servo with the dead load's integral
    bool finished = false;
};

/// The largest diameter of the free bodies that belong to no bond (the soil's grains) [m].
template <int D>
double largestGrain(const WorldState<D>& w);
/// The lower box's faces along axis 0 [m]: the inner sides of its frame's bottom row.
template <int D>
void lowerFaces(const WorldState<D>& w, const BodySet& lowerFrame, double& lo, double& hi);
/// The box's width between the lower frame's faces and its height from the bottom wall to the
/// platen [m].
template <int D>
void boxSize(const WorldState<D>& w, const ShearBox<D>& box, double& width, double& height);
/// Sets up st's root watch (a bond crosses the plane): the root nodes on each side, every
/// body's start position, the roots' axis.
template <int D>
void startRootWatch(const WorldState<D>& w, ShearState<D>& st);
/// Adds one step's root forces to st's sums (ShearSample).
template <int D>
void addRootForces(const WorldState<D>& w, ShearState<D>& st);
/// The roots' mean rise and interfacial slip since the start [m] (ShearSample).
template <int D>
void rootMovement(const WorldState<D>& w, const ShearState<D>& st, double& rise, double& slip);

}  // namespace rhizo
