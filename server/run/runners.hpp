#pragma once
/// Job runners that drive the core: specimen preparation, root growth, pullout, direct shear and
/// the sweep summary.
/// Each makes its own World with the job's thread budget (its own TBB arena).
///
/// Specimen: `prepareSpecimen` on the job's thread with a SpecimenControl: progress after every
/// control interval, the stop flag polled every few steps (cancel → CANCELLED, shutdown →
/// re-queued, both between steps), checkpoints ("ckpt-world" + "ckpt-specimen" at one step) at
/// the configured interval, taken at the end of a control interval of the radius expansion or
/// the equilibrium cycles; a re-queued job resumes from its latest checkpoint (resumeSpecimen)
/// and ends bit for bit as an uninterrupted one (a deposition interrupted while laying its
/// layers starts again). Its final World is the "world" artefact growth jobs start from.
/// Growth: GrowthRun::advance in chunks of ~0.1 s wall time; between chunks it checks the stop
/// flag, publishes progress and writes checkpoints ("ckpt-world" + "ckpt-grower" at one step);
/// a re-queued job resumes from its latest checkpoint.
/// Pullout and shear: the same loop over PulloutRun::advance / ShearRun::advance, checkpoints
/// "ckpt-world" + "ckpt-pull" / "ckpt-shear"; a re-queued job resumes from its latest
/// checkpoint. A shear's split box is built and consolidated (buildShearBox) before the loop,
/// polling the stop flag before every step (a cancel ends the job, a shutdown re-queues it to
/// consolidate again). A rooted shear reads its control's peak from the control
/// job's metrics. Pullout and shear keep their final World as "world" too (StreamState reads it),
/// and a pullout's or a rooted shear's roots in it as its trajectories (root_polylines.hpp).
/// Thread-safety: one run per call; runners hold no state between runs.

#include <memory>
#include <optional>
#include <vector>

#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"
#include "server/jobs/job_runner.hpp"

namespace rhizo::server {

std::unique_ptr<JobRunner> makeSpecimenRunner();
std::unique_ptr<JobRunner> makeGrowthRunner(const Limits& limits);
/// Pullout of a grown root (core/scenes/pullout/pullout.hpp) from the input growth's final state.
std::unique_ptr<JobRunner> makePulloutRunner(const Limits& limits);
/// Direct shear (core/scenes/shear/direct_shear.hpp) of the input specimen's or growth's final
/// state.
std::unique_ptr<JobRunner> makeShearRunner(const Limits& limits);
/// The stored spec of a job: its JSON as the submission resolved it.
Result<v1::JobSpec> storedSpec(const JobRecord& job);
/// The stored spec of the specimen a job's world descends from (job `id` itself or its first
/// input, recursively), nullopt when there is none.
std::optional<v1::SpecimenSpec> specimenOf(RunContext& ctx, JobId id);
/// The dimension (2 or 3) of the specimen a job's world descends from, 0 when unknown.
int specimenDimension(RunContext& ctx, JobId id);
/// The box size per axis [m] of that specimen, empty when unknown.
std::vector<double> specimenBoxOf(RunContext& ctx, JobId id);
/// A sweep runs once all its children succeeded and records their summary, a table with one row
/// per child, as series (GetSeries on the sweep; a CLI table joins them on x):
/// - "axis:<field>" per axis of the sweep (its field path, e.g.
///   "axis:pullout.growth.spec.roots[0].diameter_m"): x the child's job number (j-12 → 12),
///   y the child's value of that field (read from its stored spec and its inputs' specs);
/// - "metric:<name>" per metric the children record (all but resumed_from_step), y unit the
///   metric's unit: x the child's job number, y its value. A name recorded with two units (a
///   sweep over the dimension: N/m in 2D, N in 3D) makes one series per unit,
///   "metric:<name> (<unit>)".
/// Every series has x_name "child_job"; a child without a value has no point in that series.
/// Its metrics: "children" (the child count) and "axes" (the axis count). Text results (a
/// pullout's failure mode) stay with the child's GetResult.
std::unique_ptr<JobRunner> makeSweepRunner();

}  // namespace rhizo::server
