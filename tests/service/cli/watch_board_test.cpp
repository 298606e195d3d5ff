// The watch's ETA: the remaining fraction over a smoothed rate, so a steady job's ETA is exact
// and one fast slice moves it by a bounded step instead of making it jump; and how it prints.
#include "client/cli/watch_board.hpp"

#include <gtest/gtest.h>

#include "client/cli/watch_text.hpp"

namespace rhizo::cli {
namespace {

using Clock = std::chrono::steady_clock;

v1::JobEvent progressAt(double fraction, double serverEta = -1.0) {
    v1::JobEvent e;
    e.mutable_progress()->set_fraction(fraction);
    e.mutable_progress()->set_eta_s(serverEta);
    return e;
}

TEST(WatchBoard, ASteadyJobsEtaIsTheRemainingFractionOverItsRate) {
    WatchBoard board;
    const auto t0 = Clock::now();
    board.onEvent("j-1", progressAt(0.0, 99.0), t0);
    EXPECT_DOUBLE_EQ(etaSeconds(board.job("j-1")), 99.0);  // the server's until a rate is known
    WatchedJob j;
    for (int k = 1; k <= 10; ++k)  // 1 % per second
        j = board.onEvent("j-1", progressAt(0.01 * k, 5.0), t0 + std::chrono::seconds(k));
    EXPECT_NEAR(j.rate, 0.01, 1e-12);
    EXPECT_NEAR(etaSeconds(j), 90.0, 1e-9);
}

TEST(WatchBoard, OneFastSliceMovesTheEtaByTheSmoothingWeightOnly) {
    WatchBoard board;
    const auto t0 = Clock::now();
    for (int k = 0; k <= 10; ++k)
        board.onEvent("j-1", progressAt(0.01 * k), t0 + std::chrono::seconds(k));
    // The next second covers 10 % (ten times the rate): the rate moves by α = dt/(τ + dt).
    const WatchedJob j = board.onEvent("j-1", progressAt(0.2), t0 + std::chrono::seconds(11));
    const double alpha = 1.0 / (kEtaSmoothingSeconds + 1.0);
    EXPECT_NEAR(j.rate, 0.01 + alpha * (0.1 - 0.01), 1e-12);
    EXPECT_NEAR(etaSeconds(j), 0.8 / j.rate, 1e-9);
    EXPECT_GT(etaSeconds(j), 0.8 / 0.1);  // not the instant's 8 s
}

TEST(WatchBoard, FinalStatesWarningsAndProgressTurns) {
    WatchBoard board;
    EXPECT_TRUE(board.follow("j-1"));
    EXPECT_FALSE(board.follow("j-1"));
    v1::JobEvent done;
    done.mutable_job()->set_id("j-1");
    done.mutable_job()->set_state(v1::JOB_STATE_CANCELLED);
    EXPECT_TRUE(board.onEvent("j-1", done, Clock::now()).final);
    const auto t0 = Clock::now();
    EXPECT_TRUE(board.takeProgressTurn("j-1", 5.0, t0));
    EXPECT_FALSE(board.takeProgressTurn("j-1", 5.0, t0 + std::chrono::seconds(4)));
    EXPECT_TRUE(board.takeProgressTurn("j-1", 5.0, t0 + std::chrono::seconds(6)));
    EXPECT_EQ(board.warningsShown("j-1", 2), 0);
    EXPECT_EQ(board.warningsShown("j-1", 3), 2);
}

TEST(WatchBoard, DurationsPrintInTheLargestUnits) {
    EXPECT_EQ(durationText(-1.0), "?");
    EXPECT_EQ(durationText(42.4), "42s");
    EXPECT_EQ(durationText(185.0), "3m05s");
    EXPECT_EQ(durationText(3725.0), "1h02m");
}

TEST(WatchText, ABarIsFilledByTheFractionAndShowsTheLiveValues) {
    WatchBoard board;
    v1::JobEvent state;
    state.mutable_job()->set_id("j-3");
    state.mutable_job()->set_kind(v1::JOB_KIND_GROWTH);
    state.mutable_job()->set_state(v1::JOB_STATE_RUNNING);
    board.onEvent("j-3", state, Clock::now());
    EXPECT_EQ(barLine(board.job("j-3"), ""), "j-3 GROWTH   RUNNING");  // no progress yet
    v1::JobEvent half = progressAt(0.5, 30.0);
    (*half.mutable_progress()->mutable_values())["root_length_m"] = 0.0031;
    const std::string bar = barLine(board.onEvent("j-3", half, Clock::now()), "  ");
    EXPECT_EQ(bar.rfind("  j-3 GROWTH   [" + std::string(12, '#') + std::string(12, '.') + "]", 0),
              0u)
        << bar;
    EXPECT_NE(bar.find(" 50.0%"), std::string::npos) << bar;
    EXPECT_NE(bar.find("eta 30s"), std::string::npos) << bar;
    EXPECT_NE(bar.find("root_length_m = 0.0031"), std::string::npos) << bar;
    const std::string json = eventLine("j-3", half);
    EXPECT_EQ(json.rfind(R"({"job_id":"j-3","progress":{"fraction":0.5)", 0), 0u) << json;
    EXPECT_EQ(json.find('\n'), std::string::npos);
}

TEST(WatchText, ChildrenRollUpIntoOneBar) {
    EXPECT_EQ(childrenLine(ChildCounts{}), "");
    ChildCounts c;
    c.total = 4;
    c.succeeded = 1;
    c.running = 2;
    c.queued = 1;
    c.runningFraction = 1.0;  // two children half done: half of the sweep
    EXPECT_EQ(childrenLine(c), "  children [" + std::string(12, '#') + std::string(12, '.') +
                                   "] 1/4 succeeded, 2 running, 1 queued");
    c.failed = 1;
    EXPECT_NE(childrenLine(c).find(", 1 failed or cancelled"), std::string::npos);
}

}  // namespace
}  // namespace rhizo::cli
