/// GrowthRun<D>::save/load: the grower's state as a versioned, checksummed buffer.
/// Layout: the envelope of core/base/envelope.hpp with magic "RHZOGROW". Scalars, vectors and
/// arrays of them are copied as bytes; structs with padding (the specs, the tip samples) are
/// written field by field, so that two identical runs write identical buffers. Version 8: the
/// direction rule's density factor (densityExponent, loosest/densestSolidFraction). Version 7: per
/// root its expansion work (the part of the growth work radial expansion did). Version 6: the specs
/// and tip samples field by field (version 5 copied them whole, uninitialised padding included).
/// Version 5 introduced the least-cost direction rule (DirectionRule without lookAhead and
/// stallLimit, with candidates and growingZoneStiffness; per root the last segment's heading, the
/// stall origin and the headings tried). Older buffers are refused by the envelope's version check,
/// which names both versions.

#include <cstdint>
#include <optional>
#include <vector>

#include "core/base/byte_io.hpp"
#include "core/base/envelope.hpp"
#include "core/scenes/growth/root_growth.hpp"

namespace rhizo {

namespace {

constexpr EnvelopeFormat kFormat{{'R', 'H', 'Z', 'O', 'G', 'R', 'O', 'W'}, 8, "growth checkpoint"};

using Out = ByteWriter;
using In = ByteReader;

/// Calls f on every field of a root spec but its seed, in the layout's order (`Spec` is
/// RootSpec<D> or const RootSpec<D>).
template <class Spec, class F>
void specFields(Spec& r, F&& f) {
    f(r.direction);
    f(r.diameter);
    f(r.taper);
    f(r.segmentLength);
    f(r.totalLength);
    f(r.elongationRate);
    auto& m = r.material;
    f(m.density);
    f(m.bond.modulus);
    f(m.bond.stiffnessRatio);
    f(m.bond.tensileStrength);
    f(m.bond.cohesion);
    f(m.bond.frictionAngle);
    f(m.bond.radiusMultiplier);
    f(m.bond.momentFactor);
    f(m.soilFriction);
    f(m.soilRollingFriction);
    auto& rule = r.rule;
    f(rule.gravitropism);
    f(rule.growthPressure);
    f(rule.maxTurn);
    f(rule.candidates);
    f(rule.growingZoneStiffness);
    f(rule.deflectLimit);
    f(rule.densityExponent);
    f(rule.loosestSolidFraction);
    f(rule.densestSolidFraction);
    auto& e = r.expansion;
    f(e.initialFraction);
    f(e.increment);
    f(e.relaxSteps);
    f(e.maxStrainPerStep);
    auto& b = r.branching;
    f(b.enabled);
    f(b.basalZone);
    f(b.spacing);
    f(b.apicalZone);
    f(b.insertionAngle);
    f(b.maxOrder);
    f(b.lateralLength);
    f(b.diameterRatio);
    f(b.lateralGravitropism);
    f(r.anchorBase);
}

template <class Sample, class F>
void sampleFields(Sample& t, F&& f) {
    f(t.step);
    f(t.length);
    f(t.axial);
    f(t.lateral);
    f(t.stalled);
    f(t.turn);
}

template <int D>
void putSpec(Out& o, const RootSpec<D>& r) {
    o.put(static_cast<std::uint8_t>(r.seed.has_value()));
    o.put(r.seed.value_or(Vec<D>::Zero()));
    specFields(r, [&](const auto& v) { o.put(v); });
}

template <int D>
void getSpec(In& in, RootSpec<D>& r) {
    std::uint8_t hasSeed = 0;
    Vec<D> seed = Vec<D>::Zero();
    in.get(hasSeed);
    in.get(seed);
    r.seed = hasSeed ? std::optional<Vec<D>>(seed) : std::nullopt;
    specFields(r, [&](auto& v) { in.get(v); });
}

template <int D>
void putSpecs(Out& o, const std::vector<RootSpec<D>>& specs) {
    o.put(static_cast<std::uint64_t>(specs.size()));
    for (const RootSpec<D>& r : specs) putSpec(o, r);
}

/// Reads a count of at most `limit` items, then each; a larger count fails the reader.
template <class T, class Read>
void getEach(In& in, std::vector<T>& v, std::size_t limit, Read&& read) {
    std::uint64_t n = 0;
    in.get(n);
    if (in.failed || n > limit) {
        in.failed = true;
        return;
    }
    v.resize(static_cast<std::size_t>(n));
    for (T& item : v) read(item);
}

void putSamples(Out& o, const std::vector<TipSample>& samples) {
    o.put(static_cast<std::uint64_t>(samples.size()));
    for (const TipSample& t : samples) sampleFields(t, [&](const auto& v) { o.put(v); });
}

void getSamples(In& in, std::vector<TipSample>& samples) {
    getEach(in, samples, in.bytes.size() - in.at,
            [&](TipSample& t) { sampleFields(t, [&](auto& v) { in.get(v); }); });
}

}  // namespace

template <int D>
std::vector<std::byte> GrowthRun<D>::save() const {
    Out o;
    o.put(spec_.maxTimeStep);
    o.put(spec_.maxSteps);
    o.put(spec_.gravitropismDirection);
    putSpecs(o, spec_.roots);
    o.putVector(isRootMaterial_);
    o.put(static_cast<std::uint64_t>(roots_.size()));
    for (const Root& r : roots_) {
        putSpec(o, r.spec);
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
        putSamples(o, r.tipHistory);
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
    getEach(in, g.spec_.roots, payload.size(), [&](RootSpec<D>& r) { getSpec(in, r); });
    in.getVector(g.isRootMaterial_);
    std::uint64_t count = 0;
    in.get(count);
    if (in.failed || count > payload.size())
        return dataLoss("growth checkpoint payload is malformed");
    g.roots_.resize(static_cast<std::size_t>(count));
    for (Root& r : g.roots_) {
        getSpec(in, r.spec);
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
        getSamples(in, r.tipHistory);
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
