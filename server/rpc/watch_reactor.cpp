// WatchJob's stream: one write in flight at a time; the bus subscription holds what is pending
// (state changes, and only the latest progress sample), so a slow client costs the publisher
// nothing and loses intermediate samples only. The subscription's wake-up goes through a guard
// so that no wake-up reaches a reactor gRPC has already finished with.
#include <atomic>
#include <memory>
#include <mutex>

#include "server/rpc/proto_convert.hpp"
#include "server/rpc/simulations_service.hpp"
#include "server/rpc/status_map.hpp"

namespace rhizo::server {

namespace {

class WatchReactor;

struct Guard {
    std::mutex mutex;
    WatchReactor* reactor = nullptr;
};

class WatchReactor final : public grpc::ServerWriteReactor<v1::JobEvent> {
  public:
    WatchReactor(Scheduler& scheduler, JobId id) : scheduler_(scheduler), id_(id) {}

    void start(const grpc::Status& refused) {
        if (!refused.ok()) {
            finishOnce(refused);
            return;
        }
        guard_->reactor = this;
        auto sub = scheduler_.watch(id_, [guard = guard_] {
            std::lock_guard lock(guard->mutex);
            if (guard->reactor) guard->reactor->pump();
        });
        if (!sub) {
            finishOnce(toGrpc(sub.status()));
            return;
        }
        {
            std::lock_guard lock(guard_->mutex);
            sub_ = *sub;
        }
        std::lock_guard lock(guard_->mutex);
        pump();
    }

    void OnWriteDone(bool ok) override {
        if (!ok) {
            finishOnce(toGrpc(cancelled("watcher went away")));
            return;
        }
        writing_.store(false);
        sub_->release();  // may wake pump() for the next pending event
        std::lock_guard lock(guard_->mutex);
        if (sub_->closed()) pump();
    }

    void OnCancel() override { finishOnce(toGrpc(cancelled("watch cancelled"))); }

    void OnDone() override {
        {
            std::lock_guard lock(guard_->mutex);
            guard_->reactor = nullptr;
        }
        if (sub_) scheduler_.unwatch(id_, sub_);
        delete this;
    }

  private:
    /// Called with the guard held: starts the next write, or ends a closed stream.
    void pump() {
        if (!sub_ || finished_.load()) return;
        auto e = sub_->tryTake();
        if (!e) {
            if (sub_->closed() && !writing_.load()) {
                finishOnce(unavailable("the server is stopping"));
            }
            return;
        }
        event_.Clear();
        writing_.store(true);
        if (e->isState) {
            toProto(e->job, *event_.mutable_job());
            if (isFinal(e->job.state)) {
                finished_.store(true);
                StartWriteAndFinish(&event_, grpc::WriteOptions(), grpc::Status::OK);
                return;
            }
        } else if (e->isWarning) {
            toProto(e->warning, *event_.mutable_warning());
        } else {
            toProto(e->progress, *event_.mutable_progress());
        }
        StartWrite(&event_);
    }

    void finishOnce(const grpc::Status& status) {
        if (!finished_.exchange(true)) Finish(status);
    }

    Scheduler& scheduler_;
    JobId id_;
    std::shared_ptr<Guard> guard_ = std::make_shared<Guard>();
    std::shared_ptr<Subscription> sub_;
    v1::JobEvent event_;
    std::atomic<bool> writing_{false}, finished_{false};
};

}  // namespace

grpc::ServerWriteReactor<v1::JobEvent>* makeWatchReactor(Scheduler& scheduler, JobId id,
                                                         grpc::Status refused) {
    auto* reactor = new WatchReactor(scheduler, id);
    reactor->start(refused);
    return reactor;
}

}  // namespace rhizo::server
