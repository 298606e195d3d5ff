#pragma once
/// The only place in the core that includes TBB. One `Exec` per job: a task arena of the size
/// the caller chooses, and deterministic loop and reduction helpers.
///
/// No cancellation flag: a run is stopped by whoever drives it, between the slices it asks the
/// core for (World::run, the scene runs' advance) or through the stop hook of a core loop it
/// does not slice (prepareSpecimen's SpecimenControl::stop, buildShearBox's stop). One path,
/// because only the driver knows what a stop means — the server tells a cancel (the job ends)
/// from a shutdown (a checkpoint, then the job is re-queued), which a flag here could not carry,
/// and it stops at a slice's end, where its checkpoints fall; and a flag here cannot reach the
/// worlds a core loop makes for itself (a specimen's). server/run/slice_loop.hpp.
///
/// Determinism contract: `forRange` only promises each index is visited once, so a body must
/// write only its own slots; `reduce` splits the range at fixed points (grain) and combines in
/// a fixed order (tbb::parallel_deterministic_reduce), so the result is the same at any thread
/// count. Thread-safety: one Exec may be used by one driving thread at a time.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <cstddef>

namespace rhizo {

class Exec {
public:
    /// `threads` ≤ 0 means every core of the machine.
    explicit Exec(int threads = 1)
        : threads_(threads > 0 ? threads : tbb::this_task_arena::max_concurrency()),
          arena_(threads_) {}
    Exec(const Exec&) = delete;
    Exec& operator=(const Exec&) = delete;

    int threads() const noexcept { return threads_; }

    /// Calls body(begin, end) over disjoint chunks covering [0, n).
    template <class Body>
    void forRange(std::size_t n, std::size_t grain, const Body& body) {
        if (n == 0) return;
        if (threads_ == 1 || n <= grain) {
            body(std::size_t{0}, n);
            return;
        }
        arena_.execute([&] {
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                              [&](const tbb::blocked_range<std::size_t>& r) {
                                  body(r.begin(), r.end());
                              });
        });
    }

    /// Deterministic reduction: chunk(begin, end) → T, combine(T, T) → T, fixed split points.
    /// Always runs TBB's deterministic algorithm (also on one thread), so results agree bitwise.
    template <class T, class Chunk, class Combine>
    T reduce(std::size_t n, std::size_t grain, T identity, const Chunk& chunk,
             const Combine& combine) {
        if (n == 0) return identity;
        T result = identity;
        arena_.execute([&] {
            result = tbb::parallel_deterministic_reduce(
                tbb::blocked_range<std::size_t>(0, n, grain), identity,
                [&](const tbb::blocked_range<std::size_t>& r, T acc) {
                    return combine(acc, chunk(r.begin(), r.end()));
                },
                combine, tbb::simple_partitioner());
        });
        return result;
    }

private:
    int threads_;
    tbb::task_arena arena_;
};

}  // namespace rhizo
