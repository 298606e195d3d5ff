#pragma once
/// Relays a job's stop flag to a World's cooperative cancellation (Exec::requestCancel, an
/// atomic store) from a helper thread polling every 50 ms, for core scenes that run to their end
/// in one call and check cancellation between steps (pullout, direct shear). Thread-safety:
/// construct and destroy on the job's thread.

#include <atomic>
#include <chrono>
#include <thread>

#include "core/exec/exec.hpp"
#include "server/jobs/job_runner.hpp"

namespace rhizo::server {

class CancelWatch {
  public:
    CancelWatch(const RunContext& ctx, Exec& exec)
        : thread_([this, &ctx, &exec] {
              while (!done_.load()) {
                  if (ctx.stopRequested() != StopReason::kNone) {
                      exec.requestCancel();
                      return;
                  }
                  std::this_thread::sleep_for(std::chrono::milliseconds(50));
              }
          }) {}
    ~CancelWatch() {
        done_.store(true);
        thread_.join();
    }
    CancelWatch(const CancelWatch&) = delete;
    CancelWatch& operator=(const CancelWatch&) = delete;

  private:
    std::atomic<bool> done_{false};
    std::thread thread_;
};

}  // namespace rhizo::server
