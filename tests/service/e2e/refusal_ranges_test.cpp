// Every refusal names its own field with a non-empty, finite range: each numeric field of the
// README's example specs (every default filled in) is set to a negative number, 0, a huge number
// and NaN, then a string and a list, one at a time, and submitted to one real rhizod (a value
// the JSON reader refuses, e.g. a list for a number, never reaches it: that refusal must name
// the field too). A refusal is INVALID_ARGUMENT (or
// RESOURCE_EXHAUSTED for a server limit), names the mutated field's path (a list element: the
// element or its list), and the range it gives ("must be in [lo, hi)") is finite and not
// empty; nothing it says about the rule is NaN or infinite. The server runs with
// --max-queued-jobs 0, so a mutation it accepts is turned away at the queue and nothing runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <regex>

#include "server/convert/growth_convert.hpp"
#include "server/convert/spec_json.hpp"
#include "server/convert/specimen_convert.hpp"
#include "server/convert/trial_convert.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

using nlohmann::json;

constexpr const char* kSpecimen = R"({"box_m": [0.025, 0.025], "porosity": 0.22, "seed": 3})";
constexpr const char* kRoot = R"({"diameter_m": 0.003, "total_length_m": 0.006})";
constexpr const char* kBranchingRoot =
    R"({"diameter_m": 0.003, "total_length_m": 0.006, "branching": {"enabled": true}})";

v1::SpecimenSpec resolvedSpecimen() {
    v1::SpecimenSpec s = specimenSpec(kSpecimen).specimen();
    EXPECT_TRUE(resolveSpecimen(s, "specimen", Limits{}));
    return s;
}

/// The README's growth (its specimen embedded), every default of both filled in.
v1::GrowthSpec resolvedGrowth(const char* root) {
    v1::GrowthSpec g = parseSpec(R"({"growth": {"roots": [)" + std::string(root) + "]}}").growth();
    *g.mutable_specimen()->mutable_spec() = resolvedSpecimen();
    EXPECT_TRUE(resolveGrowth(g, specimenBox(g.specimen().spec()), "growth", Limits{}));
    return g;
}

/// The example specs of every kind, resolved: their JSON with every field present.
std::vector<json> exampleSpecs() {
    std::vector<json> specs;
    v1::JobSpec specimen;
    *specimen.mutable_specimen() = resolvedSpecimen();
    specs.push_back(json::parse(toJson(specimen)));
    for (const char* root : {kRoot, kBranchingRoot}) {
        v1::JobSpec growth;
        *growth.mutable_growth() = resolvedGrowth(root);
        specs.push_back(json::parse(toJson(growth)));
    }
    v1::JobSpec pullout =
        parseSpec(R"({"pullout": {"pull_velocity_m_per_s": 0.05, "max_displacement_m": 0.003}})");
    *pullout.mutable_pullout()->mutable_growth()->mutable_spec() = resolvedGrowth(kRoot);
    EXPECT_TRUE(resolvePullout(*pullout.mutable_pullout(), 1, "pullout", Limits{}));
    specs.push_back(json::parse(toJson(pullout)));
    v1::JobSpec shear = parseSpec(R"({"shear": {"normal_stress_pa": 5e3}})");
    *shear.mutable_shear()->mutable_specimen() = resolvedSpecimen();
    EXPECT_TRUE(resolveShear(*shear.mutable_shear(), specimenBox(shear.shear().specimen()), "shear",
                             Limits{}));
    specs.push_back(json::parse(toJson(shear)));
    v1::JobSpec rooted = parseSpec(R"({"shear": {"normal_stress_pa": 5e3}})");
    *rooted.mutable_shear()->mutable_growth() = resolvedGrowth(kRoot);
    EXPECT_TRUE(resolveShear(*rooted.mutable_shear(), {0.025, 0.025}, "shear", Limits{}));
    specs.push_back(json::parse(toJson(rooted)));
    return specs;
}

/// A numeric leaf of a spec: its path as the server names fields, and its JSON pointer.
struct Leaf {
    std::string path;
    json::json_pointer pointer;
    bool int64Text;  ///< an int64/uint64, which proto JSON writes as a string
};

bool isIntegerText(const json& v) {
    if (!v.is_string()) return false;
    const std::string s = v.get<std::string>();
    return !s.empty() && std::regex_match(s, std::regex("-?[0-9]+"));
}

void collect(const json& v, const std::string& path, const json::json_pointer& ptr,
             std::vector<Leaf>& out) {
    if (v.is_object()) {
        for (const auto& [key, child] : v.items()) {
            collect(child, path.empty() ? key : path + "." + key, ptr / key, out);
        }
    } else if (v.is_array()) {
        for (std::size_t k = 0; k < v.size(); ++k) {
            collect(v[k], path + "[" + std::to_string(k) + "]", ptr / k, out);
        }
    } else if (v.is_number() || isIntegerText(v)) {
        out.push_back({path, ptr, !v.is_number()});
    }
}

/// The message names `path`, or for a list element (a path ending in "[k]") its list.
bool namesField(const std::string& message, const std::string& path) {
    if (message.find(path) != std::string::npos) return true;
    const std::size_t bracket = path.rfind('[');
    return path.back() == ']' && bracket != std::string::npos &&
           message.find(path.substr(0, bracket)) != std::string::npos;
}

/// Empty when the message's rule is sound: every "must be in" range finite and non-empty,
/// nothing NaN or infinite after the field's value; else what is wrong.
std::string unsoundRange(const std::string& message) {
    static const std::regex range(R"(must be in ([\[(])([^,]+), ([^\])]+)([\])]))");
    for (auto it = std::sregex_iterator(message.begin(), message.end(), range);
         it != std::sregex_iterator(); ++it) {
        const auto& m = *it;
        char* end = nullptr;
        const double lo = std::strtod(m[2].str().c_str(), &end);
        const double hi = std::strtod(m[3].str().c_str(), &end);
        const bool closed = m[1] == "[" && m[4] == "]";
        if (!std::isfinite(lo) || !std::isfinite(hi) || (closed ? lo > hi : lo >= hi)) {
            return "the range " + m[0].str() + " is empty or not finite";
        }
    }
    const std::size_t rule = message.find(": ");
    static const std::regex notFinite(R"(\b(nan|-?inf|infinity)\b)", std::regex::icase);
    if (rule != std::string::npos &&
        std::regex_search(message.begin() + static_cast<long>(rule), message.end(), notFinite)) {
        return "the rule is not finite";
    }
    return "";
}

TEST(RefusalRanges, EveryMutatedNumericFieldIsRefusedByItsOwnPathWithAFiniteRange) {
    ServerConfig config;
    config.limits.maxQueuedJobs = 0;  // an accepted mutation is turned away at the queue
    TestServer server(config);
    Client c(server.port());
    int submitted = 0, refused = 0, accepted = 0, typeErrors = 0;
    // Submits `spec` with the leaf set to `value`; a value the JSON reader already refuses (NaN
    // in an integer, a string, a list) must name the field there.
    auto mutate = [&](const json& spec, const Leaf& leaf, const json& value) {
        json mutated = spec;
        mutated[leaf.pointer] = value;
        const std::string what = leaf.path + " = " + value.dump();
        v1::JobSpec proto;
        const Status parsed = fromJson(mutated.dump(), proto, "spec");
        if (!parsed) {
            ++typeErrors;
            EXPECT_EQ(parsed.code(), StatusCode::kInvalidArgument) << what;
            EXPECT_TRUE(namesField(parsed.message(), leaf.path))
                << what << ": " << parsed.message();
            return;
        }
        ++submitted;
        v1::SubmitJobResponse resp;
        const grpc::Status s = c.submit(proto, &resp);
        const std::string& message = s.error_message();
        ASSERT_FALSE(s.ok()) << what << ": nothing may be queued";
        if (s.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED &&
            message.find("--max-queued-jobs") != std::string::npos) {
            ++accepted;
            return;
        }
        ++refused;
        EXPECT_TRUE(s.error_code() == grpc::StatusCode::INVALID_ARGUMENT ||
                    s.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED)
            << what << ": " << s.error_code() << " " << message;
        EXPECT_TRUE(namesField(message, leaf.path)) << what << ": " << message;
        EXPECT_EQ(unsoundRange(message), "") << what << ": " << message;
    };
    for (const json& spec : exampleSpecs()) {
        std::vector<Leaf> leaves;
        collect(spec, "", json::json_pointer(), leaves);
        ASSERT_GT(leaves.size(), 5u) << spec.dump();
        for (const Leaf& leaf : leaves) {
            const std::vector<json> values =
                leaf.int64Text ? std::vector<json>{"-1", "0", "9000000000000000000", "NaN"}
                               : std::vector<json>{-1.0, 0.0, 1e300, "NaN"};
            for (const json& value : values) mutate(spec, leaf, value);
            for (const json& value : {json("seven"), json::array({1, 2})}) {
                mutate(spec, leaf, value);
            }
        }
    }
    EXPECT_GT(refused, 100);
    EXPECT_GT(accepted, 10);
    EXPECT_EQ(c.list({}).size(), 0u) << "nothing was stored";
    std::printf("%d mutated specs submitted: %d refused, %d valid; %d refused by the JSON reader\n",
                submitted, refused, accepted, typeErrors);
}

}  // namespace
}  // namespace rhizo::server::testing
