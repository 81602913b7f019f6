// The sub-commands of the prism tool and the small argument parser they share.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "prism/math/vec.h"
#include "prism/scene/scene_file.h"
#include "prism/util/error.h"

namespace prism::cli {

/// A bad command line: printed with the command's name, exit status 2 (the library's
/// prism::UsageError, which it throws for requests refused before any work).
using UsageError = prism::UsageError;

/// One sub-command: what `prism --help`, `prism help --man` and the shell completion list.
/// `{"name", run}` alone is enough to add a command; the rest fills in the overview, man page
/// and completion.
struct Command {
    const char* name;
    std::function<int(const std::vector<std::string>&)> run;
    const char* synopsis = "";        ///< the arguments, for the command list ("[INPUT] [-o OUT.png]")
    const char* summary = "";         ///< one line
    const char* (*help)() = nullptr;  ///< the full `--help` text (usage, options, examples)
};
const std::vector<Command>& commands();
/// Sub-commands of a command (`explain ray`, `explain curve`), with their own --help.
struct SubCommand {
    const char* parent;
    const char* name;
    const char* (*help)();
};
const std::vector<SubCommand>& subCommands();

int runRender(const std::vector<std::string>& args);
int runExplain(const std::vector<std::string>& args);
int runDiff(const std::vector<std::string>& args);
int runBench(const std::vector<std::string>& args);
int runInfo(const std::vector<std::string>& args);
/// `prism help [COMMAND]`, `prism help --man` (the man page, roff), `prism completion bash`.
int runHelp(const std::vector<std::string>& args);
int runCompletion(const std::vector<std::string>& args);
/// `prism explain ray ...` and `prism explain curve ...` (args after the sub-command word).
int runExplainRay(const std::vector<std::string>& args);
int runExplainCurve(const std::vector<std::string>& args);
/// `prism explain texture ...` and `prism explain normals ...`.
int runExplainTexture(const std::vector<std::string>& args);
int runExplainNormals(const std::vector<std::string>& args);
/// `prism explain pixel ...`: everything that reached one pixel.
int runExplainPixel(const std::vector<std::string>& args);
/// `prism explain shadow ...`: the shadow-map test at one pixel.
int runExplainShadow(const std::vector<std::string>& args);
/// `prism explain line|clip|triangle|shade ...`.
int runExplainPipeline(const std::string& what, const std::vector<std::string>& args);

/// A scene and its settings as `prism render ARGS` would build them (render.cpp), for the
/// commands that take the render options (`explain pixel`).
struct PreparedScene {
    SceneFile file;
};
PreparedScene prepareRenderScene(const std::vector<std::string>& args);

/// The --help texts, printed as they are and turned into the man page and completion.
const char* renderHelp();
const char* explainHelp();
const char* explainRayHelp();
const char* explainCurveHelp();
const char* diffHelp();
const char* infoHelp();
const char* helpHelp();
const char* completionHelp();
const char* benchHelp();
const char* explainLineHelp();
const char* explainClipHelp();
const char* explainTriangleHelp();
const char* explainShadeHelp();
const char* explainTextureHelp();
const char* explainNormalsHelp();
const char* explainPixelHelp();
const char* explainShadowHelp();
/// The overview `prism --help` prints.
std::string usageText();

/// Walks `--flag value` / `--flag=value` arguments in order (order matters: --light-color
/// applies to the --light before it).
class ArgReader {
public:
    explicit ArgReader(const std::vector<std::string>& args) : args_(args) {}
    /// Advances to the next argument; false at the end.
    bool next();
    /// The current flag ("--eye") or positional argument.
    const std::string& current() const { return flag_; }
    bool isFlag() const { return isFlag_; }
    /// The value of the current flag (the next argument, or what follows '=').
    std::string value();
    float floatValue();
    double doubleValue();
    TVec3<double> vec3dValue();
    int intValue(int lo, int hi);
    Vec3 vec3Value();
    Vec4 vec4Value();
    std::vector<float> floatList(std::size_t n);

private:
    const std::vector<std::string>& args_;
    std::size_t pos_ = 0;
    std::string flag_;
    std::optional<std::string> inlineValue_;
    bool isFlag_ = false;
};

/// Parses "x,y,z" style lists of exactly n numbers; throws UsageError naming `what`.
std::vector<float> parseFloats(const std::string& text, std::size_t n, const std::string& what);
float parseFloat(const std::string& text, const std::string& what);
double parseDouble(const std::string& text, const std::string& what);
std::vector<double> parseDoubles(const std::string& text, std::size_t n, const std::string& what);
/// The pixel of `--at X,Y` (the explain commands): two whole numbers >= 0; UsageError otherwise.
std::array<int, 2> parsePixel(const std::string& text);
/// The explain commands render one frame and write nothing: a `prism render` flag that writes
/// files or renders several frames is a UsageError naming `command` ("explain pixel").
void refuseOutputFlag(const std::string& flag, const std::string& command);

}  // namespace prism::cli
