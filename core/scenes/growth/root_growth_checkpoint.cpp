/// GrowthRun<D>::save/load: the grower's state as a versioned, checksummed buffer.
/// Layout: the envelope of core/base/envelope.hpp with magic "RHZOGROW". Specs are plain data and
/// are copied as bytes (padding included; the buffer is a restart file for this build, not an
/// exchange format). Version 6: per root its expansion work (the part of the growth work radial
/// expansion did). Version 5: the least-cost direction rule (DirectionRule without lookAhead
/// and stallLimit, with candidates and growingZoneStiffness; per root the last segment's
/// heading, the stall origin and the headings tried). Version 5 (growth work without the
/// expansion's) and older buffers are refused by the envelope's version check.

#include <cstring>

#include "core/base/byte_io.hpp"
#include "core/base/envelope.hpp"
#include "core/scenes/growth/root_growth.hpp"

namespace rhizo {

namespace {

constexpr EnvelopeFormat kFormat{{'R', 'H', 'Z', 'O', 'G', 'R', 'O', 'W'}, 6, "growth checkpoint"};

using Out = ByteWriter;
using In = ByteReader;

}  // namespace

template <int D>
std::vector<std::byte> GrowthRun<D>::save() const {
    Out o;
    o.put(spec_.maxTimeStep);
    o.put(spec_.maxSteps);
    o.put(spec_.gravitropismDirection);
    o.putVector(spec_.roots);
    o.putVector(isRootMaterial_);
    o.put(static_cast<std::uint64_t>(roots_.size()));
    for (const Root& r : roots_) {
        o.put(r.spec);
        o.put(r.segment);
        o.put(r.material);
        o.put(r.bondParam);
        o.putVector(r.nodes);
        o.putVector(r.target);
        o.putVector(r.level);
        o.putVector(r.wait);
        o.putVector(r.done);
        o.putVector(r.held);
        o.put(r.heading);
        o.put(r.length);
        o.put(r.order);
        o.put(r.parent);
        o.put(r.attachNode);
        o.put(r.cap);
        o.put(r.capRadius);
        o.put(r.capMaterial);
        o.put(r.lastNode);
        o.put(r.nextPoint);
        o.put(r.goal);
        o.put(r.capVelocity);
        o.put(r.finalSegment);
        o.put(r.stalling);
        o.put(r.heldSteps);
        o.put(r.deflections);
        o.put(r.stallFrom);
        o.putVector(r.tried);
        o.put(r.stopped);
        o.put(r.capHeld);
        o.put(r.headingPending);
        o.put(r.segmentHeading);
        o.put(r.nextBranchAt);
        o.putVector(r.tipHistory);
        o.put(r.growthWork);
        o.put(r.expansionWork);
    }
    return sealEnvelope(kFormat, D, o.bytes);
}

template <int D>
Result<GrowthRun<D>> GrowthRun<D>::load(std::span<const std::byte> bytes) {
    auto opened = openEnvelope(kFormat, D, bytes);
    if (!opened) return opened.status();
    const std::span<const std::byte> payload = *opened;
    In in{payload};
    GrowthRun g;
    in.get(g.spec_.maxTimeStep);
    in.get(g.spec_.maxSteps);
    in.get(g.spec_.gravitropismDirection);
    in.getVector(g.spec_.roots);
    in.getVector(g.isRootMaterial_);
    std::uint64_t count = 0;
    in.get(count);
    if (in.failed || count > payload.size())
        return dataLoss("growth checkpoint payload is malformed");
    g.roots_.resize(static_cast<std::size_t>(count));
    for (Root& r : g.roots_) {
        in.get(r.spec);
        in.get(r.segment);
        in.get(r.material);
        in.get(r.bondParam);
        in.getVector(r.nodes);
        in.getVector(r.target);
        in.getVector(r.level);
        in.getVector(r.wait);
        in.getVector(r.done);
        in.getVector(r.held);
        in.get(r.heading);
        in.get(r.length);
        in.get(r.order);
        in.get(r.parent);
        in.get(r.attachNode);
        in.get(r.cap);
        in.get(r.capRadius);
        in.get(r.capMaterial);
        in.get(r.lastNode);
        in.get(r.nextPoint);
        in.get(r.goal);
        in.get(r.capVelocity);
        in.get(r.finalSegment);
        in.get(r.stalling);
        in.get(r.heldSteps);
        in.get(r.deflections);
        in.get(r.stallFrom);
        in.getVector(r.tried);
        in.get(r.stopped);
        in.get(r.capHeld);
        in.get(r.headingPending);
        in.get(r.segmentHeading);
        in.get(r.nextBranchAt);
        in.getVector(r.tipHistory);
        in.get(r.growthWork);
        in.get(r.expansionWork);
        if (!in.failed && (r.target.size() != r.nodes.size() || r.level.size() != r.nodes.size() ||
                           r.wait.size() != r.nodes.size() || r.done.size() != r.nodes.size() ||
                           r.held.size() != r.nodes.size())) {
            return dataLoss("growth checkpoint root arrays differ in length");
        }
    }
    if (in.failed || in.at != payload.size())
        return dataLoss("growth checkpoint payload is malformed");
    return g;
}

template std::vector<std::byte> GrowthRun<2>::save() const;
template std::vector<std::byte> GrowthRun<3>::save() const;
template Result<GrowthRun<2>> GrowthRun<2>::load(std::span<const std::byte>);
template Result<GrowthRun<3>> GrowthRun<3>::load(std::span<const std::byte>);

}  // namespace rhizo
