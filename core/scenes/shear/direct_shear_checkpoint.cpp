/// ShearRun::save/load: the state of a direct shear in progress as a versioned, checksummed
/// buffer (the envelope of core/base/envelope.hpp, magic "RHZOSHER"). Plain-data structs are
/// copied as bytes, padding included: the buffer is a restart file for this build, not an
/// exchange format.

#include <type_traits>

#include "core/base/byte_io.hpp"
#include "core/base/envelope.hpp"
#include "core/scenes/shear/direct_shear.hpp"
#include "core/scenes/shear/direct_shear_state.hpp"

namespace rhizo {

namespace {

constexpr EnvelopeFormat kFormat{
    {'R', 'H', 'Z', 'O', 'S', 'H', 'E', 'R'}, kShearCheckpointVersion, "shear checkpoint"};

static_assert(std::is_trivially_copyable_v<DirectShearSpec<2>>);
static_assert(std::is_trivially_copyable_v<DirectShearSpec<3>>);
static_assert(std::is_trivially_copyable_v<ShearSample>);

/// Every field of the state in one fixed order, for writing (ByteWriter) and reading
/// (ByteReader) alike.
template <class IO, class State>
void visitState(IO& io, State& st) {
    constexpr bool kWrite = std::is_same_v<IO, ByteWriter>;
    auto scalar = [&](auto& v) {
        if constexpr (kWrite) {
            io.put(v);
        } else {
            io.get(v);
        }
    };
    auto vector = [&](auto& v) {
        if constexpr (kWrite) {
            io.putVector(v);
        } else {
            io.getVector(v);
        }
    };
    scalar(st.spec);
    vector(st.lowerFrame.ids);
    vector(st.lowerFrame.mask);
    vector(st.upperFrame.ids);
    vector(st.upperFrame.mask);
    scalar(st.platen);
    scalar(st.area);
    scalar(st.splitHeight);
    vector(st.rootAbove.ids);
    vector(st.rootAbove.mask);
    vector(st.rootBelow.ids);
    vector(st.rootBelow.mask);
    vector(st.rootAll.ids);
    vector(st.rootAll.mask);
    vector(st.start);
    scalar(st.rootAxis);
    DirectShearResult& r =
        st.result;  // only the fields advance() writes; result() derives the rest
    vector(r.series);
    scalar(r.crossingBonds);
    scalar(r.wuWaldron);
    scalar(r.area);
    scalar(r.platenMass);
    scalar(r.steps);
    scalar(r.stepBudgetSpent);
    scalar(st.x0);
    scalar(st.y0);
    scalar(st.u);
    scalar(st.sampleStart);
    scalar(st.tauSum);
    scalar(st.sigmaSum);
    scalar(st.bondShearSum);
    scalar(st.bondNormalSum);
    scalar(st.rootShearSum);
    scalar(st.rootNormalSum);
    scalar(st.count);
    scalar(st.load);
    scalar(st.finished);
}

}  // namespace

template <int D>
std::vector<std::byte> ShearRun<D>::save() const {
    ByteWriter out;
    visitState(out, *s_);
    return sealEnvelope(kFormat, D, out.bytes);
}

template <int D>
Result<ShearRun<D>> ShearRun<D>::load(std::span<const std::byte> bytes) {
    auto payload = openEnvelope(kFormat, D, bytes);
    if (!payload) return payload.status();
    ByteReader in{*payload};
    auto st = std::make_unique<ShearState<D>>();
    visitState(in, *st);
    if (in.failed || in.at != payload->size()) {
        return dataLoss("shear checkpoint: the payload does not match this build's layout");
    }
    if (st->upperFrame.ids.empty()) {
        return dataLoss("shear checkpoint: the upper frame is empty");
    }
    return ShearRun(std::move(st));
}

template std::vector<std::byte> ShearRun<2>::save() const;
template std::vector<std::byte> ShearRun<3>::save() const;
template Result<ShearRun<2>> ShearRun<2>::load(std::span<const std::byte>);
template Result<ShearRun<3>> ShearRun<3>::load(std::span<const std::byte>);

}  // namespace rhizo
