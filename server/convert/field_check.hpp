#pragma once
/// Range checks of spec fields that name the field path, the value with its unit and the
/// allowed range ("specimen.porosity = 1.2: must be in (0, 1)"). The first failure wins.
/// Thread-safety: a plain value.

#include <cassert>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/base/status.hpp"

namespace rhizo::server {

/// Limits a server puts on one job (flags of rhizod); exceeding one is kResourceExhausted.
struct Limits {
    std::int64_t maxParticles = 2'000'000;
    std::int64_t maxSteps = 50'000'000;
    std::int64_t maxSeriesPoints = 100'000;
    std::int64_t maxQueuedJobs = 10'000;
};

inline std::string fmtValue(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
}

class RangeRecorder;

class FieldCheck {
  public:
    enum Bounds { kClosed, kOpenLow, kOpenHigh, kOpen };

    explicit FieldCheck(std::string prefix) : prefix_(std::move(prefix)) {}

    /// v in the interval [lo, hi] with the given open ends; `unit` may be empty. The interval is
    /// finite and not empty: a range that depends on other fields is checked after them, and
    /// only when they passed.
    FieldCheck& range(const std::string& field, double v, double lo, double hi,
                      const char* unit = "", Bounds b = kClosed) {
        assert(!status_.isOk() ||
               (std::isfinite(lo) && std::isfinite(hi) && (b == kClosed ? lo <= hi : lo < hi)));
        record(path(field), lo, hi, unit, b);
        const bool loOk = (b == kOpenLow || b == kOpen) ? v > lo : v >= lo;
        const bool hiOk = (b == kOpenHigh || b == kOpen) ? v < hi : v <= hi;
        if (std::isfinite(v) && loOk && hiOk) return *this;
        std::string rule = "must be in ";
        rule += interval(lo, hi, unit, b);
        return fail(field, v, unit, rule);
    }
    /// "(0, 0.1] m": the interval as a refusal states it.
    static std::string interval(double lo, double hi, const std::string& unit, Bounds b) {
        std::string text = (b == kOpenLow || b == kOpen) ? "(" : "[";
        text += fmtValue(lo);
        text += ", ";
        text += std::isinf(hi) ? "∞" : fmtValue(hi);
        text += (b == kOpenHigh || b == kOpen) ? ")" : "]";
        if (!unit.empty()) {
            text += ' ';
            text += unit;
        }
        return text;
    }
    FieldCheck& fail(const std::string& field, double v, const char* unit, const std::string& rule,
                     StatusCode code = StatusCode::kInvalidArgument) {
        if (!status_.isOk()) return *this;
        const std::string u = *unit ? std::string(" ") + unit : "";
        status_ = Status(code, path(field) + " = " + fmtValue(v) + u + ": " + rule);
        return *this;
    }
    FieldCheck& failText(const std::string& field, const std::string& rule,
                         StatusCode code = StatusCode::kInvalidArgument) {
        if (status_.isOk()) status_ = Status(code, path(field) + ": " + rule);
        return *this;
    }
    FieldCheck& absorb(const Status& s) {
        if (status_.isOk() && !s.isOk()) status_ = s;
        return *this;
    }
    std::string path(const std::string& field) const {
        return field.empty() ? prefix_ : prefix_ + "." + field;
    }
    bool ok() const noexcept { return status_.isOk(); }
    const Status& status() const noexcept { return status_; }

    /// Records, for the dry run's field table, a range checked elsewhere (the core's contact
    /// bounds); `hi` may be +∞.
    static void note(const std::string& path, double lo, double hi, const char* unit, Bounds b) {
        record(path, lo, hi, unit, b);
    }

  private:
    static void record(const std::string& path, double lo, double hi, const char* unit, Bounds b);

    std::string prefix_;
    Status status_;
};

/// A range a FieldCheck checked: the field's full path, its interval and unit.
struct CheckedRange {
    std::string path;
    double lo = 0.0, hi = 0.0;
    std::string unit;
    FieldCheck::Bounds bounds = FieldCheck::kClosed;
};

/// While one lives, every range a FieldCheck on this thread checks is recorded in `ranges` (the
/// dry run's field table: the converters' own bounds, not a copy of them). Nests (the inner one
/// records); not shared between threads.
class RangeRecorder {
  public:
    RangeRecorder() : previous_(current()) { current() = this; }
    ~RangeRecorder() { current() = previous_; }
    RangeRecorder(const RangeRecorder&) = delete;
    RangeRecorder& operator=(const RangeRecorder&) = delete;

    std::vector<CheckedRange> ranges;

    static RangeRecorder*& current() {
        thread_local RangeRecorder* active = nullptr;
        return active;
    }

  private:
    RangeRecorder* previous_;
};

inline void FieldCheck::record(const std::string& path, double lo, double hi, const char* unit,
                               Bounds b) {
    RangeRecorder* r = RangeRecorder::current();
    if (r != nullptr && std::isfinite(lo) && !std::isnan(hi))
        r->ranges.push_back({path, lo, hi, unit, b});
}

}  // namespace rhizo::server
