#pragma once
/// A job's stored final state reduced to what StreamState sends: the soil grains (material 0,
/// the specimen's) in stable-id order, with their displacement from the specimen the state
/// descends from: a growth's own "displacement" artefact (its soil response) where it has one,
/// else this state less the specimen's (pullout, shear, a growth from before rhizo-0.3.0).
/// Decoded once per call from the job's "world" artefact (World checkpoint);
/// the compact arrays here are what the stream then cuts into bounded blocks.
/// Thread-safety: pure functions over the store and the artefact directory (both thread-safe).

#include <cstdint>
#include <string>
#include <vector>

#include "core/base/status.hpp"
#include "server/store/artefact_files.hpp"
#include "server/store/job_store.hpp"

namespace rhizo::server {

struct GrainState {
    JobId job = 0;
    int dimension = 2;
    std::int64_t step = 0;
    double time = 0.0;                 ///< simulated time [s]
    std::vector<double> boxLo, boxHi;  ///< the walls' box per axis [m]
    std::vector<std::int32_t> id;      ///< stable ids, ascending
    std::vector<double> position;      ///< [m], `dimension` per grain
    std::vector<double> radius;        ///< [m]
    std::vector<double> velocity;      ///< [m/s], `dimension` per grain
    std::vector<double> displacement;  ///< [m], `dimension` per grain; empty = no reference
    JobId reference = 0;               ///< the specimen job displacements are from, 0 = none
    bool fromArtefact = false;         ///< displacements from the growth's "displacement" artefact

    std::size_t grains() const noexcept { return id.size(); }
};

/// The job's final state: kNotFound for an unknown job, kFailedPrecondition (naming the job and
/// its state) when it has not succeeded or stores no state (a sweep), kDataLoss for a file that
/// does not match its hash or is not a checkpoint.
Result<GrainState> loadGrainState(JobStore& store, const ArtefactFiles& files, JobId id);

}  // namespace rhizo::server
