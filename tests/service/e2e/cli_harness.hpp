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

/// Runs `command` through the shell (pipes allowed), at most `seconds`.
inline CliRun runCli(const std::string& command, int seconds = 60) {
    static TempDir dir;
    static int n = 0;
    const std::string errFile = dir.file("stderr-" + std::to_string(++n));
    CliRun r;
    const std::string line =
        "timeout " + std::to_string(seconds) + " sh -c '" + command + "' 2>" + errFile;
    FILE* pipe = ::popen(line.c_str(), "r");
    if (pipe == nullptr) return r;
    char buf[4096];
    for (std::size_t k; (k = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.out.append(buf, k);
    const int status = ::pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = readAllText(errFile);
    return r;
}

inline std::vector<std::string> textLines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

}  // namespace rhizo::server::testing
