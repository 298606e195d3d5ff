#pragma once
// rhizod as a real child process (fork + exec), for kill -9 and signal tests. The port is read
// from its banner line on stdout; every wait is bounded; it is killed by its pid only.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <string>
#include <vector>

namespace rhizo::server::testing {

/// rhizod's arguments for a child on `db` that runs one job at a time on one thread.
inline std::vector<std::string> oneSlotArgs(const std::string& db) {
    return {"--listen", "127.0.0.1:0", "--db", db, "--slots", "1", "--threads-per-job", "1"};
}

class ChildServer {
  public:
    explicit ChildServer(std::vector<std::string> args) {
        int out[2];
        if (::pipe(out) != 0) return;
        pid_ = ::fork();
        if (pid_ == 0) {
            ::dup2(out[1], 1);
            ::dup2(out[1], 2);
            ::close(out[0]);
            std::vector<char*> argv;
            static std::string path = RHIZOD_PATH;
            argv.push_back(path.data());
            for (auto& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            ::execv(path.c_str(), argv.data());
            ::_exit(127);
        }
        ::close(out[1]);
        out_ = out[0];
        port_ = readPort();
    }
    ~ChildServer() {
        if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
        if (out_ >= 0) ::close(out_);
    }
    int port() const { return port_; }
    pid_t pid() const { return pid_; }
    /// Sends `signal` and waits (bounded) for the exit; returns the exit status or -1.
    int signalAndWait(int signal, int seconds = 20) {
        if (pid_ <= 0) return -1;
        ::kill(pid_, signal);
        for (int k = 0; k < seconds * 100; ++k) {
            int status = 0;
            if (::waitpid(pid_, &status, WNOHANG) == pid_) {
                pid_ = -1;
                return status;
            }
            ::usleep(10'000);
        }
        return -1;
    }
    /// Everything it printed so far (after the banner).
    std::string drain() {
        std::string text;
        char buf[4096];
        while (true) {
            pollfd p{out_, POLLIN, 0};
            if (::poll(&p, 1, 100) <= 0) break;
            const ssize_t n = ::read(out_, buf, sizeof buf);
            if (n <= 0) break;
            text.append(buf, static_cast<std::size_t>(n));
        }
        return text;
    }
    /// The banner line, or (when it never came) the last line printed, e.g. the refusal.
    const std::string& banner() const { return port_ > 0 ? banner_ : lastLine_; }

  private:
    int readPort() {
        const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (std::chrono::steady_clock::now() < end) {
            pollfd p{out_, POLLIN, 0};
            if (::poll(&p, 1, 100) <= 0) continue;
            char c;
            if (::read(out_, &c, 1) != 1) break;
            if (c != '\n') {
                banner_ += c;
                continue;
            }
            std::smatch m;
            if (std::regex_search(banner_, m, std::regex("listening on [0-9.]+:([0-9]+)"))) {
                return std::stoi(m[1]);
            }
            lastLine_ = banner_;
            banner_.clear();
        }
        return 0;
    }

    pid_t pid_ = -1;
    int out_ = -1;
    int port_ = 0;
    std::string banner_, lastLine_;
};

}  // namespace rhizo::server::testing
