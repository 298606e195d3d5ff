/// SpecimenRun: the preparation machine (preparation.hpp) behind the scene-driver shape, and its
/// save/load. The buffer (the envelope of core/base/envelope.hpp, magic "RHZOSRUN") holds the
/// phase, the spec, and — past a deposition not yet run, which restarts from its spec — the
/// world's checkpoint with the preparation state ("RHZOSPEC", as a checkpoint hook gets it) or,
/// once finished, the preparation friction. Plain-data fields are copied as bytes: a restart
/// file for this build, not an exchange format.

#include <chrono>
#include <type_traits>

#include "core/base/byte_io.hpp"
#include "core/base/envelope.hpp"
#include "core/scenes/scene_run.hpp"
#include "core/scenes/specimen/preparation.hpp"

namespace rhizo {

template <int D>
struct SpecimenRunState {
    SpecimenSpec<D> spec;
    SpecimenControl control;
    Preparation<D> prep;
    std::chrono::steady_clock::time_point start;
};

namespace {

constexpr EnvelopeFormat kFormat{
    {'R', 'H', 'Z', 'O', 'S', 'R', 'U', 'N'}, 1, "specimen run checkpoint"};

/// The spec's fields in a fixed order (IO = ByteWriter or ByteReader).
template <int D, class IO, class Spec>
void visitSpec(IO& io, Spec& s) {
    auto f = [&](auto& v) {
        if constexpr (std::is_same_v<IO, ByteWriter>) {
            io.put(v);
        } else {
            io.get(v);
        }
    };
    f(s.box);
    f(s.sizes.minDiameter);
    f(s.sizes.maxDiameter);
    if constexpr (std::is_same_v<IO, ByteWriter>) {
        io.putVector(s.sizes.fractions);
    } else {
        io.getVector(s.sizes.fractions);
    }
    f(s.density);
    f(s.porosity);
    f(s.soil);
    f(s.wall);
    f(s.method);
    f(s.equilibriumRatio);
    f(s.preparationStress);
    f(s.localDamping);
    f(s.lowerFriction);
    f(s.gravity);
    f(s.gravityAcceleration);
    f(s.confiningStress);
    f(s.seed);
    f(s.threads);
    f(s.maxSteps);
    f(s.timeStepFraction);
}

/// The run's state around `prep`, whose spec and control point into it.
template <int D>
std::unique_ptr<SpecimenRunState<D>> wrap(const SpecimenSpec<D>& spec,
                                          const SpecimenControl& control, Preparation<D> prep) {
    auto st = std::unique_ptr<SpecimenRunState<D>>(
        new SpecimenRunState<D>{spec, control, std::move(prep), std::chrono::steady_clock::now()});
    st->prep.spec = &st->spec;
    st->prep.control = &st->control;
    return st;
}

Status malformed() { return dataLoss("specimen run checkpoint: the payload is malformed"); }

}  // namespace

template <int D>
SpecimenRun<D>::SpecimenRun(std::unique_ptr<SpecimenRunState<D>> state) : s_(std::move(state)) {}
template <int D>
SpecimenRun<D>::SpecimenRun(SpecimenRun&&) noexcept = default;
template <int D>
SpecimenRun<D>& SpecimenRun<D>::operator=(SpecimenRun&&) noexcept = default;
template <int D>
SpecimenRun<D>::~SpecimenRun() = default;

template <int D>
Result<SpecimenRun<D>> SpecimenRun<D>::start(const SpecimenSpec<D>& spec,
                                             const SpecimenControl& control) {
    RHIZO_RETURN_IF_ERROR(validateSpecimenSpec(spec));
    // Built against the caller's spec and control, then pointed at the run's own copies.
    Result<Preparation<D>> made = startPreparation(spec, control);
    if (!made) return made.status();
    return SpecimenRun(wrap(spec, control, std::move(made.value())));
}

template <int D>
Status SpecimenRun<D>::advance(World<D>& world, std::int64_t steps,
                               const SpecimenProgressHook& progress) {
    Preparation<D>& p = s_->prep;
    if (&world != &p.world) {
        return invalidArgument("specimen: advance drives the run's own world (SpecimenRun::world)");
    }
    p.sliceProgress = &progress;
    const std::int64_t from = world.state().step;
    Status status = Status::ok();
    do {
        status = preparationInterval(p);
    } while (status && p.prep.phase != PreparationState::kDone &&
             p.world.state().step - from < steps);
    p.sliceProgress = nullptr;
    return status;
}

template <int D>
bool SpecimenRun<D>::finished() const noexcept {
    return s_->prep.prep.phase == PreparationState::kDone;
}

template <int D>
SpecimenSummary<D> SpecimenRun<D>::result() const {
    return summarizePreparation(s_->prep, s_->start);
}

template <int D>
World<D>& SpecimenRun<D>::world() noexcept {
    return s_->prep.world;
}

template <int D>
const World<D>& SpecimenRun<D>::world() const noexcept {
    return s_->prep.world;
}

template <int D>
std::vector<std::byte> SpecimenRun<D>::save() const {
    const Preparation<D>& p = s_->prep;
    ByteWriter out;
    out.put(p.prep.phase);
    visitSpec<D>(out, s_->spec);
    if (p.prep.phase != PreparationState::kDeposition) {
        out.putVector(p.world.saveCheckpoint());
        if (p.prep.phase == PreparationState::kDone) {
            out.put(p.preparationFriction);
        } else {
            out.putVector(savePreparation(p));
        }
    }
    return sealEnvelope(kFormat, D, out.bytes);
}

template <int D>
Result<SpecimenRun<D>> SpecimenRun<D>::load(std::span<const std::byte> bytes,
                                            const SpecimenControl& control, int threads) {
    auto payload = openEnvelope(kFormat, D, bytes);
    if (!payload) return payload.status();
    ByteReader in{*payload};
    std::uint8_t phase = 0;
    SpecimenSpec<D> spec;
    in.get(phase);
    visitSpec<D>(in, spec);
    if (in.failed || phase > PreparationState::kDone) return malformed();
    if (threads > 0) spec.threads = threads;
    if (Status s = validateSpecimenSpec(spec); !s) {
        return dataLoss("specimen run checkpoint: its spec is not valid: " + s.message());
    }
    if (phase == PreparationState::kDeposition) {
        if (in.at != payload->size()) return malformed();
        return start(spec, control);
    }
    std::vector<std::byte> world, state;
    in.getVector(world);
    double friction = 0.0;
    if (phase == PreparationState::kDone) {
        in.get(friction);
    } else {
        in.getVector(state);
    }
    if (in.failed || in.at != payload->size()) return malformed();
    if (phase != PreparationState::kDone) {
        Result<Preparation<D>> resumed = resumeRun(spec, world, state, control);
        if (!resumed) return resumed.status();
        return SpecimenRun(wrap(spec, control, std::move(resumed.value())));
    }
    Result<World<D>> loaded = World<D>::loadCheckpoint(world, spec.threads);
    if (!loaded) return loaded.status();
    Preparation<D> done{.spec = &spec,
                        .world = std::move(loaded.value()),
                        .preparationFriction = friction,
                        .massMin = 0.0,
                        .stiffnessMax = 0.0,
                        .control = &control,
                        .fraction = 1.0};
    done.prep.phase = PreparationState::kDone;
    return SpecimenRun(wrap(spec, control, std::move(done)));
}

template class SpecimenRun<2>;
template class SpecimenRun<3>;

static_assert(SceneRun<SpecimenRun<2>, 2>);
static_assert(SceneRun<SpecimenRun<3>, 3>);

}  // namespace rhizo
