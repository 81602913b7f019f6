// prism explain line | clip | triangle | shade: the printed figures, against the library and
// hand-computed cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <set>

#include "prism/raster/pipeline.h"
#include "support/cli_run.h"

using namespace prism;
using prism::test::runCli;

namespace {
/// The (x, y) pixels of the step table printed by explain line.
std::set<std::pair<int, int>> steps(const std::string& out) {
    std::set<std::pair<int, int>> px;
    const std::regex row(R"(^\s+(\d+)\s+(-?\d+)\s+(-?\d+)\s+(-?\d+))");
    std::istringstream in(out);
    std::string line;
    bool table = false;
    while (std::getline(in, line)) {
        if (line.find("step     x     y") != std::string::npos) { table = true; continue; }
        std::smatch m;
        if (table && std::regex_search(line, m, row)) px.insert({std::stoi(m[2]), std::stoi(m[3])});
    }
    return px;
}
}  // namespace

TEST(ExplainLine, PrintsBresenhamsPixelsAndErrorTerm) {
    const auto r = runCli({"explain", "line", "--from", "0,0", "--to", "7,3"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("x is the major axis (n = 7 steps), dMinor = 3"), std::string::npos) << r.out;
    // By hand: y = 3x/7 rounded: 0 0 1 1 2 2 3 3.
    const std::set<std::pair<int, int>> expected = {{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}, {5, 2}, {6, 3}, {7, 3}};
    EXPECT_EQ(steps(r.out), expected);
    EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(\n +2 +2 +1 +-2 +-3   minor step\n)"))) << r.out;
    // A steep line in another octant: the same pixels as the library's walk, reversed too.
    const auto s = runCli({"explain", "line", "--from", "3,-2", "--to", "-1,9"});
    ASSERT_EQ(s.status, 0) << s.err;
    std::set<std::pair<int, int>> lib;
    raster::Bresenham(3, -2, -1, 9).forEach([&](int x, int y) { lib.insert({x, y}); });
    EXPECT_EQ(steps(s.out), lib);
    EXPECT_EQ(steps(runCli({"explain", "line", "--from", "-1,9", "--to", "3,-2"}).out), lib);
    EXPECT_EQ(runCli({"explain", "line", "--from", "0.5,0", "--to", "1,1"}).status, 2);
}

TEST(ExplainClip, CutsAtTheNearPlaneBeforeTheDivide) {
    const auto r = runCli({"explain", "clip", "--v0", "0,0,0.5,1", "--v1", "1,0,-3,-1", "--v2", "0,1,0.5,1"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("v1 = (1, 0, -3, -1)  outside: near"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("after the near plane (inside: z + w >= 0): 4 vertices  (changed)"), std::string::npos) << r.out;
    // The cut on edge v0 -> v1: d = z + w is 1.5 and -4, t = 1.5 / 5.5; x = t, z = 0.5 - 3.5 t, w = 1 - 2 t.
    EXPECT_NE(r.out.find("(0.272727, 0, -0.454545, 0.454545)  -> NDC (0.6, 0, -1)"), std::string::npos) << r.out;
    const auto gone = runCli({"explain", "clip", "--v0", "5,0,0,1", "--v1", "6,0,0,1", "--v2", "5,1,0,1"});
    EXPECT_NE(gone.out.find("nothing is left"), std::string::npos) << gone.out;
    EXPECT_EQ(runCli({"explain", "clip", "--v0", "0,0,0,1"}).status, 2);
}

TEST(ExplainTriangle, EdgeFunctionsAndTheTopLeftRule) {
    // (0,0), (4,0), (0,4): centres (x + 1/2, y + 1/2) are inside when x + y + 1 < 4; those with
    // x + y = 3 lie exactly on the hypotenuse, a right edge, so they are not drawn: 6 pixels.
    const auto r = runCli({"explain", "triangle", "--v0", "0,0", "--v1", "4,0", "--v2", "0,4", "--pixel", "1,2",
                           "--width", "8", "--height", "8"});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string grid = r.out.substr(r.out.find("top row first:"));
    EXPECT_EQ(std::count(grid.begin(), grid.end(), '#'), 6) << r.out;
    EXPECT_NE(r.out.find("E0 (v1 -> v2)"), std::string::npos);
    EXPECT_NE(r.out.find("not top/left"), std::string::npos);
    EXPECT_NE(r.out.find("outside: not drawn"), std::string::npos) << r.out;  // (1, 2): 1 + 2 = 3, on the edge
    const auto in = runCli({"explain", "triangle", "--v0", "0,0", "--v1", "4,0", "--v2", "0,4", "--pixel", "1,1"});
    EXPECT_NE(in.out.find("inside: the pixel is drawn"), std::string::npos) << in.out;
    const auto cw = runCli({"explain", "triangle", "--v0", "0,0", "--v1", "0,4", "--v2", "4,0"});
    EXPECT_NE(cw.out.find("clockwise: a back face"), std::string::npos) << cw.out;
}

TEST(ExplainShade, TermsAddUpToTheLibrarysColour) {
    const auto r = runCli({"explain", "shade", "--point", "0,0,0", "--normal", "0,0,2", "--eye", "0,0,5", "--light", "2,2,2,1",
                           "--atten", "1,0.1,0", "--mat-specular", "1,1,1", "--shininess", "20"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("(the same)"), std::string::npos) << r.out;
    // By hand: d = 2 sqrt 3, att = 1 / (1 + 0.2 sqrt 3); n.l = 1/sqrt 3; global ambient 0.2 * 0.2.
    const double d = 2 * std::sqrt(3.0), att = 1 / (1 + 0.1 * d), nl = 1 / std::sqrt(3.0);
    const double hz = (1 + nl) / std::sqrt(2 * nl * nl + (1 + nl) * (1 + nl));
    const double total = 0.04 + att * (0.8 * nl + std::pow(hz, 20));
    char expected[64];
    std::snprintf(expected, sizeof expected, "8-bit: (%ld, ", std::lround(total * 255));
    EXPECT_NE(r.out.find(expected), std::string::npos) << expected << "\n" << r.out;
    const auto away = runCli({"explain", "shade", "--point", "0,0,0", "--normal", "0,0,-1", "--light", "0,0,1,0"});
    EXPECT_NE(away.out.find("faces away"), std::string::npos) << away.out;
    EXPECT_EQ(runCli({"explain", "shade", "--point", "0,0,0"}).status, 2);
    EXPECT_EQ(runCli({"explain", "shade", "--point", "0,0,0", "--normal", "0,0,1", "--atten", "1,0,0"}).status, 2);
}
