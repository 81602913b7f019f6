// docs/ALGORITHMS.md cites a `prism explain` command in every section; this runs every one of
// them, so the document cannot go stale: each must exit 0 and print something, and where the
// document shows a command's output (a fenced block starting with `$ prism explain ...`) the
// output must be exactly what the command prints today.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "support/cli_run.h"

using prism::test::runCli;

namespace {

struct Quoted {
    std::string section;   ///< the "## N. ..." heading it is under
    std::string text;      ///< the command as written
    std::string expected;  ///< the output shown below it, if any
    bool showsOutput = false;
};

std::string readDoc() {
    std::ifstream in(std::string(PRISM_SOURCE_DIR) + "/docs/ALGORITHMS.md", std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string trimLeft(const std::string& s) {
    const auto b = s.find_first_not_of(' ');
    return b == std::string::npos ? "" : s.substr(b);
}

/// Every `prism explain ...` in the document: in fenced or indented code (with `\` line
/// continuations) and in inline code spans (which may wrap across lines).
std::vector<Quoted> quotedCommands(const std::string& doc) {
    std::vector<std::string> lines;
    {
        std::istringstream in(doc);
        std::string l;
        while (std::getline(in, l)) lines.push_back(l);
    }
    std::vector<Quoted> out;
    std::string section, prose;
    std::vector<std::pair<std::size_t, std::string>> proseSections;  // offset in prose -> section
    bool fence = false;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string& l = lines[i];
        if (l.rfind("## ", 0) == 0) {
            section = l.substr(3);
            proseSections.push_back({prose.size(), section});
        }
        if (l.rfind("```", 0) == 0) {
            fence = !fence;
            prose += "\n";
            continue;
        }
        const bool code = fence || l.rfind("    ", 0) == 0;
        std::string t = trimLeft(l);
        const bool dollar = t.rfind("$ ", 0) == 0;
        if (dollar) t = t.substr(2);
        if (code && t.rfind("prism explain", 0) == 0) {
            Quoted q{section, t, "", false};
            while (!q.text.empty() && q.text.back() == '\\' && i + 1 < lines.size()) q.text.back() = ' ', q.text += trimLeft(lines[++i]);
            if (fence && dollar) {
                q.showsOutput = true;
                while (i + 1 < lines.size() && lines[i + 1].rfind("```", 0) != 0) q.expected += lines[++i] + "\n";
            }
            out.push_back(q);
            prose += "\n";
            continue;
        }
        prose += (code ? std::string() : l) + "\n";
    }
    static const std::regex span("`([^`]*)`");
    for (auto it = std::sregex_iterator(prose.begin(), prose.end(), span); it != std::sregex_iterator(); ++it) {
        std::string t = (*it)[1];
        for (char& c : t)
            if (c == '\n') c = ' ';
        if (t.rfind("prism explain ", 0) != 0) continue;  // a command, not the bare name
        std::string sec;
        for (const auto& [at, name] : proseSections)
            if (at <= std::size_t(it->position())) sec = name;
        out.push_back({sec, t, "", false});
    }
    return out;
}

/// Splits a command as a shell would (quotes, `#` comments); no variables or globs.
std::vector<std::string> words(const std::string& text) {
    std::vector<std::string> w;
    std::string cur;
    bool inWord = false;
    char quote = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (quote) {
            if (c == quote) quote = 0;
            else cur += c;
        } else if (c == '"' || c == '\'') {
            quote = c;
            inWord = true;
        } else if (c == ' ' || c == '\t') {
            if (inWord) w.push_back(cur);
            cur.clear();
            inWord = false;
        } else if (c == '#' && !inWord) {
            break;
        } else {
            cur += c;
            inWord = true;
        }
    }
    if (inWord) w.push_back(cur);
    return w;
}

}  // namespace

TEST(AlgorithmsDoc, ParsesQuotedCommandsAsAShellWould) {
    EXPECT_EQ(words(R"(prism explain curve --bezier "0,0;1,2" --u 0.3   # a comment)"),
              (std::vector<std::string>{"prism", "explain", "curve", "--bezier", "0,0;1,2", "--u", "0.3"}));
    const auto q = quotedCommands("## 1. A\n\n    prism explain --point 1,2,3 \\\n        --fovy 45\n\ntext `prism explain\nline "
                                  "--from 0,0` and `prism explain` and `prism render`\n```\n$ prism explain x\nout 1\n```\n");
    ASSERT_EQ(q.size(), 3u);  // not the bare `prism render`
    EXPECT_EQ(words(q[0].text).back(), "45");
    EXPECT_TRUE(q[1].showsOutput);
    EXPECT_EQ(q[1].expected, "out 1\n");
    EXPECT_EQ(q[2].text, "prism explain line --from 0,0");
    EXPECT_EQ(q[2].section, "1. A");
}

TEST(AlgorithmsDoc, EverySectionCitesAnExplainCommand) {
    const std::string doc = readDoc();
    ASSERT_FALSE(doc.empty()) << "docs/ALGORITHMS.md not found";
    const auto quoted = quotedCommands(doc);
    std::vector<std::string> sections;
    static const std::regex heading(R"(\n## ([^\n]+))");
    for (auto it = std::sregex_iterator(doc.begin(), doc.end(), heading); it != std::sregex_iterator(); ++it)
        sections.push_back((*it)[1]);
    EXPECT_GE(sections.size(), 11u);
    for (const auto& s : sections) {
        int n = 0;
        for (const auto& q : quoted) n += q.section == s;
        EXPECT_GT(n, 0) << "section '" << s << "' quotes no prism explain command";
    }
}

TEST(AlgorithmsDoc, EveryQuotedExplainCommandRuns) {
    const auto quoted = quotedCommands(readDoc());
    EXPECT_GE(quoted.size(), 15u);
    for (const auto& q : quoted) {
        std::vector<std::string> args = words(q.text);
        ASSERT_GE(args.size(), 2u) << q.text;
        args.erase(args.begin());  // "prism"
        // The doc's commands run from the checkout; the test runs from the build folder.
        for (auto& a : args)
            if (a.rfind("scenes/", 0) == 0) a = std::string(PRISM_SOURCE_DIR) + "/" + a;
        const auto r = runCli(args);
        EXPECT_EQ(r.status, 0) << "[" << q.section << "] " << q.text << "\n" << r.err;
        EXPECT_FALSE(r.out.empty()) << q.text;
        if (q.showsOutput) {
            EXPECT_EQ(r.out, q.expected) << "[" << q.section << "] the output shown for: " << q.text;
        }
    }
}
