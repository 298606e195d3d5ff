// StreamState's source: a job's "world" artefact decoded to the soil grains, and their
// displacement from the specimen the job descends from (matched by stable id: growth, pullout
// and shear keep every id of the specimen they start from).
#include "server/rpc/grain_state.hpp"

#include <unordered_map>

#include "core/observe/soil_metrics.hpp"
#include "core/world/world.hpp"
#include "rhizo/v1/jobs.pb.h"
#include "server/convert/spec_json.hpp"

namespace rhizo::server {

namespace {

constexpr MaterialId kSoil = 0;  ///< the specimen's grains (core/scenes/specimen)

/// The specimen job a job's world descends from: itself, or its first input that is not a
/// shear (a rooted shear's second input is its control), recursively.
Result<JobRecord> specimenOf(JobStore& store, const JobRecord& job) {
    JobRecord at = job;
    for (int depth = 0; depth < 8; ++depth) {
        if (at.kind == JobKind::kSpecimen) return at;
        JobId next = 0;
        for (JobId in : at.inputs) {
            auto up = store.get(in);
            if (up && up->kind != JobKind::kShear) {
                next = in;
                break;
            }
        }
        auto up = next > 0 ? store.get(next) : std::nullopt;
        if (!up) break;
        at = *up;
    }
    return failedPrecondition("job " + formatJobId(job.id) + " descends from no specimen");
}

Result<std::vector<std::byte>> worldBytes(JobStore& store, const ArtefactFiles& files, JobId id) {
    auto row = store.latestArtefact(id, "world");
    if (!row) {
        return failedPrecondition("job " + formatJobId(id) + " stores no final state");
    }
    return files.read(*row);
}

/// Grains of material 0 in stable-id order: dense indices into the store.
template <int D>
std::vector<std::int32_t> grainsById(const ParticleStore<D>& ps) {
    std::vector<std::int32_t> out;
    for (std::size_t id = 0; id < ps.indexOfId.size(); ++id) {
        const std::int32_t k = ps.indexOfId[id];
        if (k >= 0 && static_cast<std::size_t>(k) < ps.size() && ps.material[k] == kSoil) {
            out.push_back(k);
        }
    }
    return out;
}

template <int D>
Result<GrainState> decode(const JobRecord& job, std::span<const std::byte> bytes) {
    auto world = World<D>::loadCheckpoint(bytes, 1);
    if (!world) return world.status();
    const WorldState<D>& w = world->state();
    const auto& ps = w.particles;
    GrainState g;
    g.job = job.id;
    g.dimension = D;
    g.step = w.step;
    g.time = w.time;
    const AxisBox<D> box = wallBox(w);
    for (int a = 0; a < D; ++a) {
        g.boxLo.push_back(box.lo[a]);
        g.boxHi.push_back(box.hi[a]);
    }
    for (std::int32_t k : grainsById(ps)) {
        g.id.push_back(ps.id[k]);
        g.radius.push_back(ps.radius[k]);
        for (int a = 0; a < D; ++a) {
            g.position.push_back(ps.position[k][a]);
            g.velocity.push_back(ps.velocity[k][a]);
        }
    }
    return g;
}

Result<GrainState> decodeAny(const JobRecord& job, int dimension,
                             std::span<const std::byte> bytes) {
    return dimension == 3 ? decode<3>(job, bytes) : decode<2>(job, bytes);
}

/// Fills g.displacement from the reference's grains, matched by stable id (0 when absent).
void addDisplacement(GrainState& g, const GrainState& ref) {
    std::unordered_map<std::int32_t, std::size_t> at;
    at.reserve(ref.grains());
    for (std::size_t k = 0; k < ref.grains(); ++k) at.emplace(ref.id[k], k);
    const auto d = static_cast<std::size_t>(g.dimension);
    g.displacement.assign(g.position.size(), 0.0);
    for (std::size_t k = 0; k < g.grains(); ++k) {
        auto it = at.find(g.id[k]);
        if (it == at.end()) continue;
        for (std::size_t a = 0; a < d; ++a) {
            g.displacement[k * d + a] = g.position[k * d + a] - ref.position[it->second * d + a];
        }
    }
    g.reference = ref.job;
}

/// Fills g.displacement from the job's "displacement" artefact (a DisplacementField, by grain
/// id; 0 for a grain it does not hold); false when the job has none (a pullout, a shear, an
/// older growth), so the caller measures from the reference's state instead.
Result<bool> addStoredDisplacement(GrainState& g, JobStore& store, const ArtefactFiles& files,
                                   JobId reference) {
    const auto row = store.latestArtefact(g.job, "displacement");
    if (!row) return false;
    auto bytes = files.read(*row);
    if (!bytes) return bytes.status();
    v1::DisplacementField field;
    if (!field.ParseFromArray(bytes->data(), static_cast<int>(bytes->size())) ||
        field.dx_m_size() != field.grain_id_size() || field.dy_m_size() != field.grain_id_size() ||
        (g.dimension == 3 && field.dz_m_size() != field.grain_id_size())) {
        return Status(StatusCode::kDataLoss,
                      "artefact " + row->file + " is not a DisplacementField");
    }
    std::unordered_map<std::int64_t, int> at;
    at.reserve(static_cast<std::size_t>(field.grain_id_size()));
    for (int k = 0; k < field.grain_id_size(); ++k) at.emplace(field.grain_id(k), k);
    const auto d = static_cast<std::size_t>(g.dimension);
    g.displacement.assign(g.position.size(), 0.0);
    for (std::size_t k = 0; k < g.grains(); ++k) {
        auto it = at.find(g.id[k]);
        if (it == at.end()) continue;
        const int j = it->second;
        g.displacement[k * d] = field.dx_m(j);
        g.displacement[k * d + 1] = field.dy_m(j);
        if (d == 3) g.displacement[k * d + 2] = field.dz_m(j);
    }
    g.reference = reference;
    g.fromArtefact = true;
    return true;
}

}  // namespace

Result<GrainState> loadGrainState(JobStore& store, const ArtefactFiles& files, JobId id) {
    auto job = id > 0 ? store.get(id) : std::nullopt;
    if (!job) return Status(StatusCode::kNotFound, "no job '" + formatJobId(id) + "'");
    if (job->state != JobState::kSucceeded) {
        return failedPrecondition("job " + formatJobId(id) + " is " + stateName(job->state) +
                                  ": only a succeeded job has a final state");
    }
    if (job->kind == JobKind::kSweep) {
        return failedPrecondition("job " + formatJobId(id) +
                                  " is a sweep: it stores no state (its children do)");
    }
    auto specimen = specimenOf(store, *job);
    if (!specimen) return specimen.status();
    v1::JobSpec spec;
    RHIZO_RETURN_IF_ERROR(fromJson(specimen->specJson, spec, "stored spec"));
    const int dimension = spec.specimen().dimension() == 3 ? 3 : 2;
    auto bytes = worldBytes(store, files, id);
    if (!bytes) return bytes.status();
    auto state = decodeAny(*job, dimension, *bytes);
    if (!state || specimen->id == id) return state;
    auto stored = addStoredDisplacement(*state, store, files, specimen->id);
    if (!stored) return stored.status();
    if (*stored) return state;
    auto refBytes = worldBytes(store, files, specimen->id);
    if (!refBytes) return refBytes.status();
    auto ref = decodeAny(*specimen, dimension, *refBytes);
    if (!ref) return ref.status();
    addDisplacement(*state, *ref);
    return state;
}

}  // namespace rhizo::server
