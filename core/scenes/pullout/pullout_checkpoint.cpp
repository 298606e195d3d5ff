/// PulloutRun<D>::save/load: the state of a pull in progress as a versioned, checksummed buffer
/// (the envelope of core/base/envelope.hpp, magic "RHZOPULL"). Plain-data structs are copied
/// as bytes, padding included: the buffer is a restart file for this build, not an exchange
/// format. Any field added to a struct written here (PulloutSample, the estimates) changes the
/// layout: raise kFormat's version with it, so that an older buffer is refused by name.
/// Version 3: the shaft stress in each sample and in the estimates, the estimates field by field.

#include <cstring>
#include <type_traits>

#include "core/base/byte_io.hpp"
#include "core/base/envelope.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/pullout/pullout_state.hpp"

namespace rhizo {

namespace {

constexpr EnvelopeFormat kFormat{{'R', 'H', 'Z', 'O', 'P', 'U', 'L', 'L'}, 3, "pullout checkpoint"};

struct Out : ByteWriter {
    void putSet(const BodySet& s) {
        putVector(s.ids);
        putVector(s.mask);
    }
};

struct In : ByteReader {
    void getSet(BodySet& s) {
        getVector(s.ids);
        getVector(s.mask);
    }
};

/// The fields of a spec, in a fixed order (the clamp's id list is a vector).
template <int D>
void putSpec(Out& o, const PulloutSpec<D>& s) {
    o.put(s.clamp.root);
    o.put(s.clamp.nodes);
    o.putVector(s.clamp.particles);
    o.put(s.directionMode);
    o.put(s.direction);
    o.put(s.velocity);
    o.put(s.maxDisplacement);
    o.put(s.stopWhenOut);
    o.put(s.stopForceFraction);
    o.put(s.sampleInterval);
    o.put(s.maxSteps);
    o.put(s.quasiStaticLimit);
}

template <int D>
void getSpec(In& in, PulloutSpec<D>& s) {
    in.get(s.clamp.root);
    in.get(s.clamp.nodes);
    in.getVector(s.clamp.particles);
    in.get(s.directionMode);
    in.get(s.direction);
    in.get(s.velocity);
    in.get(s.maxDisplacement);
    in.get(s.stopWhenOut);
    in.get(s.stopForceFraction);
    in.get(s.sampleInterval);
    in.get(s.maxSteps);
    in.get(s.quasiStaticLimit);
}

/// The estimates field by field, in a fixed order (`scalar` writes or reads one field).
template <class Scalar>
void visitEstimates(Scalar&& scalar, PulloutEstimates& e) {
    scalar(e.normalStress);
    scalar(e.friction);
    scalar(e.interfaceShear);
    scalar(e.diameter);
    scalar(e.embeddedLength);
    scalar(e.slipCapacity);
    scalar(e.rootNormalStress);
    scalar(e.rootShaftNormalStress);
    scalar(e.rootInterfaceShear);
    scalar(e.rootSlipCapacity);
    scalar(e.breakCapacity);
    scalar(e.criticalLength);
    scalar(e.predicted);
}

/// Setup and running state: the same field order for writing (IO = Out) and reading (In).
template <int D, class IO, class State>
void visitState(IO& io, State& st) {
    auto scalar = [&](auto& v) {
        if constexpr (std::is_same_v<IO, Out>) {
            io.put(v);
        } else {
            io.get(v);
        }
    };
    auto vector = [&](auto& v) {
        if constexpr (std::is_same_v<IO, Out>) {
            io.putVector(v);
        } else {
            io.getVector(v);
        }
    };
    auto set = [&](auto& v) {
        if constexpr (std::is_same_v<IO, Out>) {
            io.putSet(v);
        } else {
            io.getSet(v);
        }
    };
    auto& s = st.setup;
    vector(s.nodes);
    set(s.clamp);
    set(s.roots);
    vector(s.segmentBonds);
    vector(s.arcLength);
    scalar(s.direction);
    scalar(s.soil);
    scalar(s.segmentLength);
    scalar(s.diameter);
    scalar(s.clampStart);
    scalar(s.tipStart);
    scalar(s.breaksAtStart);
    visitEstimates(scalar, s.estimates);
    auto& r = st.result;
    vector(r.series);
    scalar(r.peakForce);
    scalar(r.displacementAtPeak);
    scalar(r.energy);
    scalar(r.firstBreak);
    scalar(r.brokenBonds);
    vector(r.tensionAtPeak);
    scalar(r.stop);
    scalar(r.rootOut);
    scalar(r.direction);
    vector(r.clamped);
    scalar(r.soilSurface);
    scalar(r.diameter);
    scalar(r.segmentLength);
    scalar(r.steps);
    visitEstimates(scalar, r.estimates);
    scalar(r.rootNormalStressAtPeak);
    scalar(r.rootShaftNormalStressAtPeak);
    scalar(st.u);
    scalar(st.sampleStart);
    scalar(st.forceSum);
    scalar(st.count);
    scalar(st.lastForce);
    scalar(st.seenBreaks);
    scalar(st.finished);
}

}  // namespace

template <int D>
std::vector<std::byte> PulloutRun<D>::save() const {
    Out o;
    putSpec(o, s_->spec);
    visitState<D>(o, *s_);
    return sealEnvelope(kFormat, D, o.bytes);
}

template <int D>
Result<PulloutRun<D>> PulloutRun<D>::load(std::span<const std::byte> bytes) {
    auto payload = openEnvelope(kFormat, D, bytes);
    if (!payload) return payload.status();
    In in{*payload};
    auto st = std::make_unique<PullState<D>>();
    getSpec(in, st->spec);
    visitState<D>(in, *st);
    if (in.failed || in.at != payload->size()) {
        return dataLoss("pullout checkpoint: the payload does not match this build's layout");
    }
    return PulloutRun(std::move(st));
}

template std::vector<std::byte> PulloutRun<2>::save() const;
template std::vector<std::byte> PulloutRun<3>::save() const;
template Result<PulloutRun<2>> PulloutRun<2>::load(std::span<const std::byte>);
template Result<PulloutRun<3>> PulloutRun<3>::load(std::span<const std::byte>);

}  // namespace rhizo
