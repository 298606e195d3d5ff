#pragma once
// Running the real `rhizo` binary in a test: its exit code, stdout and stderr (bounded by
// coreutils' timeout), and the lines of a text.
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/service/jobs/temp_dir.hpp"

namespace rhizo::server::testing {

struct CliRun {
    int code = -1;
    std::string out, err;
};

inline std::string readAllText(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

namespace detail {

/// Runs the shell line `line` with its stderr to a file of its own: exit code, stdout, stderr.
inline CliRun runLine(const std::string& line) {
    static TempDir dir;
    static int n = 0;
    const std::string errFile = dir.file("stderr-" + std::to_string(++n));
    CliRun r;
    FILE* pipe = ::popen((line + " 2>" + errFile).c_str(), "r");
    if (pipe == nullptr) return r;
    char buf[4096];
    for (std::size_t k; (k = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.out.append(buf, k);
    const int status = ::pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = readAllText(errFile);
    return r;
}

}  // namespace detail

/// Runs `command` through the shell (pipes allowed), at most `seconds` for the whole line.
inline CliRun runCli(const std::string& command, int seconds = 60) {
    return detail::runLine("timeout " + std::to_string(seconds) + " sh -c '" + command + "'");
}

/// Runs one command (its first word bounded by coreutils' timeout), at most `seconds`; unlike
/// runCli the command may hold single quotes.
inline CliRun runCommand(const std::string& command, int seconds = 60) {
    return detail::runLine("timeout " + std::to_string(seconds) + " " + command);
}

inline std::vector<std::string> textLines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

}  // namespace rhizo::server::testing
