// prism help [COMMAND], prism help --man, prism completion bash: the overview, the man page and
// the shell completion, all generated from the commands' own --help texts, so a flag added to
// a command's help appears in all three.
#include <cstdio>
#include <ctime>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "cli/commands.h"
#include "prism/prism.h"

namespace prism::cli {

namespace {

const char* kHelpHelp = R"HELP(usage: prism help [COMMAND [SUBCOMMAND]]
       prism help --man

Prints the overview of the prism commands, or the full help of one command (the same text
'prism COMMAND --help' prints). With --man, prints the manual page (roff) made from all the
help texts; 'prism help --man | man -l -' reads it.

examples:
  prism help render
  prism help explain ray
  prism help --man > prism.1
)HELP";

const char* kCompletionHelp = R"HELP(usage: prism completion bash

Prints a bash completion script for prism: it completes the commands, each command's flags,
the values of flags that take one of a few words (--shade flat|gouraud|phong...) and file
names. Load it for this shell with
  source <(prism completion bash)
or install it for every shell (cmake --install does):
  prism completion bash > ~/.local/share/bash-completion/completions/prism

examples:
  source <(prism completion bash)
  prism completion bash > ~/.local/share/bash-completion/completions/prism
)HELP";

const char* kDescription =
    "prism draws 3D models and scenes on the CPU, with an OpenGL-style rasterization pipeline "
    "(clipping, z-buffer, flat, Gouraud and Phong shading with OpenGL's fixed-function Blinn-Phong "
    "lighting, multisampling, shadow maps) or with a ray caster (shadow rays, reflection, refraction). It reads "
    "Wavefront OBJ with MTL, PLY, STL and glTF 2.0 meshes and JSON scene files, and writes PNG, "
    "PPM and PFM (depth and distance) images.";

/// The flags a help text mentions: "--long-name" words and single-letter "-o" style ones.
std::vector<std::string> flagsOf(const std::string& help) {
    std::set<std::string> seen;
    std::vector<std::string> out;
    static const std::regex flag(R"((^|[\s(\[,|])(--[a-z][a-z0-9-]*|-[a-zA-Z])(?=[\s,=\]\)|]|$))");
    for (auto it = std::sregex_iterator(help.begin(), help.end(), flag); it != std::sregex_iterator(); ++it) {
        const std::string f = (*it)[2];
        if (seen.insert(f).second) out.push_back(f);
    }
    return out;
}

/// Flags whose value is one of a few words, as "--shade flat|gouraud|phong" says.
std::map<std::string, std::string> choicesOf(const std::string& help) {
    std::map<std::string, std::string> out;
    static const std::regex choice(R"((--[a-z][a-z0-9-]*)[ =]([a-z0-9]+(\|[a-z0-9]+)+))");
    for (auto it = std::sregex_iterator(help.begin(), help.end(), choice); it != std::sregex_iterator(); ++it) {
        std::string words = (*it)[2];
        for (char& c : words)
            if (c == '|') c = ' ';
        out.emplace((*it)[1], words);
    }
    return out;
}

// ---- the man page ------------------------------------------------------------------------------

/// Escapes text for roff: backslashes, hyphens (as \- so flags copy and paste), and a leading
/// '.' or '\'' that roff would take for a request.
std::string roff(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (c == '\\') out += "\\e";
        else if (c == '-') out += "\\-";
        else out += c;
    }
    if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out = "\\&" + out;
    return out;
}

std::size_t indentOf(const std::string& line) {
    const std::size_t i = line.find_first_not_of(' ');
    return i == std::string::npos ? line.size() : i;
}

/// One help text as man page body: "usage:" lines as a synopsis block, "heading:" lines as
/// bold headings, two-space indented "TERM   description" lines as tagged paragraphs (deeper
/// indented lines continue the description), the examples verbatim.
std::string helpToRoff(const std::string& help) {
    std::istringstream in(help);
    std::string line, out;
    enum class Mode { Text, Usage, Items, Verbatim } mode = Mode::Text;
    auto endBlock = [&] {
        if (mode == Mode::Usage || mode == Mode::Verbatim) out += ".fi\n";
        if (mode == Mode::Verbatim) out += ".RE\n";
        mode = Mode::Text;
    };
    bool examples = false;
    while (std::getline(in, line)) {
        if (line.find_first_not_of(' ') == std::string::npos) {
            endBlock();
            examples = false;
            out += ".PP\n";
            continue;
        }
        const std::size_t indent = indentOf(line);
        if (line.rfind("usage:", 0) == 0 || (mode == Mode::Usage && indent > 0)) {
            if (mode != Mode::Usage) {
                endBlock();
                out += ".nf\n";
                mode = Mode::Usage;
            }
            out += roff(line) + "\n";
            continue;
        }
        if (indent == 0 && line.back() == ':') {  // a heading: "options:", "camera:"
            endBlock();
            examples = line.rfind("example", 0) == 0;
            out += ".PP\n.B " + roff(line) + "\n";
            continue;
        }
        if (indent == 0 && line.rfind("example:", 0) == 0) {  // "example: prism ..." on one line
            endBlock();
            out += ".PP\n.B example:\n.RS\n.nf\n" + roff(line.substr(line.find_first_not_of(' ', 8))) + "\n";
            mode = Mode::Verbatim;
            continue;
        }
        if (examples || mode == Mode::Verbatim) {
            if (mode != Mode::Verbatim) {
                endBlock();
                out += ".RS\n.nf\n";
                mode = Mode::Verbatim;
            }
            out += roff(line.substr(std::min<std::size_t>(indent, 2))) + "\n";
            continue;
        }
        if (indent == 2 || (indent > 0 && mode != Mode::Items)) {
            // "  TERM    description": the term ends at the first run of two or more spaces.
            endBlock();
            mode = Mode::Items;
            const std::string body = line.substr(indent);
            const std::size_t gap = body.find("  ");
            const std::string term = gap == std::string::npos ? body : body.substr(0, gap);
            out += ".TP\n.B " + roff(term) + "\n";
            if (gap != std::string::npos) out += roff(body.substr(body.find_first_not_of(' ', gap))) + "\n";
            continue;
        }
        if (indent > 0) {  // continues the item above
            out += roff(line.substr(indent)) + "\n";
            continue;
        }
        endBlock();
        out += roff(line) + "\n";
    }
    endBlock();
    return out;
}

std::string manPage() {
    std::string out;
    out += ".\\\" prism(1), generated by 'prism help --man' from the commands' --help texts.\n";
    out += ".TH PRISM 1 \"\" \"prism " + std::string(version()) + "\" \"User Commands\"\n";
    out += ".SH NAME\nprism \\- a CPU software 3D renderer: OpenGL-style rasterizer and ray caster\n";
    out += ".SH SYNOPSIS\n.nf\n";
    for (const auto& c : commands()) out += ".B prism " + roff(c.name) + " " + roff(c.synopsis) + "\n";
    out += ".fi\n.SH DESCRIPTION\n" + roff(kDescription) + "\n";
    out += ".PP\nEvery command prints its own help with \\fB\\-\\-help\\fR. Errors are printed on standard error, "
           "naming the file, the place and the problem; the exit status is 0 on success, 1 when the input is "
           "bad or a file cannot be read or written, and 2 for a bad command line.\n";
    out += ".SH COMMANDS\n";
    for (const auto& c : commands()) {
        out += ".SS \"prism " + roff(c.name) + "\"\n";
        if (*c.summary) out += roff(std::string(c.summary)) + ".\n.PP\n";
        if (c.help) out += helpToRoff(c.help());
        for (const auto& s : subCommands())
            if (std::string(s.parent) == c.name && s.help != c.help) {
                out += ".SS \"prism " + roff(s.parent) + " " + roff(s.name) + "\"\n";
                out += helpToRoff(s.help());
            }
    }
    out += ".SH FILES\n.TP\n.B scenes/*.json\nScene files; the format is described in docs/SCENE-FORMAT.md.\n";
    out += ".SH EXAMPLES\n.nf\n"
           "prism render \\-o demo.png\n"
           "prism render /usr/share/assimp/models/PLY/Wuson.ply \\-\\-fit \\-\\-eye 0,1,4 \\-o wuson.png\n"
           "prism info model.obj\n"
           "prism diff expected.png actual.png \\-\\-min\\-psnr 40\n"
           ".fi\n";
    out += ".SH SEE ALSO\nThe library: include/prism/prism.h and docs/LIBRARY.md.\n";
    return out;
}

// ---- bash completion ---------------------------------------------------------------------------

std::string join(const std::vector<std::string>& words) {
    std::string s;
    for (const auto& w : words) s += (s.empty() ? "" : " ") + w;
    return s;
}

/// Flags that name an output or input file (complete file names after them).
bool takesFile(const std::string& flag) {
    return flag == "-o" || flag == "--output" || flag == "--out" || flag == "--depth-out" ||
           flag == "--distance-out" || flag == "--normal-out" || flag == "--uv-out" || flag == "--id-out" ||
           flag.find("texture") != std::string::npos;
}

std::string bashCompletion() {
    std::vector<std::string> names;
    for (const auto& c : commands()) names.push_back(c.name);
    std::string s;
    s += "# bash completion for prism, generated by 'prism completion bash' from the --help texts.\n";
    s += "# Load it with: source <(prism completion bash)\n";
    s += "_prism() {\n";
    s += "    local cur=\"${COMP_WORDS[COMP_CWORD]}\" prev=\"\"\n";
    s += "    (( COMP_CWORD > 0 )) && prev=\"${COMP_WORDS[COMP_CWORD-1]}\"\n";
    s += "    COMPREPLY=()\n";
    s += "    if (( COMP_CWORD == 1 )); then\n";
    s += "        COMPREPLY=( $(compgen -W \"" + join(names) + " --help --version\" -- \"$cur\") )\n";
    s += "        return 0\n";
    s += "    fi\n";
    s += "    local flags=\"\" words=\"\"\n";
    s += "    case \"${COMP_WORDS[1]}\" in\n";
    std::map<std::string, std::string> choices;
    std::set<std::string> fileFlags;
    auto collect = [&](const std::string& help) {
        for (const auto& [f, w] : choicesOf(help)) choices.emplace(f, w);
        for (const auto& f : flagsOf(help))
            if (takesFile(f)) fileFlags.insert(f);
    };
    for (const auto& c : commands()) {
        if (!c.help) continue;
        const std::string help = c.help();
        collect(help);
        s += "        " + std::string(c.name) + ")\n";
        std::vector<std::string> subs;
        for (const auto& sc : subCommands())
            if (std::string(sc.parent) == c.name) subs.push_back(sc.name);
        if (std::string(c.name) == "help") {
            s += "            words=\"" + join(names) + "\"\n";
            s += "            flags=\"" + join(flagsOf(help)) + "\"\n";
        } else if (std::string(c.name) == "completion") {
            s += "            words=\"bash\"\n";
        } else if (!subs.empty()) {
            s += "            case \"${COMP_WORDS[2]}\" in\n";
            for (const auto& sc : subCommands()) {
                if (std::string(sc.parent) != c.name) continue;
                const std::string sub = sc.help();
                collect(sub);
                s += "                " + std::string(sc.name) + ") flags=\"" + join(flagsOf(sub)) + "\" ;;\n";
            }
            s += "                *) flags=\"" + join(flagsOf(help)) + "\"\n";
            s += "                   (( COMP_CWORD == 2 )) && words=\"" + join(subs) + "\" ;;\n";
            s += "            esac\n";
        } else {
            s += "            flags=\"" + join(flagsOf(help)) + "\"\n";
        }
        s += "            ;;\n";
    }
    s += "    esac\n";
    s += "    case \"$prev\" in\n";
    for (const auto& [f, w] : choices)
        s += "        " + f + ") COMPREPLY=( $(compgen -W \"" + w + "\" -- \"$cur\") ); return 0 ;;\n";
    if (!fileFlags.empty()) {
        std::string alts;
        for (const auto& f : fileFlags) alts += (alts.empty() ? "" : "|") + f;
        s += "        " + alts + ") COMPREPLY=( $(compgen -f -- \"$cur\") ); return 0 ;;\n";
    }
    s += "    esac\n";
    s += "    if [[ \"$cur\" == -* ]]; then\n";
    s += "        COMPREPLY=( $(compgen -W \"$flags\" -- \"$cur\") )\n";
    s += "    elif [[ -n \"$words\" ]]; then\n";
    s += "        COMPREPLY=( $(compgen -W \"$words\" -- \"$cur\") )\n";
    s += "    else\n";
    s += "        COMPREPLY=( $(compgen -f -- \"$cur\") )\n";
    s += "    fi\n";
    s += "    return 0\n";
    s += "}\n";
    s += "complete -o filenames -o bashdefault -F _prism prism\n";
    return s;
}

}  // namespace

const char* helpHelp() { return kHelpHelp; }
const char* completionHelp() { return kCompletionHelp; }

std::string usageText() {
    std::string s =
        "prism: a CPU software 3D renderer (rasterizer and ray caster)\n"
        "\n"
        "usage: prism <command> [options]\n"
        "\n"
        "commands:\n";
    for (const auto& c : commands()) {
        std::string left = "  " + std::string(c.name) + " " + c.synopsis;
        if (left.size() < 40) left.resize(40, ' ');
        else left += "  ";
        s += left + c.summary + "\n";
    }
    s += "\n"
         "'prism <command> --help' describes each command, with examples. 'prism --version' prints the version.\n"
         "\n"
         "examples:\n"
         "  prism render -o demo.png\n"
         "  prism render model.obj --fit -o model.png\n"
         "  prism info model.obj\n";
    return s;
}

int runHelp(const std::vector<std::string>& args) {
    if (args.empty()) {
        std::fputs(usageText().c_str(), stdout);
        return 0;
    }
    if (args[0] == "--man") {
        if (args.size() > 1) throw UsageError("--man takes no more arguments");
        std::fputs(manPage().c_str(), stdout);
        return 0;
    }
    if (args[0] == "--help" || args[0] == "-h") {
        std::fputs(kHelpHelp, stdout);
        return 0;
    }
    for (const auto& c : commands()) {
        if (args[0] != c.name) continue;
        if (args.size() > 1) {
            for (const auto& sc : subCommands())
                if (std::string(sc.parent) == c.name && args[1] == sc.name && args.size() == 2) {
                    std::fputs(sc.help(), stdout);
                    return 0;
                }
            throw UsageError("'" + args[0] + "' has no sub-command '" + args[1] + "'");
        }
        if (!c.help) throw UsageError("'" + args[0] + "' has no help text");
        std::fputs(c.help(), stdout);
        return 0;
    }
    throw UsageError("unknown command '" + args[0] + "' (try 'prism help')");
}

int runCompletion(const std::vector<std::string>& args) {
    if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
        std::fputs(kCompletionHelp, stdout);
        return 0;
    }
    if (args.size() != 1 || args[0] != "bash")
        throw UsageError("expected 'bash' (the only shell supported; see 'prism completion --help')");
    std::fputs(bashCompletion().c_str(), stdout);
    return 0;
}

}  // namespace prism::cli
