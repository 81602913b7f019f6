// docs/ALGORITHMS.md section 14 shows pictures of the pipeline (clip space before and after
// clipping, the depth buffer, overdraw, the wireframe over the image, flat / Gouraud / Phong),
// each made by a `prism render` command it quotes. This runs every quoted command with the
// docs/images/ paths sent to a scratch folder and checks that each picture has exactly the
// pixels of the one in the repository, so the images cannot go stale.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "prism/image/image_io.h"
#include "support/cli_run.h"

using prism::test::runCli;

namespace {

std::vector<std::vector<std::string>> quotedRenders() {
    std::ifstream in(std::string(PRISM_SOURCE_DIR) + "/docs/ALGORITHMS.md", std::ios::binary);
    std::vector<std::vector<std::string>> out;
    std::string l;
    bool section = false, fence = false;
    while (std::getline(in, l)) {
        if (l.rfind("## ", 0) == 0) section = l.find("Pictures of the pipeline") != std::string::npos;
        if (!section) continue;
        if (l.rfind("```", 0) == 0) {
            fence = !fence;
            continue;
        }
        if (!fence || l.rfind("prism render", 0) != 0) continue;
        std::istringstream words(l.substr(std::string("prism ").size()));
        std::vector<std::string> args;
        for (std::string w; words >> w;) args.push_back(w);
        out.push_back(args);
    }
    return out;
}

}  // namespace

TEST(PipelineImages, EveryPictureIsWhatItsCommandMakes) {
    const std::string dir = prism::test::scratchDir("pipeline-images");
    const auto commands = quotedRenders();
    ASSERT_GE(commands.size(), 3u);
    int images = 0;
    for (std::vector<std::string> args : commands) {
        std::vector<std::string> written;
        for (std::string& a : args) {
            if (a.rfind("docs/images/", 0) == 0) {
                written.push_back(a);
                a = dir + "/" + a.substr(std::string("docs/images/").size());
            } else if (a.rfind("scenes/", 0) == 0) {
                a = std::string(PRISM_SOURCE_DIR) + "/" + a;
            }
        }
        args.push_back("-q");
        const auto r = runCli(args);
        ASSERT_EQ(r.status, 0) << r.err;
        for (const std::string& w : written) {
            SCOPED_TRACE(w);
            const prism::Image8 want = prism::readImage(std::string(PRISM_SOURCE_DIR) + "/" + w);
            const prism::Image8 got = prism::readImage(dir + "/" + w.substr(std::string("docs/images/").size()));
            ASSERT_EQ(got.width, want.width);
            ASSERT_EQ(got.height, want.height);
            std::size_t differ = 0;
            for (std::size_t i = 0; i < got.pixels.size(); ++i) differ += got.pixels[i] != want.pixels[i];
            EXPECT_EQ(differ, 0u) << " pixels differ; regenerate with the command in docs/ALGORITHMS.md section 14";
            ++images;
        }
    }
    EXPECT_GE(images, 7);
}
