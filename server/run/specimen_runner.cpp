#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "core/scenes/specimen.hpp"
#include "server/convert/spec_json.hpp"
#include "server/convert/specimen_convert.hpp"
#include "server/run/runners.hpp"

namespace rhizo::server {

namespace {

using Clock = std::chrono::steady_clock;

template <int D>
struct Pending {
    std::mutex mutex;
    std::condition_variable cv;
    std::optional<Result<SpecimenResult<D>>> result;
};

template <int D>
JobOutput specimenOutput(SpecimenResult<D>& r, RunContext& ctx, Status& error) {
    JobOutput out;
    out.metrics = {{"porosity", r.porosity, "1"},
                   {"coordination", r.coordination, "1"},
                   {"mean_stress_pa", r.meanStress, "Pa"},
                   {"unbalanced_ratio", r.unbalancedRatio, "1"},
                   {"max_overlap_ratio", r.maxOverlapRatio, "1"},
                   {"preparation_friction", r.preparationFriction, "1"},
                   {"particles", static_cast<double>(r.particles), "1"},
                   {"steps", static_cast<double>(r.steps), "1"},
                   {"simulated_time_s", r.world.state().time, "s"},
                   {"wall_time_s", r.wallTime, "s"}};
    const auto bytes = r.world.saveCheckpoint();
    auto art = ctx.finalArtefact("world", r.world.state().step, bytes);
    if (!art)
        error = art.status();
    else
        out.artefacts.push_back(*art);
    return out;
}

template <int D>
RunResult runSpecimen(RunContext& ctx, const v1::SpecimenSpec& spec) {
    auto pending = std::make_shared<Pending<D>>();
    std::thread worker([pending, core = toCoreSpecimen<D>(spec, ctx.threads)] {
        auto r = prepareSpecimen(core);
        std::lock_guard lock(pending->mutex);
        pending->result.emplace(std::move(r));
        pending->cv.notify_all();
    });
    const auto t0 = Clock::now();
    std::unique_lock lock(pending->mutex);
    while (!pending->cv.wait_for(lock, std::chrono::milliseconds(100),
                                 [&] { return pending->result.has_value(); })) {
        const StopReason stop = ctx.stopRequested();
        if (stop != StopReason::kNone) {
            lock.unlock();
            worker.detach();  // no cancellation hook in prepareSpecimen: abandon it
            if (stop == StopReason::kCancel)
                return {Outcome::kCancelled, {}, "cancelled by request"};
            return {Outcome::kInterrupted, {}, ""};
        }
        const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
        ctx.progress({0.0, 0, 0.0, -1.0, {{"elapsed_s", elapsed}}});
    }
    lock.unlock();
    worker.join();
    auto& r = *pending->result;
    if (!r) return {Outcome::kFailed, {}, r.status().toString()};
    Status error;
    JobOutput out = specimenOutput(*r, ctx, error);
    if (!error) return {Outcome::kFailed, {}, "writing the specimen state: " + error.message()};
    return {Outcome::kSucceeded, std::move(out), ""};
}

class SpecimenRunner final : public JobRunner {
  public:
    RunResult run(RunContext& ctx) override {
        v1::JobSpec spec;
        if (Status s = fromJson(ctx.job.specJson, spec, "stored spec"); !s) {
            return {Outcome::kFailed, {}, s.message()};
        }
        return spec.specimen().dimension() == 3 ? runSpecimen<3>(ctx, spec.specimen())
                                                : runSpecimen<2>(ctx, spec.specimen());
    }
};

}  // namespace

std::unique_ptr<JobRunner> makeSpecimenRunner() { return std::make_unique<SpecimenRunner>(); }

}  // namespace rhizo::server
