// prism -- the command-line tool. The only place that parses command lines or prints.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "prism/prism.h"
#include "prism/util/temp_files.h"

int main(int argc, char** argv) {
    // An interrupted write leaves no ".NAME.tmp.XXXXXX" behind (docs/RELIABILITY.md).
    prism::removeTempFilesOnSignals();
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
        std::fputs(prism::cli::usageText().c_str(), args.empty() ? stderr : stdout);
        return args.empty() ? 2 : 0;
    }
    if (args[0] == "--version") {
        std::printf("prism %s\n", prism::version());
        return 0;
    }
    const std::string command = args[0];
    args.erase(args.begin());
    try {
        for (const auto& c : prism::cli::commands())
            if (command == c.name) return c.run(args);
        std::fprintf(stderr, "prism: unknown command '%s' (try 'prism --help')\n", command.c_str());
        return 2;
    } catch (const prism::cli::UsageError& e) {
        std::fprintf(stderr, "prism %s: %s\n", command.c_str(), e.what());
        return 2;
    } catch (const prism::Error& e) {
        std::fprintf(stderr, "prism %s: error: %s\n", command.c_str(), e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "prism %s: error: out of memory\n", command.c_str());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "prism %s: error: %s\n", command.c_str(), e.what());
        return 1;
    }
}
