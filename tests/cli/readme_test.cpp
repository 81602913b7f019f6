// The README's "A quick tour" is what a newcomer types first: render a model from
// assimp-testmodels, a glTF file, a scene file of their own, AOVs, explain, diff. This runs that
// block as written (each `build/prism ...` command, `\` continuations joined, `cat > FILE <<'EOF'`
// writing FILE), in a scratch folder where `scenes/` is the repository's, and checks that every
// command exits 0 and writes the files it names with -o / --*-out. So the README cannot go stale.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli_run.h"

using prism::test::runCli;
using prism::test::scratchDir;

namespace {

std::vector<std::string> tourLines() {
    std::ifstream in(std::string(PRISM_SOURCE_DIR) + "/README.md", std::ios::binary);
    std::vector<std::string> lines;
    std::string l;
    bool inTour = false, inCode = false;
    while (std::getline(in, l)) {
        if (l.rfind("## ", 0) == 0) inTour = l == "## A quick tour";
        if (!inTour) continue;
        if (l.rfind("```", 0) == 0) {
            if (inCode) break;
            inCode = true;
            continue;
        }
        if (inCode) lines.push_back(l);
    }
    return lines;
}

/// Splits a command line as the shell would for the quoting the README uses ('...', "...").
std::vector<std::string> shellWords(const std::string& s) {
    std::vector<std::string> words;
    std::string w;
    bool any = false;
    char quote = 0;
    for (char c : s) {
        if (quote) {
            if (c == quote) quote = 0;
            else w += c;
        } else if (c == '\'' || c == '"') {
            quote = c;
            any = true;
        } else if (c == ' ' || c == '\t') {
            if (any || !w.empty()) words.push_back(w);
            w.clear();
            any = false;
        } else {
            w += c;
        }
    }
    EXPECT_EQ(quote, 0) << "unbalanced quote in: " << s;
    if (any || !w.empty()) words.push_back(w);
    return words;
}

struct Command {
    std::vector<std::string> args;  ///< after `build/prism`
    std::string text;
};

/// The tour's prism commands; heredocs become files in `dir`.
std::vector<Command> tourCommands(const std::filesystem::path& dir, int& heredocs) {
    const auto lines = tourLines();
    std::vector<Command> out;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        std::string l = lines[i];
        if (l.empty() || l[0] == '#') continue;
        if (l.rfind("cat > ", 0) == 0) {
            const auto words = shellWords(l);
            EXPECT_EQ(words.size(), 4u) << l;
            EXPECT_EQ(words.at(3), "<<EOF") << "a quoted heredoc is expected: " << l;
            std::ofstream f(dir / words.at(2), std::ios::binary);
            while (++i < lines.size() && lines[i] != "EOF") f << lines[i] << "\n";
            ++heredocs;
            continue;
        }
        while (!l.empty() && l.back() == '\\' && i + 1 < lines.size()) l.pop_back(), l += lines[++i];
        auto words = shellWords(l);
        EXPECT_EQ(words.at(0), "build/prism") << "a tour line that is not a prism command: " << l;
        words.erase(words.begin());
        out.push_back({words, l});
    }
    return out;
}

bool isOutputFlag(const std::string& f) {
    return f == "-o" || f == "--output" || (f.rfind("--", 0) == 0 && f.size() > 6 && f.substr(f.size() - 4) == "-out");
}

}  // namespace

TEST(Readme, QuickTourRunsAsWritten) {
    const std::filesystem::path dir = scratchDir("readme-tour");
    std::filesystem::create_directory_symlink(std::filesystem::path(PRISM_SOURCE_DIR) / "scenes", dir / "scenes");
    const auto cwd = std::filesystem::current_path();
    std::filesystem::current_path(dir);

    int heredocs = 0;
    const auto commands = tourCommands(dir, heredocs);
    EXPECT_GE(heredocs, 1) << "the tour writes a scene file of the reader's own";
    ASSERT_GE(commands.size(), 8u);

    // `prism diff expected.png actual.png` compares the reader's own two images: give it two
    // renders of the same scene, which must pass the gate.
    for (const char* name : {"expected.png", "actual.png"})
        ASSERT_EQ(runCli({"render", "--width", "64", "--height", "48", "-q", "-o", name}).status, 0);

    int renders = 0, explains = 0, diffs = 0;
    bool assimpModel = false, gltf = false, ownScene = false;
    for (const Command& c : commands) {
        SCOPED_TRACE(c.text);
        std::vector<std::string> outputs;
        for (std::size_t k = 0; k + 1 < c.args.size(); ++k)
            if (isOutputFlag(c.args[k])) outputs.push_back(c.args[k + 1]);
        for (const auto& o : outputs) std::filesystem::remove(o);
        const auto r = runCli(c.args);
        EXPECT_EQ(r.status, 0) << r.err;
        for (const auto& o : outputs) {
            EXPECT_TRUE(std::filesystem::exists(o)) << o;
            if (std::filesystem::exists(o)) {
                EXPECT_GT(std::filesystem::file_size(o), 0u) << o;
            }
        }
        const std::string& sub = c.args.at(0);
        if (sub == "render") {
            ++renders;
            for (const auto& a : c.args) {
                if (a.rfind("/usr/share/assimp/models/", 0) == 0) assimpModel = true;
                if (a.size() > 4 && (a.substr(a.size() - 4) == ".glb" || a.substr(a.size() - 5) == ".gltf")) gltf = true;
                if (a == "my.json") ownScene = true;
            }
        }
        if (sub == "explain") {
            ++explains;
            EXPECT_FALSE(r.out.empty());
        }
        if (sub == "diff") ++diffs;
    }
    std::filesystem::current_path(cwd);
    EXPECT_TRUE(assimpModel) << "the tour renders a model from assimp-testmodels";
    EXPECT_TRUE(gltf) << "the tour renders a glTF file";
    EXPECT_TRUE(ownScene) << "the tour renders the scene file it writes";
    EXPECT_GE(explains, 3);
    EXPECT_EQ(diffs, 1);
    EXPECT_GE(renders, 5);
}
