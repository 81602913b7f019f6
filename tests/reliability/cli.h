// tests/reliability/cli.h -- runs `prism` as a server would: a fresh process, a timeout, and
// a check of what it leaves behind. Header-only so that tests/reliability/ stays one program.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "support/geometry_files.h"

namespace prism::test {

struct Outcome {
    int status = -1;        ///< exit status, 128 + signal if killed by one, -2 on timeout
    bool timedOut = false;
    std::string out, err;
};

inline std::string slurpFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// Runs the program `exe` with args, killing it after `seconds`. A non-zero fileSizeLimit caps
/// every file the process writes at that many bytes (RLIMIT_FSIZE, with SIGXFSZ ignored, so a
/// write past it fails with EFBIG): a full disk, without needing to mount one.
inline Outcome runProgram(const std::string& program, const std::vector<std::string>& args, double seconds = 120,
                          rlim_t fileSizeLimit = 0) {
    TempDir io;
    const std::string outPath = io.path() + "/stdout", errPath = io.path() + "/stderr";
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        const int o = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(o, 1);
        ::dup2(e, 2);
        if (fileSizeLimit) {
            ::signal(SIGXFSZ, SIG_IGN);
            const rlimit lim{fileSizeLimit, fileSizeLimit};
            ::setrlimit(RLIMIT_FSIZE, &lim);
        }
        std::vector<std::string> copy = args;
        std::string exe = program;
        std::vector<char*> argv{exe.data()};
        for (auto& a : copy) argv.push_back(a.data());
        argv.push_back(nullptr);
        ::execv(exe.c_str(), argv.data());
        ::_exit(127);
    }
    Outcome r;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    for (;;) {
        const pid_t w = ::waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        if (std::chrono::steady_clock::now() > deadline) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            r.timedOut = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    r.status = r.timedOut ? -2 : WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurpFile(outPath);
    r.err = slurpFile(errPath);
    return r;
}

/// Runs PRISM_CLI_PATH (the prism tool) as runProgram does.
inline Outcome runPrism(const std::vector<std::string>& args, double seconds = 120, rlim_t fileSizeLimit = 0) {
    return runProgram(PRISM_CLI_PATH, args, seconds, fileSizeLimit);
}

/// What a folder holds: name -> bytes.
inline std::map<std::string, std::string> folderContents(const std::string& dir) {
    std::map<std::string, std::string> m;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        m[e.path().filename().string()] = e.is_regular_file() ? slurpFile(e.path().string()) : "<folder>";
    return m;
}

/// True if stderr holds a sanitizer or valgrind report.
inline bool hasSanitizerReport(const std::string& err) {
    return err.find("AddressSanitizer") != std::string::npos || err.find("LeakSanitizer") != std::string::npos ||
           err.find("runtime error:") != std::string::npos || err.find("UndefinedBehaviorSanitizer") != std::string::npos;
}

}  // namespace prism::test
