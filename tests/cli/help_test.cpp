// --help on every sub-command, the man page made from the help texts and the bash completion:
// each lists every command and every flag the code accepts.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "support/cli_run.h"

using prism::test::CliResult;
using prism::test::runCli;

namespace {

const std::vector<std::string> kCommands = {"render", "info", "explain", "diff", "help", "completion"};

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The flags a CLI source file tests for: `f == "--flag"` (the hand-written ArgReader loops).
std::set<std::string> flagsInSource(const std::string& file) {
    const std::string src = readFile(std::string(PRISM_SOURCE_DIR) + "/src/cli/" + file);
    std::set<std::string> flags;
    static const std::regex re(R"re(f == "(-[-a-zA-Z0-9]+)")re");
    for (auto it = std::sregex_iterator(src.begin(), src.end(), re); it != std::sregex_iterator(); ++it)
        flags.insert((*it)[1]);
    flags.erase("--help");  // every command takes these; its help need not say so
    flags.erase("-h");
    return flags;
}

std::string roffFlag(const std::string& flag) {
    std::string out;
    for (char c : flag) out += c == '-' ? std::string("\\-") : std::string(1, c);
    return out;
}

/// Runs a bash script and returns its standard output.
std::string bash(const std::string& script, const std::string& dir) {
    const std::string file = dir + "/script.sh";
    std::ofstream(file) << script;
    std::string out;
    FILE* p = ::popen(("bash --norc --noprofile " + file + " 2>&1").c_str(), "r");
    if (!p) return "popen failed";
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    ::pclose(p);
    return out;
}

}  // namespace

TEST(Help, EveryCommandHasHelpWithExamples) {
    for (const auto& c : kCommands) {
        const CliResult r = runCli({c, "--help"});
        EXPECT_EQ(r.status, 0) << c << ": " << r.err;
        EXPECT_EQ(r.out.rfind("usage: prism " + c, 0), 0u) << c << ":\n" << r.out;
        EXPECT_NE(r.out.find("example"), std::string::npos) << c;
        EXPECT_EQ(runCli({"help", c}).out, r.out) << "prism help " << c;
    }
    for (const std::string sub : {"ray", "curve", "line", "clip", "triangle", "shade", "texture", "normals"}) {
        const CliResult r = runCli({"explain", sub, "--help"});
        EXPECT_EQ(r.status, 0) << sub;
        EXPECT_EQ(r.out.rfind("usage: prism explain " + sub, 0), 0u) << r.out;
        EXPECT_NE(r.out.find("example"), std::string::npos) << sub;
        EXPECT_EQ(runCli({"help", "explain", sub}).out, r.out);
    }
    // The overview lists every command.
    const CliResult top = runCli({"--help"});
    EXPECT_EQ(top.status, 0);
    for (const auto& c : kCommands) EXPECT_NE(top.out.find("\n  " + c + " "), std::string::npos) << c;
    EXPECT_EQ(runCli({}).status, 2);  // no command: the overview on stderr, status 2
    EXPECT_EQ(runCli({"help"}).out, top.out);
    EXPECT_EQ(runCli({"help", "nope"}).status, 2);
    EXPECT_EQ(runCli({"help", "render", "nope"}).status, 2);
    EXPECT_EQ(runCli({"frobnicate"}).status, 2);
    EXPECT_EQ(runCli({"--version"}).out.rfind("prism ", 0), 0u);
}

TEST(Help, EveryAcceptedFlagIsDocumented) {
    // The flags the parsers accept, read from their source, against what --help says.
    const std::vector<std::pair<std::string, std::vector<std::string>>> sources = {
        {"render.cpp", {"render"}}, {"info.cpp", {"info"}}, {"diff.cpp", {"diff"}}, {"explain.cpp", {"explain"}},
        {"explain_ray.cpp", {"explain", "ray"}}, {"explain_curve.cpp", {"explain", "curve"}},
        {"explain_texture.cpp", {"explain", "texture"}}, {"explain_normals.cpp", {"explain", "normals"}}};
    for (const auto& [file, command] : sources) {
        const std::set<std::string> flags = flagsInSource(file);
        EXPECT_GT(flags.size(), 1u) << file;
        std::vector<std::string> args = command;
        args.push_back("--help");
        const std::string help = runCli(args).out;
        for (const auto& f : flags) EXPECT_NE(help.find(f), std::string::npos) << file << ": " << f << " is not in --help";
    }
}

TEST(Help, ManPageListsEveryCommandAndRenderFlag) {
    const CliResult r = runCli({"help", "--man"});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string& man = r.out;
    EXPECT_EQ(man.find(".TH PRISM 1"), man.find(".TH")) << "a man page header";
    EXPECT_NE(man.find(".SH NAME\nprism \\- "), std::string::npos);
    for (const auto& c : kCommands) EXPECT_NE(man.find(".SS \"prism " + c + "\""), std::string::npos) << c;
    EXPECT_NE(man.find(".SS \"prism explain ray\""), std::string::npos);
    EXPECT_NE(man.find(".SS \"prism explain curve\""), std::string::npos);
    EXPECT_NE(man.find(".SS \"prism explain texture\""), std::string::npos);
    EXPECT_NE(man.find(".SS \"prism explain normals\""), std::string::npos);
    const std::set<std::string> renderFlags = flagsInSource("render.cpp");
    EXPECT_GT(renderFlags.size(), 30u);
    for (const auto& f : renderFlags) EXPECT_NE(man.find(roffFlag(f)), std::string::npos) << f;
    // Every option of the issue's list is a tagged paragraph of its own or shares one.
    EXPECT_NE(man.find(".TP\n.B \\-\\-width W \\-\\-height H\nimage size in pixels"), std::string::npos);
    // No line starts with a stray '.' or '\'' that roff would read as a request.
    std::istringstream lines(man);
    std::string line;
    static const std::regex request(R"(^\.(\\"|TH|SH|SS|TP|B|PP|RS|RE|nf|fi)( |$).*)");
    while (std::getline(lines, line))
        if (!line.empty() && (line[0] == '.' || line[0] == '\'')) {
            EXPECT_TRUE(std::regex_match(line, request)) << "stray request: " << line;
        }
    // groff, if present, formats it without warnings.
    if (std::system("command -v groff >/dev/null 2>&1") == 0) {
        const std::string dir = prism::test::scratchDir("help-man");
        std::ofstream(dir + "/prism.1") << man;
        const std::string out = bash("groff -man -Tutf8 -ww -z " + dir + "/prism.1\n", dir);
        EXPECT_EQ(out, "") << out;
    }
}

TEST(Help, BashCompletionOffersCommandsFlagsAndValues) {
    const CliResult r = runCli({"completion", "bash"});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string dir = prism::test::scratchDir("help-completion");
    std::ofstream(dir + "/prism.bash") << r.out;
    if (std::system("command -v bash >/dev/null 2>&1") != 0) GTEST_SKIP() << "no bash";
    // Completes the command line `words`, the last word being the one under the cursor.
    auto complete = [&](const std::vector<std::string>& words) {
        std::string script = "source " + dir + "/prism.bash\nCOMP_WORDS=(";
        for (const auto& w : words) script += "'" + w + "' ";
        script += ")\nCOMP_CWORD=" + std::to_string(words.size() - 1) + "\n_prism\nprintf '%s\\n' \"${COMPREPLY[@]}\"\n";
        std::set<std::string> out;
        std::istringstream in(bash(script, dir));
        std::string w;
        while (std::getline(in, w)) out.insert(w);
        return out;
    };
    using Set = std::set<std::string>;
    EXPECT_EQ(complete({"prism", "ren"}), Set{"render"});
    EXPECT_EQ(complete({"prism", "i"}), Set{"info"});
    const Set all = complete({"prism", ""});
    for (const auto& c : kCommands) EXPECT_TRUE(all.count(c)) << c;
    EXPECT_EQ(complete({"prism", "render", "--sha"}), (Set{"--shade", "--shadows", "--shadow-filter", "--shadow-resolution",
                                                          "--shadow-bias", "--shadow-slope-bias"}));
    EXPECT_EQ(complete({"prism", "render", "--shadow-filter", ""}), (Set{"none", "pcf"}));
    EXPECT_EQ(complete({"prism", "render", "--light-"}), (Set{"--light-color", "--light-specular", "--light-ambient"}));
    EXPECT_EQ(complete({"prism", "render", "--shade", ""}), (Set{"flat", "gouraud", "phong"}));
    EXPECT_EQ(complete({"prism", "render", "--cull", "f"}), Set{"front"});
    EXPECT_EQ(complete({"prism", "render", "--renderer", "r"}), (Set{"raster", "raycast"}));
    const Set renderFlags = complete({"prism", "render", "-"});
    for (const auto& f : flagsInSource("render.cpp")) EXPECT_TRUE(renderFlags.count(f)) << f;
    EXPECT_EQ(complete({"prism", "explain", "r"}), Set{"ray"});
    EXPECT_EQ(complete({"prism", "explain", "ray", "--or"}), Set{"--origin"});
    EXPECT_EQ(complete({"prism", "explain", "curve", "--b"}), (Set{"--bezier", "--bspline"}));
    EXPECT_EQ(complete({"prism", "info", "--j"}), Set{"--json"});
    EXPECT_EQ(complete({"prism", "diff", "--min"}), Set{"--min-psnr"});
    EXPECT_EQ(complete({"prism", "help", "exp"}), Set{"explain"});
    EXPECT_EQ(complete({"prism", "completion", ""}), Set{"bash"});
    // File names after -o and for the input.
    std::ofstream(dir + "/model-a.obj") << "";
    EXPECT_EQ(complete({"prism", "render", dir + "/model-"}), Set{dir + "/model-a.obj"});
    EXPECT_EQ(complete({"prism", "render", "-o", dir + "/model-"}), Set{dir + "/model-a.obj"});
    EXPECT_EQ(runCli({"completion", "zsh"}).status, 2);
}

TEST(Help, EveryExampleRuns) {
    // Every example line of every help text (and the overview) is run by bash, in a folder
    // holding the files the examples name, with `prism` the tool under test and HOME that folder.
    const std::string dir = prism::test::scratchDir("help-examples");
    std::filesystem::create_directories(dir + "/home/.local/share/bash-completion/completions");
    const std::string tetra = std::string(PRISM_SOURCE_DIR) + "/tests/api/data/tetra.obj";
    std::filesystem::copy_file(tetra, dir + "/model.obj");
    std::ofstream(dir + "/scene.json") << R"({"objects": [{"type": "sphere", "radius": 1}]})";
    std::ofstream(dir + "/bunny.ply") << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                         "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                         "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    ASSERT_EQ(runCli({"render", "--width", "32", "--height", "24", "-o", dir + "/expected.png", "--quiet"}).status, 0);
    for (const char* copy : {"actual.png", "golden.png", "new.png"})
        std::filesystem::copy_file(dir + "/expected.png", dir + "/" + copy);

    std::vector<std::string> texts = {runCli({"--help"}).out};
    for (const auto& c : kCommands) texts.push_back(runCli({c, "--help"}).out);
    for (const std::string sub : {"ray", "curve", "line", "clip", "triangle", "shade", "texture", "normals"})
        texts.push_back(runCli({"explain", sub, "--help"}).out);
    std::vector<std::string> examples;
    for (const auto& text : texts) {
        std::istringstream in(text);
        std::string line;
        bool inExamples = false;
        while (std::getline(in, line)) {
            if (line.rfind("example", 0) == 0) {
                inExamples = true;
                const std::size_t colon = line.find(':');
                if (colon + 1 < line.size()) line = line.substr(colon + 1);  // "example: prism ..."
                else continue;
            }
            if (!inExamples) continue;
            const std::size_t start = line.find_first_not_of(' ');
            if (start == std::string::npos) {
                inExamples = false;
                continue;
            }
            if (!examples.empty() && examples.back().back() == '\\') examples.back() += "\n" + line;
            else if (line.compare(start, 6, "prism ") == 0 || line.compare(start, 7, "source ") == 0)
                examples.push_back(line.substr(start));
        }
    }
    EXPECT_GT(examples.size(), 15u);
    std::string script = "cd " + dir + "\nexport HOME=" + dir + "/home\nprism() { '" PRISM_CLI_PATH "' \"$@\"; }\n";
    for (std::size_t k = 0; k < examples.size(); ++k)
        script += "( " + examples[k] + "\n) >/dev/null 2>err" + std::to_string(k) + " || echo \"FAILED " +
                  std::to_string(k) + ": $(cat err" + std::to_string(k) + ")\"\n";
    const std::string out = bash(script, dir);
    EXPECT_EQ(out, "") << out;
    for (std::size_t k = 0; k < examples.size(); ++k)
        if (out.find("FAILED " + std::to_string(k) + ":") != std::string::npos) ADD_FAILURE() << examples[k];
    // They did what they say.
    for (const char* made : {"demo.png", "bunny.png", "model.png", "where.png", "prism.1",
                             "home/.local/share/bash-completion/completions/prism"})
        EXPECT_TRUE(std::filesystem::exists(dir + "/" + made)) << made;
    if (std::filesystem::exists("/usr/share/assimp/models/PLY/Wuson.ply")) {
        EXPECT_TRUE(std::filesystem::exists(dir + "/wuson.png"));
    }
}
