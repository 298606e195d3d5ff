/// savePreparation/loadPreparation/resumeRun: the state of a specimen preparation in progress
/// as a versioned, checksummed buffer (the envelope of core/base/envelope.hpp, magic
/// "RHZOSPEC"), kept beside the world's checkpoint. Scalars are written one by one in a fixed
/// order; the buffer is a restart file for this build, not an exchange format. It records a
/// few spec fields (seed, box, porosity, method) and the world's step so that a state is never
/// paired with another specimen's spec or another step's world.

#include <type_traits>

#include "core/base/byte_io.hpp"
#include "core/base/envelope.hpp"
#include "core/scenes/specimen/preparation.hpp"

namespace rhizo {

namespace {

constexpr EnvelopeFormat kFormat{
    {'R', 'H', 'Z', 'O', 'S', 'P', 'E', 'C'}, 1, "specimen preparation checkpoint"};

/// What identifies the spec a state belongs to.
template <int D>
struct SpecKey {
    std::uint64_t seed = 0;
    Vec<D> box = Vec<D>::Zero();
    double porosity = 0.0;
    std::uint8_t method = 0;

    static SpecKey of(const SpecimenSpec<D>& s) {
        return {s.seed, s.box, s.porosity, static_cast<std::uint8_t>(s.method)};
    }
    bool operator==(const SpecKey& o) const {
        return seed == o.seed && box == o.box && porosity == o.porosity && method == o.method;
    }
};

/// The same field order for writing (IO = ByteWriter) and reading (ByteReader).
template <int D, class IO, class Run>
void visit(IO& io, Run& run, SpecKey<D>& key, std::int64_t& step) {
    auto scalar = [&](auto& v) {
        if constexpr (std::is_same_v<IO, ByteWriter>) {
            io.put(v);
        } else {
            io.get(v);
        }
    };
    scalar(key.seed);
    scalar(key.box);
    scalar(key.porosity);
    scalar(key.method);
    scalar(step);
    auto& p = run.prep;
    scalar(p.phase);
    scalar(p.level);
    scalar(p.scale);
    scalar(p.scale0);
    scalar(p.windowStart);
    scalar(p.windowCount);
    scalar(p.settled);
    scalar(run.preparationFriction);
    scalar(run.massMin);
    scalar(run.stiffnessMax);
    scalar(run.fraction);
    if constexpr (std::is_same_v<IO, ByteWriter>) {
        io.putVector(run.radii);
    } else {
        io.getVector(run.radii);
    }
}

}  // namespace

template <int D>
std::vector<std::byte> savePreparation(const Preparation<D>& run) {
    ByteWriter out;
    SpecKey<D> key = SpecKey<D>::of(*run.spec);
    std::int64_t step = run.world.state().step;
    visit<D>(out, run, key, step);
    return sealEnvelope(kFormat, D, out.bytes);
}

template <int D>
Status loadPreparation(std::span<const std::byte> bytes, Preparation<D>& run) {
    auto payload = openEnvelope(kFormat, D, bytes);
    if (!payload) return payload.status();
    ByteReader in{*payload};
    SpecKey<D> key;
    std::int64_t step = -1;
    visit<D>(in, run, key, step);
    if (in.failed || in.at != payload->size() || run.prep.phase > PreparationState::kEquilibrium) {
        return dataLoss(
            "specimen preparation checkpoint: the payload does not match this build's layout");
    }
    if (!(key == SpecKey<D>::of(*run.spec))) {
        return invalidArgument(
            "specimen preparation checkpoint: written for another spec (seed, box, porosity or "
            "method differ)");
    }
    if (step != run.world.state().step) {
        return dataLoss("specimen preparation checkpoint of step " + std::to_string(step) +
                        " does not belong with a world at step " +
                        std::to_string(run.world.state().step));
    }
    if (run.prep.phase == PreparationState::kExpansion &&
        run.radii.size() != run.world.state().particles.size()) {
        return dataLoss("specimen preparation checkpoint: " + std::to_string(run.radii.size()) +
                        " radii for a world of " +
                        std::to_string(run.world.state().particles.size()) + " bodies");
    }
    return Status::ok();
}

template <int D>
Result<Preparation<D>> resumeRun(const SpecimenSpec<D>& spec, std::span<const std::byte> world,
                                 std::span<const std::byte> state, const SpecimenControl& control) {
    Result<World<D>> loaded = World<D>::loadCheckpoint(world, spec.threads);
    if (!loaded) return loaded.status();
    // The scalars and the radii are read from the state below.
    Preparation<D> run{.spec = &spec,
                       .world = std::move(loaded.value()),
                       .preparationFriction = 0.0,
                       .massMin = 0.0,
                       .stiffnessMax = 0.0,
                       .control = &control,
                       .fraction = 0.0,
                       .radii = {},
                       .prep = {}};
    RHIZO_RETURN_IF_ERROR(loadPreparation(state, run));
    return run;
}

template std::vector<std::byte> savePreparation<2>(const Preparation<2>&);
template std::vector<std::byte> savePreparation<3>(const Preparation<3>&);
template Status loadPreparation<2>(std::span<const std::byte>, Preparation<2>&);
template Status loadPreparation<3>(std::span<const std::byte>, Preparation<3>&);
template Result<Preparation<2>> resumeRun<2>(const SpecimenSpec<2>&, std::span<const std::byte>,
                                             std::span<const std::byte>, const SpecimenControl&);
template Result<Preparation<3>> resumeRun<3>(const SpecimenSpec<3>&, std::span<const std::byte>,
                                             std::span<const std::byte>, const SpecimenControl&);

}  // namespace rhizo
