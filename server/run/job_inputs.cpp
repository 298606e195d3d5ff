// What a runner reads of its job and its inputs' stored records: the stored spec, and the
// specimen its world descends from.
#include "server/convert/spec_json.hpp"
#include "server/convert/specimen_convert.hpp"
#include "server/run/runners.hpp"

namespace rhizo::server {

Result<v1::JobSpec> storedSpec(const JobRecord& job) {
    v1::JobSpec spec;
    RHIZO_RETURN_IF_ERROR(fromJson(job.specJson, spec, "stored spec"));
    return spec;
}

std::optional<v1::SpecimenSpec> specimenOf(RunContext& ctx, JobId id) {
    for (int depth = 0; depth < 8; ++depth) {
        auto job = ctx.record(id);
        if (!job) return std::nullopt;
        if (job->kind == JobKind::kSpecimen) {
            auto spec = storedSpec(*job);
            if (!spec) return std::nullopt;
            return spec->specimen();
        }
        if (job->inputs.empty()) return std::nullopt;
        id = job->inputs[0];
    }
    return std::nullopt;
}

int specimenDimension(RunContext& ctx, JobId id) {
    const auto specimen = specimenOf(ctx, id);
    if (!specimen) return 0;
    return specimen->dimension() == 3 ? 3 : 2;
}

std::vector<double> specimenBoxOf(RunContext& ctx, JobId id) {
    const auto specimen = specimenOf(ctx, id);
    return specimen ? specimenBox(*specimen) : std::vector<double>{};
}

}  // namespace rhizo::server
