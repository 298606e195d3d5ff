// `rhizo spec`, `submit --set`/`submit -`, `table` and `compare` as a user meets them: the real
// binary against a real rhizod child process on 127.0.0.1:0 with a temporary database.
#include <google/protobuf/descriptor.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/contact/contact_validation.hpp"
#include "core/scenes/specimen/specimen.hpp"
#include "tests/service/e2e/child_server.hpp"
#include "tests/service/e2e/cli_harness.hpp"
#include "tests/service/e2e/service_fixture.hpp"

namespace rhizo::server::testing {
namespace {

/// One rhizod for this file's tests; the sweep (over two seeds) is made when first asked for.
struct SpecLab {
    TempDir dir;
    std::unique_ptr<ChildServer> server;
    std::string cli, sweepId;

    SpecLab() {
        server = std::make_unique<ChildServer>(std::vector<std::string>{
            "--listen", "127.0.0.1:0", "--db", dir.file("lab.db"), "--slots", "2"});
        cli = std::string(RHIZO_CLI_PATH) + " --server 127.0.0.1:" + std::to_string(server->port());
    }
    Client client() const { return Client(server->port()); }
    std::size_t jobCount() const { return client().list({}).size(); }
    const std::string& sweep() {
        if (sweepId.empty()) {
            sweepId = client().submitOk(
                parseSpec(R"({"sweep": {"base": {"specimen": )" + std::string(kFastSpecimen) +
                          R"(}, "axes": [{"field": "specimen.seed", "values": [4, 5]}]}})"));
            EXPECT_EQ(client().waitFinal(sweepId), v1::JOB_STATE_SUCCEEDED);
        }
        return sweepId;
    }
};

SpecLab& lab() {
    static SpecLab l;
    return l;
}

/// The row of `table` (aligned text) whose first cell is `first`, split on runs of spaces.
std::vector<std::string> cells(const std::string& line) {
    std::vector<std::string> out;
    std::istringstream in(line);
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

TEST(CliSpec, EveryExampleIsValidForTheServerAndACheckStoresNothing) {
    const CliRun listed = runCli(lab().cli + " spec example");
    ASSERT_EQ(listed.code, 0) << listed.err;
    const std::size_t before = lab().jobCount();
    int checked = 0;
    for (const auto& line : textLines(listed.out)) {
        const auto words = cells(line);
        if (words.empty() || words[0] == "NAME" || words[0][0] == '(') continue;
        // The example, through a pipe, as a new user would try it.
        const CliRun check =
            runCli(lab().cli + " spec example " + words[0] + " | " + lab().cli + " spec check -");
        EXPECT_EQ(check.code, 0) << words[0] << ": " << check.err;
        EXPECT_NE(check.err.find("valid: "), std::string::npos) << check.err;
        const auto resolved = nlohmann::json::parse(check.out, nullptr, false);
        ASSERT_FALSE(resolved.is_discarded()) << check.out;
        static const std::set<std::string> kKinds = {"specimen", "growth", "pullout", "shear",
                                                     "sweep"};
        if (kKinds.count(words[0]) == 0) continue;  // a shipped study: valid is enough
        EXPECT_TRUE(resolved.contains(words[0])) << words[0] << check.out;
        ++checked;
    }
    EXPECT_GE(checked, 5);  // specimen, growth, pullout, shear, sweep
    EXPECT_EQ(lab().jobCount(), before);
    const CliRun typo = runCli(lab().cli + " spec example growht");
    EXPECT_EQ(typo.code, 2);
    EXPECT_NE(typo.err.find("did you mean 'growth'?"), std::string::npos) << typo.err;
}

TEST(CliSpec, ExplainGivesTheServersDefaultUnitAndTheRangeItRefusesBy) {
    const CliRun csv = runCli(lab().cli + " spec explain porosity -o csv");
    ASSERT_EQ(csv.code, 0) << csv.err;
    EXPECT_EQ(textLines(csv.out).at(0), "FIELD,DEFAULT,UNIT,RANGE");
    EXPECT_NE(csv.out.find("\nspecimen.porosity,"), std::string::npos) << csv.out;
    const CliRun porosity = runCli(lab().cli + " spec explain porosity -o json");
    ASSERT_EQ(porosity.code, 0) << porosity.err;
    nlohmann::json field;
    const auto explained = nlohmann::json::parse(porosity.out);
    for (const auto& f : explained["fields"])
        if (f["path"] == "specimen.porosity") field = f;
    ASSERT_FALSE(field.is_null()) << porosity.out;
    // The default is the core's; the range is the one a refusal states.
    EXPECT_DOUBLE_EQ(std::stod(field["value_json"].get<std::string>()), SpecimenSpec<2>{}.porosity);
    const std::string range = field["range"];
    EXPECT_EQ(range, "(0, 1)");
    EXPECT_EQ(field["min_open"], true);
    EXPECT_EQ(field["max"], 1.0);
    v1::SubmitJobResponse resp;
    const auto refused = lab().client().submit(specimenSpec(R"({"porosity": 1.5})"), &resp);
    EXPECT_NE(refused.error_message().find("must be in " + range), std::string::npos)
        << refused.error_message();

    const CliRun diameter = runCli(lab().cli + " spec explain growth.roots");
    ASSERT_EQ(diameter.code, 0) << diameter.err;
    bool sawDiameter = false;
    for (const auto& line : textLines(diameter.out)) {
        const auto c = cells(line);
        if (!c.empty() && c[0] == "growth.roots[0].diameter_m") {
            sawDiameter = true;
            ASSERT_GE(c.size(), 4u) << line;
            EXPECT_EQ(c[2], "m") << line;
        }
        if (!c.empty() && c[0] != "FIELD") {
            EXPECT_EQ(c[0].rfind("growth.roots[0].", 0), 0u) << line;
        }
    }
    EXPECT_TRUE(sawDiameter) << diameter.out;

    const CliRun three = runCli(lab().cli +
                                " spec explain porosity --kind specimen --set specimen.dimension=3 "
                                "--set specimen.box_m=[0.02,0.02,0.02] -o csv");
    ASSERT_EQ(three.code, 0) << three.err;
    EXPECT_NE(three.out.find("specimen.porosity,0.4,"), std::string::npos) << three.out;

    const CliRun typo = runCli(lab().cli + " spec explain porostiy");
    EXPECT_EQ(typo.code, 4);
    EXPECT_NE(typo.err.find("did you mean 'porosity'?"), std::string::npos) << typo.err;
}

TEST(CliSpec, CheckRefusesAsSubmitWouldAndSetFollowsTheSweepPaths) {
    const std::string spec = lab().dir.file("s.json");
    ASSERT_EQ(runCli(lab().cli + " spec example specimen > " + spec).code, 0);
    const CliRun bad = runCli(lab().cli + " spec check " + spec + " --set specimen.porosity=1.2");
    EXPECT_EQ(bad.code, 3);
    EXPECT_NE(bad.err.find("INVALID_ARGUMENT: specimen.porosity = 1.2: must be in (0, 1)"),
              std::string::npos)
        << bad.err;
    const CliRun misspelt = runCli(lab().cli + " submit " + spec + " --set specimen.sead=7");
    EXPECT_EQ(misspelt.code, 3);
    EXPECT_NE(misspelt.err.find("did you mean 'seed'?"), std::string::npos) << misspelt.err;
    const CliRun beyond = runCli(lab().cli + " submit " + spec + " --set specimen.box_m[2]=0.1");
    EXPECT_EQ(beyond.code, 3);
    EXPECT_NE(beyond.err.find("'specimen.box_m[2]' is not a path into the spec"), std::string::npos)
        << beyond.err;

    const CliRun piped = runCli("cat " + spec + " | " + lab().cli +
                                " submit - --set specimen.seed=11 --set specimen.box_m[0]=0.021");
    ASSERT_EQ(piped.code, 0) << piped.err;
    const std::string id = piped.out.substr(0, piped.out.find(' '));
    const v1::Job job = lab().client().get(id);
    EXPECT_EQ(job.spec().specimen().seed(), 11u);
    EXPECT_DOUBLE_EQ(job.spec().specimen().box_m(0), 0.021);
    EXPECT_DOUBLE_EQ(job.spec().specimen().box_m(1), 0.025);  // the file's
    (void)lab().client().cancel(id);
}

TEST(CliSpec, TableHasARowPerChildAndTheMeanAndStandardErrorOverAnAxis) {
    const std::string sweep = lab().sweep();
    const CliRun table = runCli(lab().cli + " table " + sweep + " -o csv");
    ASSERT_EQ(table.code, 0) << table.err;
    const auto rows = textLines(table.out);
    ASSERT_EQ(rows.size(), 3u) << table.out;  // header, two children
    EXPECT_EQ(rows[0].rfind("CHILD,specimen.seed,", 0), 0u) << rows[0];
    EXPECT_NE(rows[0].find("porosity"), std::string::npos) << rows[0];

    // The porosity the two children reached, from their own results.
    std::vector<double> porosity;
    for (const auto& child : lab().client().list([&] {
             v1::ListJobsRequest r;
             r.set_parent_id(sweep);
             return r;
         }())) {
        const v1::JobResult result = lab().client().result(child.id());
        for (const auto& m : result.metrics())
            if (m.name() == "porosity") porosity.push_back(m.value());
    }
    ASSERT_EQ(porosity.size(), 2u);
    const double mean = 0.5 * (porosity[0] + porosity[1]);
    const double se = std::abs(porosity[0] - porosity[1]) / 2.0;  // s/√2 with s = |a−b|/√2

    const CliRun grouped = runCli(lab().cli + " table " + sweep + " --mean-over seed -o json");
    ASSERT_EQ(grouped.code, 0) << grouped.err;
    const auto doc = nlohmann::json::parse(grouped.out);
    ASSERT_EQ(doc.size(), 1u) << grouped.out;
    EXPECT_EQ(doc[0]["n"], 2);
    EXPECT_NEAR(doc[0]["porosity"]["mean"].get<double>(), mean, 1e-12);
    EXPECT_NEAR(doc[0]["porosity"]["se"].get<double>(), se, 1e-12);
    const CliRun text = runCli(lab().cli + " table " + sweep + " --mean-over seed");
    EXPECT_NE(text.out.find(" ± "), std::string::npos) << text.out;

    const CliRun noAxis = runCli(lab().cli + " table " + sweep + " --mean-over sed");
    EXPECT_EQ(noAxis.code, 2);
    EXPECT_NE(noAxis.err.find("did you mean 'specimen.seed'?"), std::string::npos) << noAxis.err;
}

TEST(CliSpec, CompareShowsMetricsSideBySideWithDifferences) {
    const std::string sweep = lab().sweep();
    v1::ListJobsRequest r;
    r.set_parent_id(sweep);
    const auto children = lab().client().list(r);
    ASSERT_EQ(children.size(), 2u);
    const std::string a = children[0].id(), b = children[1].id();
    const CliRun cmp = runCli(lab().cli + " compare " + a + " " + b + " -o csv");
    ASSERT_EQ(cmp.code, 0) << cmp.err;
    const auto rows = textLines(cmp.out);
    ASSERT_GE(rows.size(), 2u);
    EXPECT_EQ(rows[0], "METRIC,UNIT," + a + "," + b + ",Δ " + b + ",Δ% " + b);
    double pa = 0, pb = 0;
    const v1::JobResult ra = lab().client().result(a), rb = lab().client().result(b);
    for (const auto& m : ra.metrics())
        if (m.name() == "porosity") pa = m.value();
    for (const auto& m : rb.metrics())
        if (m.name() == "porosity") pb = m.value();
    bool saw = false;
    for (const auto& row : rows) {
        if (row.rfind("porosity,", 0) != 0) continue;
        saw = true;
        std::vector<std::string> f;
        std::stringstream in(row);
        for (std::string x; std::getline(in, x, ',');) f.push_back(x);
        ASSERT_EQ(f.size(), 6u) << row;
        EXPECT_NEAR(std::stod(f[4]), pb - pa, 1e-6 * std::abs(pa)) << row;
    }
    EXPECT_TRUE(saw) << cmp.out;
    const CliRun notSweep = runCli(lab().cli + " table " + a);
    EXPECT_EQ(notSweep.code, 3);
    EXPECT_NE(notSweep.err.find("not a sweep"), std::string::npos) << notSweep.err;
}

/// The line of `text` that holds `key` ("\"porosity\":"), trimmed of its indent; "" if none.
std::string lineWith(const std::string& text, const std::string& key) {
    for (const auto& line : textLines(text)) {
        const auto at = line.find(key);
        if (at != std::string::npos) return line.substr(line.find_first_not_of(' '));
    }
    return "";
}

/// The server's field table of `spec` (ResolveSpec's request_fields), by path.
std::map<std::string, v1::SpecField> requestFields(const v1::JobSpec& spec) {
    v1::ResolveSpecRequest req;
    *req.mutable_spec() = spec;
    v1::ResolveSpecResponse resp;
    Client c = lab().client();
    auto ctx = c.context();
    EXPECT_TRUE(c.stub().ResolveSpec(ctx.get(), req, &resp).ok());
    std::map<std::string, v1::SpecField> out;
    for (const auto& f : resp.request_fields()) out[f.path()] = f;
    return out;
}

TEST(CliSpec, AnExampleIsCommentedFromTheServersFieldTableAndSubmitsUnchanged) {
    const std::string commented = lab().dir.file("growth-commented.json");
    const std::string plain = lab().dir.file("growth-plain.json");
    ASSERT_EQ(runCli(lab().cli + " spec example growth > " + commented).code, 0);
    ASSERT_EQ(runCli(lab().cli + " spec example growth --plain > " + plain).code, 0);
    const std::string text = readAllText(commented);
    const auto fields = requestFields(parseSpec(readAllText(plain)));
    // The embedded specimen's fields too, by their path in the example; the range the server
    // checks, with its unit, else the unit.
    const v1::SpecField& porosity = fields.at("growth.specimen.spec.porosity");
    ASSERT_TRUE(porosity.has_range());
    EXPECT_EQ(lineWith(text, "\"porosity\":"), "\"porosity\": 0.22,  // " + porosity.range());
    const v1::SpecField& diameter = fields.at("growth.roots[0].diameter_m");
    ASSERT_TRUE(diameter.has_range());
    EXPECT_EQ(diameter.range(), "(0, 0.0125] m");  // half the 25 mm box
    EXPECT_EQ(lineWith(text, "\"diameter_m\":"), "\"diameter_m\": 0.003,  // (0, 0.0125] m");
    EXPECT_EQ(lineWith(text, "\"box_m\":"), "\"box_m\": [0.025, 0.025],  // " +
                                                fields.at("growth.specimen.spec.box_m[0]").range());
    EXPECT_NE(lineWith(text, "\"elongation_rate_m_per_s\":").find("  // "), std::string::npos);
    // The commented text is valid input: it resolves (and so submits) as the plain one does.
    const CliRun a = runCli(lab().cli + " spec check " + commented);
    const CliRun b = runCli(lab().cli + " spec check " + plain);
    ASSERT_EQ(a.code, 0) << a.err;
    EXPECT_EQ(a.out, b.out);
    EXPECT_EQ(a.err, b.err);
    // A comment does not hide a syntax error: its line is still named.
    const std::string broken = lab().dir.file("broken.json");
    std::ofstream(broken) << "{\"specimen\": // no value\n}\n";
    const CliRun bad = runCli(lab().cli + " spec check " + broken);
    EXPECT_EQ(bad.code, 3);
    EXPECT_NE(bad.err.find(broken + ":2:"), std::string::npos) << bad.err;
    EXPECT_NE(bad.err.find("syntax error"), std::string::npos) << bad.err;
}

/// The names of enum `e`'s values, as the RANGE column lists them ("A|B").
std::string enumValues(const google::protobuf::EnumDescriptor& e) {
    std::string out;
    for (int k = 0; k < e.value_count(); ++k) out += (k ? "|" : "") + e.value(k)->name();
    return out;
}

TEST(CliSpec, ExplainListsAnEnumsValuesFromTheProto) {
    const CliRun csv = runCli(lab().cli + " spec explain --kind specimen -o csv");
    ASSERT_EQ(csv.code, 0) << csv.err;
    std::map<std::string, std::vector<std::string>> rows;
    for (const auto& line : textLines(csv.out)) {
        std::vector<std::string> f;
        std::stringstream in(line);
        for (std::string x; std::getline(in, x, ',');) f.push_back(x);
        if (!f.empty()) rows[f[0]] = f;
    }
    ASSERT_EQ(rows.count("specimen.method"), 1u) << csv.out;
    EXPECT_EQ(rows["specimen.method"].at(3), enumValues(*v1::PreparationMethod_descriptor()));
    for (const char* pair : {"specimen.soil.model", "specimen.wall.model"}) {
        ASSERT_EQ(rows.count(pair), 1u) << csv.out;
        EXPECT_EQ(rows[pair].at(3), enumValues(*v1::ContactParams::Model_descriptor())) << pair;
    }
    const CliRun json = runCli(lab().cli + " spec explain method -o json");
    ASSERT_EQ(json.code, 0) << json.err;
    const auto doc = nlohmann::json::parse(json.out);
    nlohmann::json method;
    for (const auto& f : doc["fields"])
        if (f["path"] == "specimen.method") method = f;
    ASSERT_TRUE(method.is_object()) << json.out;
    EXPECT_EQ(method["choices"].size(),
              static_cast<std::size_t>(v1::PreparationMethod_descriptor()->value_count()));
}

TEST(CliSpec, ContactFieldsShowTheCoresBounds) {
    const CliRun json = runCli(lab().cli + " spec explain soil --kind specimen -o json");
    ASSERT_EQ(json.code, 0) << json.err;
    std::map<std::string, nlohmann::json> byPath;
    const auto doc = nlohmann::json::parse(json.out);
    for (const auto& f : doc["fields"]) byPath[f["path"].get<std::string>()] = f;
    // The core's table, under its own names; the server names them as its proto does.
    const std::map<std::string, std::string> proto = {
        {"effectiveModulus", "effective_modulus_pa"},
        {"stiffnessRatio", "stiffness_ratio"},
        {"friction", "friction"},
        {"rollingFriction", "rolling_friction"},
        {"normalDampingRatio", "normal_damping_ratio"}};
    ContactFieldNames names;
    names.normalStiffness = names.shearStiffness = names.shearDampingRatio = nullptr;
    names.normalDampingCoeff = names.shearDampingCoeff = nullptr;
    const auto bounds = contactFieldBounds(names);
    ASSERT_EQ(bounds.size(), proto.size());
    for (const ContactFieldBound& b : bounds) {
        const nlohmann::json& f = byPath["specimen.soil." + proto.at(b.field)];
        ASSERT_TRUE(f.is_object()) << b.field << json.out;
        EXPECT_EQ(f["has_range"], true) << b.field;
        // protobuf's JSON leaves out a 0 and a false
        EXPECT_EQ(f.value("min", 0.0), b.min) << b.field;
        EXPECT_EQ(f.value("min_open", false), b.minOpen) << b.field;
        if (std::isinf(b.max)) {
            EXPECT_EQ(f["max"], "Infinity") << b.field;  // protobuf's JSON of +∞
        } else {
            EXPECT_EQ(f["max"], b.max) << b.field;
        }
    }
    EXPECT_EQ(byPath["specimen.soil.friction"]["range"], "[0, ∞)");
    EXPECT_EQ(byPath["specimen.soil.normal_damping_ratio"]["range"], "[0, 1]");
    EXPECT_EQ(byPath["specimen.soil.effective_modulus_pa"]["range"], "(0, ∞) Pa");
    // The range is the one a refusal enforces.
    v1::SubmitJobResponse resp;
    const auto refused =
        lab().client().submit(specimenSpec(R"({"soil": {"normal_damping_ratio": 1.5}})"), &resp);
    EXPECT_NE(refused.error_message().find("specimen.soil.normal_damping_ratio = 1.5: must be in "
                                           "[0, 1]"),
              std::string::npos)
        << refused.error_message();
}

}  // namespace
}  // namespace rhizo::server::testing
