#include "client/cli/output.hpp"

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/time_util.h>

#include <cstdio>
#include <ctime>
#include <map>

#include "client/cli/enum_text.hpp"
#include "client/cli/warnings_text.hpp"

namespace rhizo::cli {

bool parseFormat(const std::string& text, Format* out) {
    if (text == "table")
        *out = Format::kTable;
    else if (text == "json")
        *out = Format::kJson;
    else if (text == "csv")
        *out = Format::kCsv;
    else
        return false;
    return true;
}

std::string toJson(const google::protobuf::Message& m) {
    google::protobuf::util::JsonPrintOptions o;
    o.preserve_proto_field_names = true;
    o.add_whitespace = true;
    std::string out;
    (void)google::protobuf::util::MessageToJsonString(m, &out, o);
    return out;
}

std::string isoTime(const google::protobuf::Timestamp& t) {
    if (t.seconds() == 0 && t.nanos() == 0) return "";
    const std::time_t seconds = static_cast<std::time_t>(t.seconds());
    std::tm utc{};
    gmtime_r(&seconds, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
}

std::string csvField(const std::string& text) {
    if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) {
        if (c == '"') quoted += '"';
        quoted += c;
    }
    return quoted + "\"";
}

std::string labelsText(const google::protobuf::Map<std::string, std::string>& labels) {
    const std::map<std::string, std::string> sorted(labels.begin(), labels.end());
    std::string text;
    for (const auto& [k, v] : sorted) text += (text.empty() ? "" : ",") + k + "=" + v;
    return text;
}

namespace {

std::string joined(const google::protobuf::RepeatedPtrField<std::string>& items) {
    std::string text;
    for (const auto& s : items) text += (text.empty() ? "" : ",") + s;
    return text;
}

void printCsvRow(std::initializer_list<std::string> fields) {
    bool first = true;
    for (const auto& f : fields) {
        std::printf("%s%s", first ? "" : ",", csvField(f).c_str());
        first = false;
    }
    std::printf("\n");
}

constexpr const char* kJobCsvHeader =
    "id,kind,state,parent_id,input_ids,created_at,started_at,finished_at,labels,seed,threads,"
    "attempts,model_version,spec_hash,error";

void printJobCsvRow(const v1::Job& j) {
    printCsvRow({j.id(), kindText(j.kind()), stateText(j.state()), j.parent_id(),
                 joined(j.input_ids()), isoTime(j.created_at()), isoTime(j.started_at()),
                 isoTime(j.finished_at()), labelsText(j.labels()), std::to_string(j.seed()),
                 std::to_string(j.threads()), std::to_string(j.attempts()), j.model_version(),
                 j.spec_hash(), j.error()});
}

}  // namespace

void printJob(const v1::Job& j, Format f) {
    if (f == Format::kJson) {
        std::printf("%s\n", toJson(j).c_str());  // stdout stays JSON; the summary to stderr
        if (j.warnings_size() > 0) {
            std::fprintf(stderr, "%s\n%s",
                         stateLine(j.id(), j.state(), j.warnings_size(), "").c_str(),
                         warningLines(j.warnings()).c_str());
        }
    } else if (f == Format::kCsv) {
        std::printf("%s\n", kJobCsvHeader);
        printJobCsvRow(j);
    } else {
        const auto row = [](const char* key, const std::string& value) {
            if (!value.empty()) std::printf("%-14s %s\n", key, value.c_str());
        };
        row("id", j.id());
        row("kind", kindText(j.kind()));
        row("state", stateLine("", j.state(), j.warnings_size(), "").substr(1));
        row("error", j.error());
        row("parent", j.parent_id());
        row("inputs", joined(j.input_ids()));
        row("created", isoTime(j.created_at()));
        row("started", isoTime(j.started_at()));
        row("finished", isoTime(j.finished_at()));
        row("labels", labelsText(j.labels()));
        row("owner", j.owner());
        row("seed", std::to_string(j.seed()));
        row("threads", std::to_string(j.threads()));
        row("attempts", std::to_string(j.attempts()));
        row("model version", j.model_version());
        row("spec hash", j.spec_hash());
        std::printf("%s", warningLines(j.warnings()).c_str());
        std::printf("spec (rhizo get %s -o json for all of it):\n", j.id().c_str());
        std::printf("%s\n", toJson(j.spec()).c_str());
    }
}

void printJobs(const v1::ListJobsResponse& jobs, Format f) {
    if (f == Format::kJson) {
        std::printf("%s\n", toJson(jobs).c_str());
        return;
    }
    if (f == Format::kCsv) {
        std::printf("%s\n", kJobCsvHeader);
        for (const auto& j : jobs.jobs()) printJobCsvRow(j);
        return;
    }
    std::printf("%-8s %-9s %-10s %-20s %-20s %s\n", "ID", "KIND", "STATE", "CREATED (UTC)",
                "FINISHED (UTC)", "LABELS");
    for (const auto& j : jobs.jobs()) {
        std::printf("%-8s %-9s %-10s %-20s %-20s %s%s%s\n", j.id().c_str(),
                    kindText(j.kind()).c_str(), stateText(j.state()).c_str(),
                    isoTime(j.created_at()).c_str(), isoTime(j.finished_at()).c_str(),
                    labelsText(j.labels()).c_str(), j.error().empty() ? "" : "  ",
                    j.error().c_str());
    }
}

void printResult(const v1::JobResult& res, Format f) {
    if (f == Format::kJson) {
        std::printf("%s\n", toJson(res).c_str());
        return;
    }
    if (f == Format::kCsv) {
        std::printf("name,value,unit\n");
        for (const auto& m : res.metrics()) {
            std::printf("%s,%.17g,%s\n", csvField(m.name()).c_str(), m.value(),
                        csvField(m.unit()).c_str());
        }
        return;
    }
    std::printf("%s\n%s",
                stateLine(res.job_id(), res.state(), res.warnings_size(), res.error()).c_str(),
                warningLines(res.warnings()).c_str());
    for (const auto& m : res.metrics()) {
        std::printf("  %-32s %14.6g %s\n", m.name().c_str(), m.value(), m.unit().c_str());
    }
    if (!res.failure_mode().empty())
        std::printf("  failure mode: %s\n", res.failure_mode().c_str());
}

void printSeries(const v1::GetSeriesResponse& res, Format f) {
    if (f == Format::kJson) {
        std::printf("%s\n", toJson(res).c_str());
        return;
    }
    if (f == Format::kCsv) {
        if (res.series_size() != 1) return;  // the caller refuses; one table only
        const auto& s = res.series(0);
        std::printf("%s,%s\n", csvField(s.x_name() + " [" + s.x_unit() + "]").c_str(),
                    csvField(s.y_name() + " [" + s.y_unit() + "]").c_str());
        for (const auto& p : s.points()) std::printf("%.9g,%.9g\n", p.x(), p.y());
        return;
    }
    for (int k = 0; k < res.series_size(); ++k) {
        const auto& s = res.series(k);
        if (k > 0) std::printf("\n");
        std::printf("%s (%d points)\n", s.name().c_str(), s.points_size());
        const std::string x = s.x_name() + " [" + s.x_unit() + "]";
        const std::string y = s.y_name() + " [" + s.y_unit() + "]";
        std::printf("  %16s %16s\n", x.c_str(), y.c_str());
        for (const auto& p : s.points()) std::printf("  %16.9g %16.9g\n", p.x(), p.y());
    }
}

void printTrajectory(const v1::GetTrajectoryResponse& res, Format f) {
    if (f == Format::kJson) {
        std::printf("%s\n", toJson(res).c_str());
        return;
    }
    const char* header = f == Format::kCsv ? "root,parent,order,idx,x_m,y_m,z_m,radius_m\n"
                                           : "%5s %6s %5s %5s %14s %14s %14s %14s\n";
    if (f == Format::kCsv) {
        std::printf("%s", header);
    } else {
        std::printf(header, "ROOT", "PARENT", "ORDER", "IDX", "X [m]", "Y [m]", "Z [m]",
                    "RADIUS [m]");
    }
    const char* row = f == Format::kCsv ? "%d,%d,%d,%d,%.9g,%.9g,%.9g,%.9g\n"
                                        : "%5d %6d %5d %5d %14.9g %14.9g %14.9g %14.9g\n";
    for (const auto& root : res.roots()) {
        for (int k = 0; k < root.nodes_size(); ++k) {
            const auto& n = root.nodes(k);
            std::printf(row, root.root(), root.parent(), root.order(), k, n.x_m(), n.y_m(), n.z_m(),
                        n.radius_m());
        }
    }
}

}  // namespace rhizo::cli
