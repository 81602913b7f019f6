#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "cli/commands.h"

namespace prism::cli {

const std::vector<Command>& commands() {
    static const std::vector<Command> list = {
        {"render", runRender, "[INPUT] [-o OUT.png] [options]", "render a mesh or scene file, or the built-in demo", renderHelp},
        {"info", runInfo, "FILE [--json]", "what a mesh or scene file holds: counts, bounds, materials, problems", infoHelp},
        {"explain", runExplain, "[point|ray|curve|line|clip|triangle|shade|texture|normals] ...", "show, with numbers, how the pipeline computes", explainHelp},
        {"diff", runDiff, "A.png B.png [options]", "compare two images (PSNR, max difference); exit 1 over a threshold", diffHelp},
        {"bench", runBench, "[INPUT] [--frames N] [options]", "time both renderers on a scene (make bench compares with llvmpipe and Embree)", benchHelp},
        {"help", runHelp, "[COMMAND] [--man]", "describe a command, or print the man page", helpHelp},
        {"completion", runCompletion, "bash", "print the bash completion script", completionHelp},
    };
    return list;
}

const std::vector<SubCommand>& subCommands() {
    static const std::vector<SubCommand> list = {
        {"explain", "point", explainHelp},
        {"explain", "ray", explainRayHelp},
        {"explain", "curve", explainCurveHelp},
        {"explain", "line", explainLineHelp},
        {"explain", "clip", explainClipHelp},
        {"explain", "triangle", explainTriangleHelp},
        {"explain", "shade", explainShadeHelp},
        {"explain", "texture", explainTextureHelp},
        {"explain", "normals", explainNormalsHelp},
        {"explain", "pixel", explainPixelHelp},
        {"explain", "shadow", explainShadowHelp},
    };
    return list;
}

double parseDouble(const std::string& text, const std::string& what) {
    const char* s = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (text.empty() || end != s + text.size() || errno == ERANGE || !std::isfinite(v))
        throw UsageError(what + ": '" + text + "' is not a finite number");
    return v;
}

float parseFloat(const std::string& text, const std::string& what) {
    const double v = parseDouble(text, what);
    if (std::abs(v) > 3.0e38) throw UsageError(what + ": '" + text + "' is too large");
    return float(v);
}

std::vector<double> parseDoubles(const std::string& text, std::size_t n, const std::string& what) {
    std::vector<double> out;
    std::string item;
    std::istringstream in(text);
    while (std::getline(in, item, ',')) out.push_back(parseDouble(item, what));
    if (!text.empty() && text.back() == ',') out.push_back(parseDouble("", what));
    if (out.size() != n)
        throw UsageError(what + ": expected " + std::to_string(n) + " comma-separated numbers, got '" + text + "'");
    return out;
}

std::vector<float> parseFloats(const std::string& text, std::size_t n, const std::string& what) {
    std::vector<float> out;
    for (double v : parseDoubles(text, n, what)) {
        if (std::abs(v) > 3.0e38) throw UsageError(what + ": a value is too large");
        out.push_back(float(v));
    }
    return out;
}

bool ArgReader::next() {
    if (inlineValue_) throw UsageError(flag_ + " does not take a value");
    if (pos_ >= args_.size()) return false;
    const std::string& a = args_[pos_++];
    isFlag_ = a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.'));
    inlineValue_.reset();
    flag_ = a;
    if (isFlag_ && a.rfind("--", 0) == 0) {
        const auto eq = a.find('=');
        if (eq != std::string::npos) {
            flag_ = a.substr(0, eq);
            inlineValue_ = a.substr(eq + 1);
        }
    }
    return true;
}

std::string ArgReader::value() {
    if (inlineValue_) {
        std::string v = *inlineValue_;
        inlineValue_.reset();
        return v;
    }
    if (pos_ >= args_.size()) throw UsageError(flag_ + " needs a value");
    return args_[pos_++];
}

float ArgReader::floatValue() { return parseFloat(value(), flag_); }
double ArgReader::doubleValue() { return parseDouble(value(), flag_); }
TVec3<double> ArgReader::vec3dValue() {
    const auto f = parseDoubles(value(), 3, flag_);
    return {f[0], f[1], f[2]};
}

int ArgReader::intValue(int lo, int hi) {
    const std::string v = value();
    char* end = nullptr;
    errno = 0;
    const long n = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || end != v.c_str() + v.size() || errno == ERANGE)
        throw UsageError(flag_ + ": '" + v + "' is not an integer");
    if (n < lo || n > hi)
        throw UsageError(flag_ + ": " + v + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return int(n);
}

Vec3 ArgReader::vec3Value() {
    const auto f = parseFloats(value(), 3, flag_);
    return {f[0], f[1], f[2]};
}

Vec4 ArgReader::vec4Value() {
    const auto f = parseFloats(value(), 4, flag_);
    return {f[0], f[1], f[2], f[3]};
}

std::vector<float> ArgReader::floatList(std::size_t n) { return parseFloats(value(), n, flag_); }

std::array<int, 2> parsePixel(const std::string& text) {
    const std::vector<double> p = parseDoubles(text, 2, "--at");
    for (double c : p)
        if (c != std::floor(c) || c < 0 || c > 1e6)
            throw UsageError("--at: expected two whole pixel coordinates X,Y >= 0, got '" + text + "'");
    return {int(p[0]), int(p[1])};
}

void refuseOutputFlag(const std::string& a, const std::string& command) {
    if (a == "-o" || a == "--output" || a == "--depth-out" || a == "--distance-out" || a == "--normal-out" ||
        a == "--uv-out" || a == "--id-out" || a == "--orbit" || a == "--frames" || a == "--overdraw-out" ||
        a == "--clip-out" || a == "--clipped-out" || a == "--wire-over")
        throw UsageError(a + ": " + command + " writes no files and renders one frame");
}

}  // namespace prism::cli
