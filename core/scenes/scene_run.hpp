#pragma once
/// The one shape of the scene drivers (SpecimenRun, GrowthRun, PulloutRun, ShearRun), so that a
/// caller that runs scenes in slices — a job that checkpoints, reports progress or yields between
/// slices — is written once over it:
///   static Result<R> start(World<D>&, ..., const Spec&)   (the scene's own arguments; not
///                                                           part of the concept)
///   Status advance(World<D>& world, std::int64_t steps, const R::Progress& progress = {})
///   bool finished() const noexcept
///   result() const                                         (the result so far)
///   std::vector<std::byte> save() const                    (the scene's state, beside
///                                                           World::saveCheckpoint of `world`)
///   static Result<R> load(std::span<const std::byte>)
/// `advance` runs up to `steps` steps (a specimen: whole control intervals, see SpecimenRun) and
/// stops early when the scene is finished or on error (a caller stops a run between calls); it
/// is slice-independent: any split of the steps gives the same run bit for bit, and a run
/// loaded from `save` with the world from the checkpoint taken at the same step continues as the
/// uninterrupted one. The world is the caller's (a SpecimenRun owns its own: pass `run.world()`).

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/status.hpp"
#include "core/world/world.hpp"

namespace rhizo {

template <class R, int D>
concept SceneRun = std::movable<R> &&
    requires(R& run, const R& done, World<D>& world, std::int64_t steps,
             const typename R::Progress& progress, std::span<const std::byte> bytes) {
    { run.advance(world, steps) } -> std::same_as<Status>;
    { run.advance(world, steps, progress) } -> std::same_as<Status>;
    { done.finished() }
    noexcept->std::same_as<bool>;
    done.result();
    { done.save() } -> std::same_as<std::vector<std::byte>>;
    { R::load(bytes) } -> std::same_as<Result<R>>;
};

}  // namespace rhizo
