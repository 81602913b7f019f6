// Small things a learner tripped on in `prism explain`, each checked the way it was found:
// the reason text follows the case, the printed rule is the one that runs, the help's example
// gives what its comment says, nothing is printed that is not used, no -0 and no float noise.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "prism/raster/pipeline.h"
#include "support/cli_run.h"

using namespace prism;
using prism::test::runCli;

namespace {

/// The step table of explain line: per row (step, x, y, e, d).
std::vector<std::array<long long, 5>> lineRows(const std::string& out) {
    std::vector<std::array<long long, 5>> rows;
    const std::regex row(R"(^\s+(\d+)\s+(-?\d+)\s+(-?\d+)\s+(-?\d+)\s+(-?\d+))");
    std::istringstream in(out);
    std::string line;
    bool table = false;
    while (std::getline(in, line)) {
        if (line.find("step     x     y") != std::string::npos) { table = true; continue; }
        std::smatch m;
        if (table && std::regex_search(line, m, row))
            rows.push_back({std::stoll(m[1]), std::stoll(m[2]), std::stoll(m[3]), std::stoll(m[4]), std::stoll(m[5])});
    }
    return rows;
}

}  // namespace

TEST(ExplainFixes, SphereReasonFollowsTheCase) {
    // Outside the sphere (c = 24 > 0), t0 = 4 below tmin: not "the origin is inside".
    const auto r = runCli({"explain", "ray", "--origin", "0,0,5", "--dir", "0,0,-1", "--sphere", "0,0,0,1", "--tmin", "5.5"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.find("inside"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("outside the sphere (c > 0) but t0 = 4 is below tMin = 5.5"), std::string::npos) << r.out;
    const auto in = runCli({"explain", "ray", "--origin", "0,0,0.5", "--dir", "0,0,-1", "--sphere", "0,0,0,1"});
    EXPECT_NE(in.out.find("inside the sphere (c < 0)"), std::string::npos) << in.out;
    // The centre is C, the constant coefficient c.
    EXPECT_NE(r.out.find("centre C = (0, 0, 0)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("c = |o - C|^2 - r^2 = 24"), std::string::npos) << r.out;
}

TEST(ExplainFixes, ParallelRayHasNoBarycentrics) {
    const auto r = runCli({"explain", "ray", "--origin", "0,0,5", "--dir", "1,0,0", "--triangle", "0,0,0,1,0,0,0,1,0"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.find("u = T.P/det = 0"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("undefined"), std::string::npos) << r.out;
    const auto j = runCli({"explain", "ray", "--origin", "0,0,5", "--dir", "1,0,0", "--triangle", "0,0,0,1,0,0,0,1,0", "--json"});
    const nlohmann::json J = nlohmann::json::parse(j.out);
    EXPECT_TRUE(J["u"].is_null());
    EXPECT_TRUE(J["v"].is_null());
}

TEST(ExplainFixes, NoMinusZeroNorFloatNoise) {
    const auto t = runCli({"explain", "ray", "--origin", "0,0,5", "--dir", "0,0,-1", "--triangle", "0,0,0,1,0,5,0,1,5"});
    ASSERT_EQ(t.status, 0) << t.err;
    EXPECT_FALSE(std::regex_search(t.out, std::regex(R"(-0[,)\s])"))) << t.out;  // (1, -0, 0) before
    const auto s = runCli({"explain", "ray", "--origin", "0.3,0.3,5", "--dir", "0,0,-1", "--sphere", "0,0,0,1"});
    EXPECT_EQ(s.out.find("0.9055385"), std::string::npos) << s.out;  // float digits past the 6th
    EXPECT_NE(s.out.find("(0.3, 0.3, 0.905538)"), std::string::npos) << s.out;
}

TEST(ExplainFixes, LinePrintsTheRuleThatRunsAndTheCourseVariable) {
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{{"0,0", "7,3"}, {"0,3", "7,0"},
                                                                                   {"0,0", "4,2"}, {"0,2", "4,0"},
                                                                                   {"3,-2", "-1,9"}}) {
        SCOPED_TRACE(from + " -> " + to);
        const auto r = runCli({"explain", "line", "--from", from, "--to", to});
        ASSERT_EQ(r.status, 0) << r.err;
        int x0, y0, x1, y1;
        std::sscanf(from.c_str(), "%d,%d", &x0, &y0);
        std::sscanf(to.c_str(), "%d,%d", &x1, &y1);
        const raster::Bresenham b(x0, y0, x1, y1);
        const long long n = b.steps(), dm = b.minorExtent();
        const bool tie = b.stepsOnTie();
        EXPECT_NE(r.out.find(std::string("if e ") + (tie ? ">=" : ">") + " n"), std::string::npos) << r.out;
        const auto rows = lineRows(r.out);
        ASSERT_EQ(rows.size(), std::size_t(n + 1));
        EXPECT_EQ(rows[0][4], 2 * dm - n);  // the course's d = 2 dy - dx
        for (std::size_t i = 1; i < rows.size(); ++i) {
            const bool stepped = (b.xMajor() ? rows[i][2] != rows[i - 1][2] : rows[i][1] != rows[i - 1][1]);
            // The previous row's d decides this step (d > 0, or >= 0 where the rule steps on ties).
            EXPECT_EQ(stepped, tie ? rows[i - 1][4] >= 0 : rows[i - 1][4] > 0) << "row " << i;
            EXPECT_EQ(rows[i][4], rows[i - 1][4] + (stepped ? 2 * dm - 2 * n : 2 * dm)) << "row " << i;
        }
    }
}

TEST(ExplainFixes, NormalsHelpExampleGivesWhatItSays) {
    const auto help = runCli({"explain", "normals", "--help"});
    std::smatch m;
    ASSERT_TRUE(std::regex_search(help.out, m,
                                  std::regex(R"(prism (explain normals [^#\n]*?)\s+# \((-?1), (-?1), (-?1)\) / sqrt\(3\))")))
        << help.out;
    std::vector<std::string> args;
    std::istringstream words(m[1].str());
    for (std::string w; words >> w;) args.push_back(w);
    args.push_back("--json");
    const auto r = runCli(args);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(j["normal"][std::size_t(k)].get<double>(), std::stod(m[std::size_t(2 + k)].str()) / std::sqrt(3.0), 1e-6);
}

TEST(ExplainFixes, ShadeSaysTheSpecularPowerIsUnusedBehindTheLight) {
    const auto r = runCli({"explain", "shade", "--point", "0,0,0", "--normal", "0,0,1", "--light", "-1,0,-1,0",
                           "--mat-specular", "1,1,1", "--shininess", "20"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.find("(n.h)^s = 0"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("not used (the light is behind the surface)"), std::string::npos) << r.out;
}

TEST(ExplainFixes, PointPrintsEachFactorOfM) {
    const std::string model = "translate(1,2,3) rotateY(90) scale(2)";
    const auto r = runCli({"explain", "--point", "1,0,0", "--model", model});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("M = A * B * C"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("A = translate(1,2,3)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("B = rotateY(90)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("C = scale(2)"), std::string::npos) << r.out;
    const auto j = runCli({"explain", "--point", "1,0,0", "--model", model, "--json"});
    const nlohmann::json J = nlohmann::json::parse(j.out);
    ASSERT_EQ(J["model_factors"].size(), 3u);
    // The product of the printed factors, left to right, is the printed M.
    auto mat = [](const nlohmann::json& m) {
        std::array<std::array<double, 4>, 4> a{};
        for (int i = 0; i < 4; ++i)
            for (int k = 0; k < 4; ++k) a[std::size_t(i)][std::size_t(k)] = m[std::size_t(i)][std::size_t(k)].get<double>();
        return a;
    };
    auto product = mat(J["model_factors"][0]["matrix"]);
    for (std::size_t f = 1; f < 3; ++f) {
        const auto b = mat(J["model_factors"][f]["matrix"]);
        std::array<std::array<double, 4>, 4> p{};
        for (int i = 0; i < 4; ++i)
            for (int k = 0; k < 4; ++k)
                for (int m = 0; m < 4; ++m) p[std::size_t(i)][std::size_t(k)] += product[std::size_t(i)][std::size_t(m)] * b[std::size_t(m)][std::size_t(k)];
        product = p;
    }
    const auto M = mat(J["matrices"]["model"]);
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) EXPECT_NEAR(product[std::size_t(i)][std::size_t(k)], M[std::size_t(i)][std::size_t(k)], 1e-12);
}

TEST(ExplainFixes, GazeIsTheDirectionToTheTarget) {
    const auto g = runCli({"explain", "--point", "0.5,0.2,0", "--eye", "1,2,3", "--gaze", "0,-1,-2", "--json"});
    const auto t = runCli({"explain", "--point", "0.5,0.2,0", "--eye", "1,2,3", "--target", "1,1,1", "--json"});
    ASSERT_EQ(g.status, 0) << g.err;
    EXPECT_EQ(nlohmann::json::parse(g.out)["matrices"], nlohmann::json::parse(t.out)["matrices"]);
    EXPECT_EQ(runCli({"explain", "--point", "0,0,0", "--gaze", "0,0,-1", "--target", "0,0,0"}).status, 2);
    EXPECT_EQ(runCli({"explain", "--point", "0,0,0", "--gaze", "0,0,0"}).status, 2);
    // prism render too: the same image as with the target.
    const std::string dir = prism::test::scratchDir("explain-gaze");
    const std::vector<std::string> base{"render", "--width", "48", "--height", "32", "--eye", "2,3,6", "-q"};
    auto with = [&](std::vector<std::string> extra, const std::string& out) {
        std::vector<std::string> a = base;
        a.insert(a.end(), extra.begin(), extra.end());
        a.push_back("-o");
        a.push_back(dir + "/" + out);
        return runCli(a).status;
    };
    ASSERT_EQ(with({"--target", "0,1,0"}, "t.png"), 0);
    ASSERT_EQ(with({"--gaze", "-2,-2,-6"}, "g.png"), 0);
    EXPECT_EQ(runCli({"diff", dir + "/t.png", dir + "/g.png", "--max-diff", "0"}).status, 0);
    EXPECT_EQ(with({"--gaze", "0,0,-1", "--target", "0,1,0"}, "x.png"), 2);
}

TEST(ExplainFixes, TextureMapSphereCourse) {
    const auto r = runCli({"explain", "texture", "--map", "sphere-course", "--point", "0,0,1", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["uv"][0].get<double>(), 0.25, 1e-6) << r.out;
    EXPECT_NEAR(j["uv"][1].get<double>(), 0.5, 1e-6) << r.out;
    EXPECT_EQ(runCli({"explain", "texture", "--map", "sphere-course", "--point", "0,0,1", "--axis", "0,0,1"}).status, 2);
}
