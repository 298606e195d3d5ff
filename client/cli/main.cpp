// rhizo: the command-line client of rhizod. Thin: every subcommand is one or two RPCs
// (client/cli/commands_*.cpp) whose answers are printed as tables, protobuf JSON or CSV
// (client/cli/output.hpp). The exit codes are in client/cli/errors.hpp and `rhizo --help`.
#include <CLI/CLI.hpp>
#include <cctype>
#include <cstdio>
#include <set>

#include "client/cli/commands.hpp"
#include "client/cli/commands_see.hpp"
#include "client/cli/errors.hpp"

namespace {

using namespace rhizo;
using namespace rhizo::cli;

/// What the command line asked for, filled in by CLI11.
struct Request {
    ConnectionOptions conn;
    SubmitOptions submit;
    std::string id, name, kind, state;
    std::map<const CLI::App*, std::string> output;  ///< --output of each read command
    bool all = false, csv = false;
    int pageSize = 0;  ///< list --page-size
    v1::ListJobsRequest list;
};

/// Adds `-o/--output` to a read command.
void addOutput(CLI::App* cmd, Request& r, const char* defaultFormat) {
    r.output[cmd] = defaultFormat;
    cmd->add_option("-o,--output", r.output[cmd], "table|json|csv")
        ->check(CLI::IsMember({"table", "json", "csv"}))
        ->capture_default_str();
}

std::string upper(std::string s) {
    for (auto& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return s;
}

/// The first word of argv that is not a global option or its value: the command typed.
std::string typedCommand(int argc, char** argv) {
    static const std::set<std::string> withValue = {"--server", "--token-file", "--tls-ca",
                                                    "--timeout", "--connect-timeout"};
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (withValue.count(a)) {
            ++k;
        } else if (a.empty() || a[0] != '-') {
            return a;
        }
    }
    return "";
}

/// The exit code of a refused command line, with a suggestion for a misspelt command.
int usageError(CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
    const std::string typed = typedCommand(argc, argv);
    std::vector<std::string> names;
    for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; }))
        names.push_back(sub->get_name());
    if (!typed.empty() && std::find(names.begin(), names.end(), typed) == names.end()) {
        const std::string near = nearest(typed, names);
        return fail(kExitUsage, "unknown command '" + typed + "'" +
                                    (near.empty() ? "" : "; did you mean '" + near + "'?") +
                                    " (rhizo --help lists them)");
    }
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
}

int listCommand(Connection& c, Request& r, Format f) {
    v1::JobKind k{};
    v1::JobState st{};
    if (!r.kind.empty() && !v1::JobKind_Parse("JOB_KIND_" + upper(r.kind), &k))
        return fail(kExitUsage, "unknown kind " + r.kind);
    if (!r.state.empty() && !v1::JobState_Parse("JOB_STATE_" + upper(r.state), &st))
        return fail(kExitUsage, "unknown state " + r.state);
    r.list.set_kind(k);
    r.list.set_state(st);
    r.list.set_page_size(r.pageSize);
    return listJobs(c, r.list, r.all, f);
}

void addGlobalOptions(CLI::App& app, Request& r) {
    app.add_option("--server", r.conn.server, "rhizod address")
        ->envname("RHIZO_SERVER")
        ->capture_default_str();
    app.add_option("--token-file", r.conn.tokenFile, "bearer token file (or $RHIZO_TOKEN)");
    app.add_option("--tls-ca", r.conn.tlsCa, "CA certificate (PEM) for a TLS server");
    app.add_option("--timeout", r.conn.timeoutSeconds, "deadline of a call [s]")
        ->capture_default_str();
    app.add_option("--connect-timeout", r.conn.connectTimeoutSeconds,
                   "how long to wait for the server to answer [s]")
        ->capture_default_str();
}

CLI::App* addList(CLI::App& app, Request& r) {
    auto* ls = app.add_subcommand("list", "list jobs (newest last)");
    ls->add_option("--kind", r.kind, "specimen|growth|pullout|shear|sweep");
    ls->add_option("--state", r.state, "queued|running|succeeded|failed|cancelled");
    ls->add_option("--label", *r.list.mutable_label(), "key=value");
    ls->add_option("--owner", *r.list.mutable_owner(), "jobs this user submitted");
    ls->add_option("--parent", *r.list.mutable_parent_id(), "children of this sweep");
    ls->add_option("--page-size", r.pageSize, "jobs per page");
    ls->add_option("--page-token", *r.list.mutable_page_token(), "continue a listing");
    ls->add_flag("--all", r.all, "every page");
    addOutput(ls, r, "table");
    return ls;
}

CLI::App* addSubmit(CLI::App& app, Request& r) {
    auto* sub = app.add_subcommand("submit", "submit a job spec (JSON of rhizo.v1.JobSpec)");
    sub->add_option("spec", r.submit.file, "spec file (- = standard input)")->required();
    sub->add_option("--set", r.submit.sets, "path=value: override a field (repeatable)");
    sub->add_option("--label", r.submit.labels, "key=value (repeatable)");
    sub->add_option("--idempotency-key", r.submit.idempotencyKey,
                    "a retried submission returns the same job");
    sub->add_flag("--watch", r.submit.watch, "watch the job until it ends");
    sub->footer(
        "Paths are the ones sweeps use (rhizo spec explain lists them).\nExamples:\n"
        "  rhizo submit g.json --set growth.roots[0].diameter_m=0.002 --watch\n"
        "  rhizo spec example specimen | rhizo submit - --set specimen.seed=7");
    return sub;
}

/// `-o` and `--refresh` of watch and submit --watch.
void addWatchOptions(CLI::App* cmd, WatchOptions& o) {
    cmd->add_option("-o,--output", o.output,
                    "auto (bars on a terminal, else json lines) | json | text")
        ->check(CLI::IsMember({"auto", "json", "text"}))
        ->capture_default_str();
    cmd->add_option("--refresh", o.refreshSeconds,
                    "seconds between redraws / progress lines (0 = 0.5 on a terminal, 5 piped)");
}

/// An example for each read command's --help (the others set theirs where they are made).
void addExamples(std::map<std::string, CLI::App*>& byId, CLI::App* list, CLI::App* health) {
    byId["get"]->footer(
        "Examples:\n  rhizo get j-7\n  rhizo get j-7 -o table");
    byId["cancel"]->footer(
        "Cancels the job and its unfinished dependents (a sweep: its children); prints the "
        "state after it.\nExample:\n  rhizo cancel j-7");
    byId["result"]->footer("Examples:\n  rhizo result j-7\n  rhizo result j-7 -o csv > m.csv");
    byId["series"]->footer(
        "Examples:\n  rhizo series j-7                      # every series, as a table\n"
        "  rhizo series j-7 --name force_displacement -o csv");
    byId["trajectory"]->footer(
        "A growth's roots as grown; a pullout's or rooted shear's as it ends.\nExamples:\n"
        "  rhizo trajectory j-2\n  rhizo trajectory j-3 -o csv > roots.csv");
    list->footer(
        "Examples:\n  rhizo list --state running\n  rhizo list --parent j-9 -o csv"
        "   # a sweep's children");
    health->footer(
        "Exit 0 when the server answers, 5 when it is unavailable.\nExample:\n"
        "  rhizo --server 127.0.0.1:50051 health");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"rhizo: submit, watch and read simulation jobs of a rhizod server"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("rhizo ") + RHIZO_MODEL_VERSION);
    app.footer(kExitCodesHelp);
    Request r;
    addGlobalOptions(app, r);
    auto* sub = addSubmit(app, r);
    std::vector<std::unique_ptr<CommandGroup>> groups;
    groups.push_back(makeSpecCommands());
    groups.push_back(makeTableCommands());
    for (auto& g : groups) g->add(app);
    std::map<std::string, CLI::App*> byId;
    for (auto [cmd, help] :
         {std::pair{"get", "show a job"},
          std::pair{"watch", "follow a job, its inputs and a sweep's children to the end"},
          std::pair{"cancel", "cancel a job and its dependents"},
          std::pair{"result", "metrics of a job"}, std::pair{"series", "named curves of a job"},
          std::pair{"trajectory", "root polylines of a growth, pullout or rooted shear"}}) {
        auto* s = app.add_subcommand(cmd, help);
        s->add_option("id", r.id, "job id (j-N)")->required();
        byId[cmd] = s;
    }
    for (auto* w : {sub, byId["watch"]}) addWatchOptions(w, r.submit.watchOptions);
    byId["watch"]->footer(
        "Follows the job's running inputs and a sweep's children too; reconnects after a\n"
        "server restart. Ctrl-C stops watching (exit 130), never the job.\nExamples:\n"
        "  rhizo watch j-7\n  rhizo watch j-7 -o json | jq -c 'select(.progress)'");
    addOutput(byId["get"], r, "json");
    addOutput(byId["result"], r, "table");
    addOutput(byId["series"], r, "table");
    addOutput(byId["trajectory"], r, "table");
    byId["series"]->add_option("--name", r.name, "one series only");
    byId["series"]->add_flag("--csv", r.csv, "the same as --output csv");
    byId["trajectory"]->add_flag("--csv", r.csv, "the same as --output csv");
    auto* ls = addList(app, r);
    auto* hc = app.add_subcommand("health", "is the server reachable");
    addExamples(byId, ls, hc);
    PlotOptions plot;
    ExportOptions exported;
    auto* pl = addPlotCommand(app, plot);
    auto* ex = addExportCommand(app, exported);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return usageError(app, e, argc, argv);
    }
    Format f = Format::kTable;
    for (const auto& [cmd, text] : r.output) {
        if (cmd->parsed()) parseFormat(r.csv ? "csv" : text, &f);
    }

    CommandGroup* group = nullptr;
    for (auto& g : groups) {
        if (g->parsed()) group = g.get();
    }
    if (group != nullptr) {
        if (const int code = group->prepare(); code >= 0) return code;
    }
    v1::SubmitJobRequest submission;
    if (sub->parsed()) {
        if (const int code = prepareSubmit(r.submit, &submission); code != kExitOk) return code;
    }
    std::string error;
    auto c = Connection::open(r.conn, &error);
    if (!c) return fail(kExitDenied, error);
    if (auto s = c->connect(); !s.ok()) return failed(s, c->server());
    if (group != nullptr) return group->run(*c);
    if (sub->parsed()) return submitJob(*c, submission, r.submit.watch, r.submit.watchOptions);
    if (hc->parsed()) return health(*c);
    if (pl->parsed()) return plotJob(*c, plot);
    if (ex->parsed()) return exportJob(*c, exported);
    if (ls->parsed()) return listCommand(*c, r, f);
    if (byId["get"]->parsed()) return getJob(*c, r.id, f);
    if (byId["watch"]->parsed()) return watchJob(*c, r.id, r.submit.watchOptions);
    if (byId["cancel"]->parsed()) return cancelJob(*c, r.id);
    if (byId["result"]->parsed()) return getResult(*c, r.id, f);
    if (byId["series"]->parsed()) return getSeries(*c, r.id, r.name, f);
    return getTrajectory(*c, r.id, f);
}
