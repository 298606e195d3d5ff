// `rhizo spec`: learn the spec before submitting one. `example` prints a valid spec per kind,
// each field commented with its range and unit, `explain` every field with its default, unit
// and range (or an enum's values) and `check` a dry run of a file — all from the server's own
// resolution (ResolveSpec), so the CLI copies no default, bound or enum value.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/cli/commands.hpp"
#include "client/cli/errors.hpp"
#include "client/cli/spec_comments.hpp"
#include "client/cli/spec_examples.hpp"
#include "client/cli/spec_file.hpp"
#include "client/cli/spec_override.hpp"
#include "client/cli/text_table.hpp"

namespace rhizo::cli {

namespace {

/// What `explain` resolves per kind: the least a spec of that kind needs, so every value the
/// server fills in is its default (a growth's specimen is 20 mm taller than the default box, so
/// that the default root, 0.1 m, fits below the seed; the ranges that depend on the box are
/// this box's).
const std::vector<std::pair<std::string, std::string>>& skeletons() {
    static const std::vector<std::pair<std::string, std::string>> kSkeletons = {
        {"specimen", R"({"specimen": {}})"},
        {"growth", R"({"growth": {"specimen": {"spec": {"box_m": [0.1, 0.12]}}, "roots": [{}]}})"},
        {"pullout",
         R"({"pullout": {"growth": {"spec": {"specimen": {"spec": {"box_m": [0.1, 0.12]}},
                                            "roots": [{}]}}}})"},
        {"shear", R"({"shear": {"specimen": {}}})"},
        {"sweep",
         R"({"sweep": {"base": {"specimen": {}}, "axes": [{"field": "specimen.seed", "values": [1]}]}})"},
    };
    return kSkeletons;
}

/// Whether `field` names `path` or a part of it at name boundaries ("porosity" names
/// "specimen.porosity", "growth.roots" names "growth.roots[0].diameter_m").
bool names(const std::string& path, const std::string& field) {
    for (std::size_t at = path.find(field); at != std::string::npos;
         at = path.find(field, at + 1)) {
        const bool startOk = at == 0 || path[at - 1] == '.';
        const std::size_t end = at + field.size();
        const bool endOk = end == path.size() || path[end] == '.' || path[end] == '[';
        if (startOk && endOk) return true;
    }
    return false;
}

/// "diameter_m" of "growth.roots[0].diameter_m".
std::string lastName(const std::string& path) {
    const auto dot = path.find_last_of('.');
    const std::string name = dot == std::string::npos ? path : path.substr(dot + 1);
    return name.substr(0, name.find('['));
}

class SpecCommands final : public CommandGroup {
  public:
    void add(CLI::App& app) override {
        spec_ = app.add_subcommand("spec", "learn the job spec: examples, fields, a dry run");
        spec_->require_subcommand(1);
        example_ = spec_->add_subcommand("example", "print a valid spec of a kind (or list them)");
        example_->add_option("kind", kind_, "specimen|growth|pullout|shear|sweep or a study");
        example_->add_flag("--resolved", resolved_,
                           "as the server resolves it: every default filled in");
        example_->add_flag("--plain", plain_, "without comments (asks no server)");
        example_->footer(
            "Each field is commented (// ...) with the range the server checks it against, its\n"
            "unit and an enum's values, from the server's own field table; rhizo submit and\n"
            "spec check skip // comments, so the text is valid input as printed. The comments\n"
            "need the server; --plain prints the example without them, asking none.\n"
            "Examples:\n"
            "  rhizo spec example                 # the kinds and studies\n"
            "  rhizo spec example growth > g.json && rhizo submit g.json\n"
            "  rhizo spec example pullout --resolved");
        explain_ = spec_->add_subcommand("explain", "every field: default, unit, allowed range");
        explain_->add_option("field", field_, "a field or a part of its path (e.g. porosity)");
        explain_->add_option("--kind", kind_, "one kind only");
        explain_->add_option("--set", sets_, "path=value before resolving (repeatable)");
        addFormat(explain_, explainFormat_);
        explain_->footer(
            "Defaults are the server's; ranges are those it checks (some depend on other\n"
            "fields, e.g. a maximum diameter starts at the minimum); an enum's RANGE is its\n"
            "values (A|B|C), from the proto.\nExamples:\n"
            "  rhizo spec explain porosity\n  rhizo spec explain growth.roots -o csv\n"
            "  rhizo spec explain --kind specimen --set specimen.dimension=3 \\\n"
            "      --set specimen.box_m=[0.02,0.02,0.02]");
        check_ =
            spec_->add_subcommand("check", "dry-run a spec file: the resolved spec or why not");
        check_->add_option("file", file_, "spec file (- = standard input)")->required();
        check_->add_option("--set", sets_, "path=value (repeatable), as submit --set");
        addFormat(check_, checkFormat_);
        check_->footer(
            "Stores nothing. -o json prints the resolved spec; -o table|csv its fields.\n"
            "Example:\n  rhizo spec check g.json --set growth.roots[0].diameter_m=0.002");
    }

    bool parsed() const override { return spec_->parsed(); }

    int prepare() override {
        parseFormat(check_->parsed() ? checkFormat_ : explainFormat_, &f_);
        if (check_->parsed()) {
            std::string error;
            if (!readSpecFile(file_, &checked_, &error) ||
                !applyOverrides(sets_, &checked_, &error))
                return fail(kExitInvalid, error);
            return -1;
        }
        if (!example_->parsed()) return -1;
        if (kind_.empty()) {
            TextTable t({"NAME", "WHAT"});
            for (const auto& e : specExamples()) t.add({e.name, e.summary});
            std::printf("%s(rhizo spec example NAME prints one)\n", t.aligned().c_str());
            return kExitOk;
        }
        const SpecExample* e = find(kind_);
        if (e == nullptr) return kExitUsage;
        if (plain_) {
            std::printf("%s", e->json.c_str());
            return kExitOk;
        }
        std::string error;
        if (!parseSpec(e->json, e->name, &checked_, &error)) return fail(kExitInvalid, error);
        exampleJson_ = e->json;
        return -1;
    }

    int run(Connection& c) override {
        if (explain_->parsed()) return explain(c);
        v1::ResolveSpecResponse resp;
        const bool commented = example_->parsed() && !resolved_;
        if (auto s = resolve(c, checked_, &resp); !s.ok()) return failed(s, c.server());
        if (commented) {
            std::printf("%s", commentedSpec(exampleJson_, resp.request_fields()).c_str());
        } else if (example_->parsed() || f_ == Format::kJson) {
            std::printf("%s\n", toJson(resp.resolved()).c_str());
        } else {
            printFields(resp.fields());
        }
        if (check_->parsed()) {
            std::fflush(stdout);
            std::fprintf(
                stderr, "valid: %s\n",
                resp.existing_job_id().empty()
                    ? ("a submission adds " + std::to_string(resp.new_jobs()) + " job(s)").c_str()
                    : ("an identical job exists, " + resp.existing_job_id()).c_str());
        }
        return kExitOk;
    }

  private:
    static void addFormat(CLI::App* cmd, std::string& format) {
        cmd->add_option("-o,--output", format, "table|json|csv")
            ->check(CLI::IsMember({"table", "json", "csv"}))
            ->capture_default_str();
    }

    const SpecExample* find(const std::string& name) {
        examples_ = specExamples();
        std::vector<std::string> all;
        for (const auto& e : examples_) {
            if (e.name == name) return &e;
            all.push_back(e.name);
        }
        const std::string near = nearest(name, all);
        fail(kExitUsage, "no example '" + name + "'" +
                             (near.empty() ? "" : "; did you mean '" + near + "'?") +
                             " (rhizo spec example lists them)");
        return nullptr;
    }

    static grpc::Status resolve(Connection& c, const v1::JobSpec& spec,
                                v1::ResolveSpecResponse* resp) {
        v1::ResolveSpecRequest req;
        *req.mutable_spec() = spec;
        auto ctx = c.context();
        return c.stub().ResolveSpec(ctx.get(), req, resp);
    }

    int explain(Connection& c) {
        v1::ResolveSpecResponse all;
        bool known = kind_.empty();
        for (const auto& [kind, json] : skeletons()) {
            if (!kind_.empty() && kind != kind_) continue;
            if (kind_.empty() && kind == "sweep" && field_.rfind("sweep", 0) != 0)
                continue;  // a sweep's own fields (its axes) only when asked for by name
            known = true;
            v1::JobSpec spec;
            std::string error;
            if (!parseSpec(json, kind, &spec, &error)) return fail(kExitOther, error);
            if (kind_ == kind && !applyOverrides(sets_, &spec, &error))
                return fail(kExitInvalid, error);
            v1::ResolveSpecResponse resp;
            if (auto s = resolve(c, spec, &resp); !s.ok()) return failed(s, c.server());
            for (const auto& f : resp.fields()) {
                if (f.path().rfind("sweep.base.", 0) == 0) continue;  // the base's own kind
                if (field_.empty() || names(f.path(), field_)) *all.add_fields() = f;
            }
        }
        if (!known) return fail(kExitUsage, "unknown kind '" + kind_ + "'");
        if (all.fields_size() == 0 && !field_.empty()) return noField(c);
        if (f_ == Format::kJson) {
            std::printf("%s\n", toJson(all).c_str());
        } else {
            printFields(all.fields());
        }
        return kExitOk;
    }

    /// NOT_FOUND for a field no kind has, with the nearest field name.
    int noField(Connection& c) {
        std::vector<std::string> all;
        for (const auto& [kind, json] : skeletons()) {
            v1::JobSpec spec;
            std::string error;
            v1::ResolveSpecResponse resp;
            if (!parseSpec(json, kind, &spec, &error) || !resolve(c, spec, &resp).ok()) continue;
            for (const auto& f : resp.fields()) all.push_back(lastName(f.path()));
        }
        const std::string near = nearest(lastName(field_), all);
        return fail(kExitNotFound, "no field '" + field_ + "' in any spec" +
                                       (near.empty() ? "" : "; did you mean '" + near + "'?"));
    }

    void printFields(const google::protobuf::RepeatedPtrField<v1::SpecField>& fields) const {
        TextTable t({"FIELD", "DEFAULT", "UNIT", "RANGE"});
        for (const auto& f : fields) {
            // A range the server checks, else an enum's values (from the proto's descriptor).
            const std::string range = f.has_range() ? f.range() : choicesText(f);
            t.add({f.path(), f.value_json(), f.unit(), range});
        }
        std::printf("%s", f_ == Format::kCsv ? t.csv().c_str() : t.aligned().c_str());
    }

    CLI::App *spec_ = nullptr, *example_ = nullptr, *explain_ = nullptr, *check_ = nullptr;
    std::string exampleJson_;  ///< the example `example` prints, before its comments
    std::string kind_, field_, file_, explainFormat_ = "table", checkFormat_ = "json";
    std::vector<std::string> sets_;
    bool resolved_ = false, plain_ = false;
    Format f_ = Format::kTable;
    v1::JobSpec checked_;
    std::vector<SpecExample> examples_;
};

}  // namespace

std::unique_ptr<CommandGroup> makeSpecCommands() { return std::make_unique<SpecCommands>(); }

}  // namespace rhizo::cli
