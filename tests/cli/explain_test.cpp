// `prism explain`: its figures are the library's, its errors are clear.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "prism/math/chain.h"
#include "prism/scene/transform_expr.h"
#include "support/cli_run.h"

using namespace prism;
using prism::test::runCli;

namespace {
const std::vector<std::string> kIssueExample = {
    "explain", "--point", "1,2,3", "--model", "translate(1,0,0) rotate(30,0,1,0) scale(2)", "--eye", "0,0,5",
    "--target", "0,0,0", "--up", "0,1,0", "--fovy", "45", "--width", "640", "--height", "480", "--near", "0.1",
    "--far", "100"};

ChainSetup issueSetup() {
    ChainSetup s;
    s.model = parseTransform("translate(1,0,0) rotate(30,0,1,0) scale(2)");
    return s;
}
}  // namespace

TEST(Explain, JsonMatchesTheLibrary) {
    auto args = kIssueExample;
    args.push_back("--json");
    const auto r = runCli(args);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const PointChain c = traceChain({1, 2, 3}, issueSetup());
    for (int i = 0; i < 4; ++i) {
        EXPECT_DOUBLE_EQ(j["point"]["world"][i].get<double>(), c.world[i]);
        EXPECT_DOUBLE_EQ(j["point"]["camera"][i].get<double>(), c.camera[i]);
        EXPECT_DOUBLE_EQ(j["point"]["clip"][i].get<double>(), c.clip[i]);
        for (int k = 0; k < 4; ++k) {
            EXPECT_DOUBLE_EQ(j["matrices"]["projection"][i][k].get<double>(), c.projection(i, k));
            EXPECT_DOUBLE_EQ(j["matrices"]["view"]["V"][i][k].get<double>(), c.view.view(i, k));
        }
    }
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(j["point"]["window"][i].get<double>(), c.window[i]);
    EXPECT_EQ(j["clipped"].get<bool>(), c.clipped);
    // By hand: M p = T R S p; S p = (2,4,6); rotating 30 deg about y: x' = 2 cos30 + 6 sin30,
    // z' = -2 sin30 + 6 cos30; then x + 1.
    const double s30 = 0.5, c30 = std::sqrt(3.0) / 2;
    EXPECT_NEAR(j["point"]["world"][0].get<double>(), 2 * c30 + 6 * s30 + 1, 1e-12);
    EXPECT_NEAR(j["point"]["world"][1].get<double>(), 4, 1e-12);
    EXPECT_NEAR(j["point"]["world"][2].get<double>(), -2 * s30 + 6 * c30, 1e-12);
}

TEST(Explain, TextShowsEveryStage) {
    const auto r = runCli({"explain", "--point", "0,0,0"});
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* s : {"Model matrix M", "R (rows u, v, w", "T (translates by -eye", "V = R * T", "Projection P",
                          "Viewport", "object", "world", "camera", "clip", "NDC", "window", "pixel"})
        EXPECT_NE(r.out.find(s), std::string::npos) << s;
    // The origin seen from (0,0,5) is at the window centre, depth (zndc + 1) / 2.
    EXPECT_NE(r.out.find("x 320, y 240"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("inside the view volume"), std::string::npos);
}

TEST(Explain, ClippedPointSaysWhy) {
    const auto r = runCli({"explain", "--point", "0,0,9"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("behind the camera"), std::string::npos) << r.out;
    const auto o = runCli({"explain", "--point", "0,1,0", "--ortho", "0.5"});
    EXPECT_NE(o.out.find("outside the top plane"), std::string::npos) << o.out;
}

TEST(Explain, BadInputIsAClearError) {
    auto r = runCli({"explain", "--point", "1,2"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("expected 3 comma-separated numbers"), std::string::npos) << r.err;
    r = runCli({"explain", "--point", "1,2,3", "--bogus"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("unknown option '--bogus'"), std::string::npos) << r.err;
    r = runCli({"explain", "--point", "1,2,3", "--up", "0,0,1"});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("parallel"), std::string::npos) << r.err;
    r = runCli({"explain", "--point", "1,2,3", "--near", "0"});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("near must be > 0"), std::string::npos) << r.err;
    r = runCli({"explain", "--point", "1,2,3", "--model", "rotate(30,0,0,0)"});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("zero length"), std::string::npos) << r.err;
    r = runCli({"explain", "--point", "nan,0,0"});
    EXPECT_EQ(r.status, 2);
    r = runCli({"explain", "--help"});
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("examples:"), std::string::npos);
}
