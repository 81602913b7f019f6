// prism -- the command-line tool. The only place that parses command lines or prints.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "prism/util/error.h"

namespace {
void printUsage() {
    std::puts(
        "prism: a CPU software renderer (rasterizer and ray caster)\n"
        "\n"
        "usage: prism <command> [options]\n"
        "\n"
        "commands:\n"
        "  render [INPUT] [-o OUT.png]   render a mesh or scene file, or the built-in demo\n"
        "  explain ...                   show, with numbers, how the pipeline computes\n"
        "  bench [INPUT]                 time both renderers on a scene (make bench compares with llvmpipe, Embree)\n"
        "  diff A.png B.png              compare two images (PSNR, max difference); exit 1 if over a threshold\n"
        "\n"
        "'prism <command> --help' describes each command, with examples.");
}
}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
        printUsage();
        return args.empty() ? 2 : 0;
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
