#include "client/cli/watch_text.hpp"

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "client/cli/enum_text.hpp"
#include "client/cli/warnings_text.hpp"

namespace rhizo::cli {

namespace {

std::string compactJson(const google::protobuf::Message& m) {
    google::protobuf::util::JsonPrintOptions o;
    o.preserve_proto_field_names = true;
    std::string out;
    (void)google::protobuf::util::MessageToJsonString(m, &out, o);
    return out;
}

}  // namespace

/// {"job_id": id, <the event's field>: ...} on one line.
std::string eventLine(const std::string& id, const v1::JobEvent& e) {
    nlohmann::ordered_json line = {{"job_id", id}};
    const auto event = nlohmann::ordered_json::parse(compactJson(e));
    for (const auto& [k, v] : event.items()) line[k] = v;
    return line.dump();
}

std::string progressText(const WatchedJob& j) {
    const v1::Progress& p = j.progress;
    std::string text;
    char head[128];
    std::snprintf(head, sizeof head, "%5.1f%%  step %lld  t = %.4g s  eta %s", 100.0 * p.fraction(),
                  static_cast<long long>(p.step()), p.simulated_time_s(),
                  durationText(etaSeconds(j)).c_str());
    text = head;
    for (const auto& [name, value] : p.values()) {
        char v[96];
        std::snprintf(v, sizeof v, "  %s = %.4g", name.c_str(), value);
        text += v;
    }
    return text;
}

/// "j-3 growth    [########........]  45.2%  eta 1m05s  root_length_m = 0.0031".
std::string barLine(const WatchedJob& j, const std::string& indent) {
    constexpr int kWidth = 24;
    const std::string kind = kindText(j.job.kind());
    std::string line =
        indent + j.id + " " + kind + std::string(kind.size() < 9 ? 9 - kind.size() : 1, ' ');
    if (j.final || !j.hasProgress) {
        return line + stateLine("", j.job.state(), j.job.warnings_size(), j.job.error()).substr(1);
    }
    const int filled =
        std::clamp(static_cast<int>(j.progress.fraction() * kWidth + 0.5), 0, kWidth);
    line +=
        "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] " + progressText(j);
    return line;
}

std::string childrenLine(const ChildCounts& c) {
    if (c.total == 0) return "";
    const double done = (c.succeeded + c.runningFraction) / c.total;
    const int filled = std::clamp(static_cast<int>(24.0 * done + 0.5), 0, 24);
    const int bad = c.failed + c.cancelled;
    char text[160];
    std::snprintf(text, sizeof text, "  children [%s%s] %d/%d succeeded, %d running, %d queued",
                  std::string(filled, '#').c_str(), std::string(24 - filled, '.').c_str(),
                  c.succeeded, c.total, c.running, c.queued);
    return text + (bad > 0 ? ", " + std::to_string(bad) + " failed or cancelled" : "");
}

}  // namespace rhizo::cli
