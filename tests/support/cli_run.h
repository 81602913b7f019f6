// Runs the prism command-line tool from a test and captures what it prints.
#pragma once

#include <string>
#include <vector>

namespace prism::test {

struct CliResult {
    int status = -1;     ///< exit status
    std::string out;     ///< standard output
    std::string err;     ///< standard error
};

/// Runs PRISM_CLI_PATH with `args` (no shell involved) and waits for it.
CliResult runCli(const std::vector<std::string>& args);

/// A fresh empty folder under the build tree for one test's files.
std::string scratchDir(const std::string& name);

}  // namespace prism::test
