// `rhizo watch` and `submit --watch`: the watched job and what it waits on — its running inputs
// (each with a stream of its own) and, for a sweep, its children rolled up — until it ends.
// On a terminal one progress bar per job, redrawn in place every --refresh seconds; piped or
// with -o json one JSON event per line ({"job_id": ..., "progress"|"job"|"warning": ...});
// -o text the event lines of earlier versions. A stream cut by a server restart reconnects
// (bounded retries); Ctrl-C stops watching, never the job.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "client/cli/commands.hpp"
#include "client/cli/enum_text.hpp"
#include "client/cli/errors.hpp"
#include "client/cli/warnings_text.hpp"
#include "client/cli/watch_board.hpp"
#include "client/cli/watch_text.hpp"

namespace rhizo::cli {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kMaxStreams = 8;              ///< jobs followed by a stream of their own
constexpr int kReconnects = 8;              ///< attempts after a stream is cut
constexpr double kMaxBackoffSeconds = 4.0;  ///< between attempts (0.25 s doubling)
constexpr double kDiscoverEverySeconds = 1.0;

Clock::duration seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::atomic<bool> interrupted{false};

extern "C" void onInterrupt(int) { interrupted = true; }

enum class Mode { kBars, kJson, kText };

/// Where watch output goes: one mutex so lines of two streams never interleave.
class Printer {
  public:
    explicit Printer(Mode m) : mode_(m) {}
    Mode mode() const { return mode_; }
    template <class F>
    void locked(F&& f) {
        std::lock_guard lock(mutex_);
        f();
        std::fflush(stdout);
    }

  private:
    Mode mode_;
    std::mutex mutex_;
};

class Watch {
  public:
    Watch(Connection& c, std::string id, Mode mode, double refresh)
        : c_(c), top_(std::move(id)), printer_(mode), refresh_(refresh) {}

    int run() {
        std::signal(SIGINT, onInterrupt);
        board_.follow(top_);
        startStream(top_);
        auto nextDiscover = Clock::now();
        auto nextDraw = Clock::now();
        while (!interrupted && !done()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            const auto now = Clock::now();
            if (now >= nextDiscover) {
                discover();
                nextDiscover = now + seconds(kDiscoverEverySeconds);
            }
            if (printer_.mode() == Mode::kBars && now >= nextDraw) {
                draw();
                nextDraw = now + seconds(refresh_);
            }
        }
        stopAll();
        std::signal(SIGINT, SIG_DFL);
        if (!interrupted && board_.job(top_).job.kind() == v1::JOB_KIND_SWEEP)
            countChildren(false);  // the final roll-up
        if (printer_.mode() == Mode::kBars) draw();
        if (interrupted) {
            std::fprintf(stderr,
                         "rhizo: stopped watching; %s keeps running (rhizo cancel %s stops it)\n",
                         top_.c_str(), top_.c_str());
            return 130;
        }
        const WatchedJob top = board_.job(top_);
        if (!top.final) return failed(topStatus_, c_.server());
        return top.job.state() == v1::JOB_STATE_SUCCEEDED ? kExitOk : kExitJobUnsuccessful;
    }

  private:
    struct Stream {
        std::string id;
        std::thread thread;
        std::mutex mutex;
        grpc::ClientContext* ctx = nullptr;  ///< the current call's, to cancel it
        std::atomic<bool> stop{false};
    };

    bool done() const { return board_.job(top_).ended; }

    void startStream(const std::string& id) {
        auto s = std::make_unique<Stream>();
        s->id = id;
        Stream* raw = s.get();
        s->thread = std::thread([this, raw] { follow(*raw); });
        streams_.push_back(std::move(s));
    }

    /// One job's stream, reconnected after a cut; ends at the job's final state.
    void follow(Stream& s) {
        int attempt = 0;
        double backoff = 0.25;
        while (!s.stop) {
            auto ctx = c_.context(true);
            {
                std::lock_guard lock(s.mutex);
                s.ctx = ctx.get();
            }
            v1::WatchJobRequest req;
            req.set_id(s.id);
            auto reader = c_.stub().WatchJob(ctx.get(), req);
            v1::JobEvent e;
            while (reader->Read(&e)) {
                attempt = 0;
                backoff = 0.25;
                onEvent(s.id, e);
            }
            const grpc::Status status = reader->Finish();
            {
                std::lock_guard lock(s.mutex);
                s.ctx = nullptr;
            }
            if (s.stop || board_.job(s.id).final) break;
            const auto code = status.error_code();
            const bool cut = code == grpc::StatusCode::UNAVAILABLE ||
                             code == grpc::StatusCode::CANCELLED || status.ok();
            if (!cut || ++attempt > kReconnects) {
                if (s.id == top_) topStatus_ = status;
                break;
            }
            note(s.id, "stream cut (" + codeName(code) + ": " + status.error_message() +
                           "); reconnecting, attempt " + std::to_string(attempt) + " of " +
                           std::to_string(kReconnects));
            // Wait for the server (gRPC connects meanwhile), at most `backoff`, stoppable.
            for (const auto until = Clock::now() + seconds(backoff);
                 Clock::now() < until && !s.stop;) {
                if (c_.channel()->WaitForConnected(std::chrono::system_clock::now() +
                                                   std::chrono::milliseconds(100)))
                    break;
            }
            backoff = std::min(2.0 * backoff, kMaxBackoffSeconds);
        }
        board_.markEnded(s.id);
    }

    void onEvent(const std::string& id, const v1::JobEvent& e) {
        const auto now = Clock::now();
        const WatchedJob j = board_.onEvent(id, e, now);
        const bool progress = e.has_progress();
        if (progress && printer_.mode() != Mode::kBars &&
            !board_.takeProgressTurn(id, refresh_, now))
            return;  // piped: at most one progress line per job per refresh
        const std::string who = id == top_ ? "" : id + " ";
        printer_.locked([&] {
            if (printer_.mode() == Mode::kJson) {
                std::printf("%s\n", eventLine(id, e).c_str());
            } else if (printer_.mode() == Mode::kText) {
                if (progress) {
                    std::printf("  %s%s\n", who.c_str(), progressText(j).c_str());
                } else if (e.has_warning()) {
                    board_.warningsShown(id, j.job.warnings_size());
                    std::printf("%s\n", warningLine(e.warning()).c_str());
                } else {
                    const int from = board_.warningsShown(id, j.job.warnings_size());
                    std::printf(
                        "%s\n%s",
                        stateLine(id, j.job.state(), j.job.warnings_size(), j.job.error()).c_str(),
                        warningLines(j.job.warnings(), from).c_str());
                }
            } else if (e.has_warning() || (e.has_job() && j.final)) {
                pending_.push_back(
                    e.has_warning()
                        ? id + warningLine(e.warning())
                        : stateLine(id, j.job.state(), j.job.warnings_size(), j.job.error()));
            }
        });
    }

    /// A line of its own (a reconnect), in the mode's form.
    void note(const std::string& id, const std::string& text) {
        printer_.locked([&] {
            if (printer_.mode() == Mode::kJson)
                std::printf("%s\n",
                            nlohmann::json({{"job_id", id}, {"note", text}}).dump().c_str());
            else if (printer_.mode() == Mode::kText)
                std::printf("%s %s\n", id.c_str(), text.c_str());
            else
                pending_.push_back(id + " " + text);
        });
    }

    /// Follows the inputs the watched job waits on (transitively; a finished one shows its final
    /// state) and, for a sweep, counts its children.
    void discover() {
        const WatchedJob top = board_.job(top_);
        std::vector<std::string> ids(top.job.input_ids().begin(), top.job.input_ids().end());
        for (std::size_t k = 0; k < ids.size(); ++k) {
            v1::Job job = board_.job(ids[k]).job;
            if (job.id().empty()) {  // not followed (yet)
                v1::GetJobRequest r;
                r.set_id(ids[k]);
                auto ctx = c_.context();
                if (!c_.stub().GetJob(ctx.get(), r, &job).ok()) continue;
                if (static_cast<int>(streams_.size()) < kMaxStreams && board_.follow(ids[k]))
                    startStream(ids[k]);
            }
            for (const auto& up : job.input_ids())
                if (std::find(ids.begin(), ids.end(), up) == ids.end()) ids.push_back(up);
        }
        if (top.job.kind() == v1::JOB_KIND_SWEEP) countChildren();
    }

    /// Counts a sweep's children by state; `followRunning`: a stream for each running one.
    void countChildren(bool followRunning = true) {
        v1::ListJobsRequest req;
        req.set_parent_id(top_);
        req.set_page_size(1000);
        v1::ListJobsResponse resp;
        auto ctx = c_.context();
        if (!c_.stub().ListJobs(ctx.get(), req, &resp).ok()) return;
        ChildCounts n;
        for (const auto& j : resp.jobs()) {
            ++n.total;
            switch (j.state()) {
                case v1::JOB_STATE_SUCCEEDED:
                    ++n.succeeded;
                    break;
                case v1::JOB_STATE_RUNNING:
                    ++n.running;
                    break;
                case v1::JOB_STATE_FAILED:
                    ++n.failed;
                    break;
                case v1::JOB_STATE_CANCELLED:
                    ++n.cancelled;
                    break;
                default:
                    ++n.queued;
            }
            if (j.state() == v1::JOB_STATE_RUNNING) {
                if (followRunning && static_cast<int>(streams_.size()) < kMaxStreams &&
                    board_.follow(j.id()))
                    startStream(j.id());
                n.runningFraction += board_.job(j.id()).progress.fraction();
            }
        }
        if (n == board_.children()) return;
        board_.setChildren(n);
        if (printer_.mode() == Mode::kJson) {
            printer_.locked([&] {
                std::printf("%s\n", nlohmann::json({{"job_id", top_},
                                                    {"children",
                                                     {{"total", n.total},
                                                      {"succeeded", n.succeeded},
                                                      {"running", n.running},
                                                      {"queued", n.queued},
                                                      {"failed", n.failed},
                                                      {"cancelled", n.cancelled}}}})
                                        .dump()
                                        .c_str());
            });
        } else if (printer_.mode() == Mode::kText) {
            printer_.locked([&] { std::printf("%s\n", childrenLine(n).substr(2).c_str()); });
        }
    }

    /// Redraws the bars in place (one per job not yet ended); the lines that came since (final
    /// states, warnings, reconnects) are printed above them, where they stay.
    void draw() {
        printer_.locked([&] {
            if (drawn_ > 0) std::printf("\x1b[%dA", drawn_);
            for (const auto& line : pending_) std::printf("\x1b[2K%s\n", line.c_str());
            pending_.clear();
            std::vector<std::string> lines;
            for (const auto& j : board_.jobs())
                if (!j.final && !j.job.id().empty())
                    lines.push_back(barLine(j, j.id == top_ ? "" : "  "));
            if (const std::string c = childrenLine(board_.children()); !c.empty() && !lines.empty())
                lines.push_back(c);
            for (const auto& line : lines) std::printf("\x1b[2K%s\n", line.c_str());
            std::printf("\x1b[J");  // what is left of a longer block
            drawn_ = static_cast<int>(lines.size());
        });
    }

    void stopAll() {
        for (auto& s : streams_) {
            s->stop = true;
            std::lock_guard lock(s->mutex);
            if (s->ctx != nullptr) s->ctx->TryCancel();
        }
        for (auto& s : streams_) s->thread.join();
    }

    Connection& c_;
    std::string top_;
    Printer printer_;
    double refresh_;
    WatchBoard board_;
    std::vector<std::unique_ptr<Stream>> streams_;
    std::vector<std::string> pending_;  ///< lines to print above the bars (under the printer)
    int drawn_ = 0;
    grpc::Status topStatus_;
};

}  // namespace

int watchJob(Connection& c, const std::string& id, const WatchOptions& o) {
    const bool terminal = ::isatty(STDOUT_FILENO) == 1;
    Mode mode = o.output == "json"   ? Mode::kJson
                : o.output == "text" ? Mode::kText
                : terminal           ? Mode::kBars
                                     : Mode::kJson;
    const double refresh = o.refreshSeconds > 0.0 ? o.refreshSeconds
                           : mode == Mode::kBars  ? 0.5
                                                  : 5.0;
    return Watch(c, id, mode, refresh).run();
}

}  // namespace rhizo::cli
