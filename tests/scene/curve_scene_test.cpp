// Curves, patches and the teapot in scene files: what they build and how mistakes are reported.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/geometry/bspline.h"
#include "prism/scene/demo.h"
#include "prism/scene/scene_file.h"
#include "prism/util/error.h"

using namespace prism;

namespace {

std::string errorOf(const std::string& objects) {
    try {
        parseSceneFile("{\"objects\": [" + objects + "]}", "curves.json");
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

const char* kBicubic = R"([[0,0,0],[1,0,0],[2,0,0],[3,0,0], [0,1,0],[1,1,1],[2,1,1],[3,1,0],
                          [0,2,0],[1,2,1],[2,2,1],[3,2,0], [0,3,0],[1,3,0],[2,3,0],[3,3,0]])";

}  // namespace

TEST(CurveScene, TeapotObjectIsTheTessellatedTeapot) {
    const SceneFile f = parseSceneFile(R"({"materials": {"china": {"diffuse": [0.9, 0.9, 0.85]}},
      "objects": [{"type": "teapot", "subdivisions": 4, "material": "china", "shade": "phong",
                   "transform": {"translate": [0, 1, 0]}}]})", "t.json");
    ASSERT_EQ(f.scene.meshes.size(), 1u);
    const MeshInstance& inst = f.scene.meshes[0];
    EXPECT_EQ(inst.mesh->triangleCount(), std::size_t(64 * 4 * 4 - 8 * 4));
    EXPECT_EQ(inst.mesh->normals.size(), inst.mesh->positions.size());
    EXPECT_EQ(inst.mesh->uvs.size(), inst.mesh->positions.size());
    EXPECT_EQ(inst.material, 1);
    EXPECT_EQ(inst.shade, ShadeMode::Phong);
    EXPECT_FLOAT_EQ(inst.model(1, 3), 1.0f);
    // The default density.
    const SceneFile g = parseSceneFile(R"({"objects": [{"type": "teapot"}]})", "t.json");
    EXPECT_EQ(g.scene.meshes[0].mesh->triangleCount(), std::size_t(64 * 8 * 8 - 8 * 8));
}

TEST(CurveScene, BezierPatchTessellatesWithNormalsAndUvs) {
    const SceneFile f = parseSceneFile(std::string(R"({"objects": [{"type": "bezier_patch", "subdivisions": [3, 5], "points": )") +
                                           kBicubic + "}]}",
                                       "p.json");
    ASSERT_EQ(f.scene.meshes.size(), 1u);
    const Mesh& m = *f.scene.meshes[0].mesh;
    EXPECT_EQ(m.triangleCount(), 2u * 3u * 5u);
    EXPECT_EQ(m.positions.size(), 4u * 6u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    for (std::size_t i = 0; i < m.normals.size(); ++i) {
        EXPECT_NEAR(length(m.normals[i]), 1.0f, 1e-5f);
        EXPECT_GT(m.normals[i].z, 0.0f);  // S_u = +x, S_v = +y: the normal is +z-ish
        EXPECT_GE(m.uvs[i].x, 0.0f);
        EXPECT_LE(m.uvs[i].y, 1.0f);
    }
    // Corners interpolate the corner control points; a 3 x 2 net is a (2, 1) patch.
    const SceneFile g = parseSceneFile(R"({"objects": [{"type": "bezier_patch", "size": [3, 2], "subdivisions": 2,
        "points": [[0,0,0],[1,0,1],[2,0,0], [0,1,0],[1,1,1],[2,1,0]]}]})", "p.json");
    const Mesh& q = *g.scene.meshes[0].mesh;
    EXPECT_EQ(q.triangleCount(), 8u);
    bool corner = false;
    for (const Vec3& p : q.positions) corner |= length(p - Vec3(2, 1, 0)) < 1e-6f;
    EXPECT_TRUE(corner);
}

TEST(CurveScene, ControlNetsArePolylines) {
    const SceneFile f = parseSceneFile(std::string(R"({"objects": [
        {"type": "teapot", "subdivisions": 2, "control_net": true},
        {"type": "bezier_patch", "control_net": [0, 1, 0], "transform": {"translate": [10, 0, 0]}, "points": )") +
                                           kBicubic + R"(},
        {"type": "bezier_patch", "control_net": false, "points": )" + kBicubic + "}]}",
                                       "n.json");
    // The teapot: 32 nets of 4 rows and 4 columns; the patch: 4 + 4 lines, moved by its transform.
    ASSERT_EQ(f.scene.polylines.size(), 32u * 8u + 8u);
    for (const Polyline& pl : f.scene.polylines) {
        EXPECT_EQ(pl.points.size(), 4u);
        EXPECT_TRUE(pl.antialiased);
    }
    const Polyline& row = f.scene.polylines[32 * 8];
    EXPECT_EQ(row.color, Vec3(0, 1, 0));
    EXPECT_EQ(row.points[3], Vec3(13, 0, 0));                     // row 0 runs along u
    EXPECT_EQ(f.scene.polylines[32 * 8 + 4].points[3], Vec3(10, 3, 0));  // column 0 along v
    EXPECT_EQ(f.scene.meshes.size(), 3u);
}

TEST(CurveScene, BSplinePatchWithDegreesAndKnots) {
    std::string pts;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 5; ++i)
            pts += std::string(pts.empty() ? "" : ",") + "[" + std::to_string(i) + "," + std::to_string(j) + "," +
                   std::to_string((i + j) % 2) + "]";
    const SceneFile f = parseSceneFile(R"({"objects": [{"type": "bspline_patch", "size": [5, 4], "degree": [3, 2],
        "knots_u": [0,0,0,0,0.5,1,1,1,1], "subdivisions": 6, "points": [)" + pts + "]}]}", "b.json");
    ASSERT_EQ(f.scene.meshes.size(), 1u);
    const Mesh& m = *f.scene.meshes[0].mesh;
    EXPECT_EQ(m.triangleCount(), 2u * 36u);
    for (const Vec3& n : m.normals) EXPECT_NEAR(length(n), 1.0f, 1e-5f);
    // Clamped in both directions: the corner control point is on the surface.
    bool corner = false;
    for (const Vec3& p : m.positions) corner |= length(p - Vec3(4, 3, 1)) < 1e-5f;
    EXPECT_TRUE(corner);
}

TEST(CurveScene, CurvesOfEveryKind) {
    const SceneFile f = parseSceneFile(R"({"objects": [
      {"type": "curve", "points": [[0,0,0],[1,2,0],[3,3,0],[4,0,0]], "color": [1, 0.5, 0], "width": 2.5,
       "antialiased": true, "control_polygon": true, "construction_u": 0.3, "transform": {"translate": [0, 0, -1]}},
      {"type": "curve", "kind": "rational", "points": [[1,0],[1,1],[0,1]], "weights": [1, 0.7071067811865476, 1]},
      {"type": "curve", "kind": "bspline", "degree": 2, "points": [[0,0,0],[1,1,0],[2,0,0],[3,1,0]],
       "knots": [0,0,0,1,2,2,2], "construction_u": 1.5, "tolerance": 0.5},
      {"type": "curve", "kind": "bspline", "points": [[0,0,0],[1,0,0],[1,1,0],[0,1,0]], "closed": true},
      {"type": "group", "transform": {"scale": 2}, "children": [
        {"type": "curve", "kind": "bspline", "points": [[0,0,0],[1,1,0],[2,0,0],[3,1,0],[4,0,0]]}]}
    ]})", "c.json");
    ASSERT_EQ(f.scene.curves.size(), 5u);
    EXPECT_TRUE(f.scene.meshes.empty());
    const SceneCurve& a = f.scene.curves[0];
    EXPECT_EQ(a.kind, SceneCurve::Kind::Bezier);
    ASSERT_EQ(a.points.size(), 4u);
    EXPECT_DOUBLE_EQ(a.points[1].y, 2.0);
    EXPECT_DOUBLE_EQ(a.points[1].z, -1.0);  // the transform moves the control points
    EXPECT_FLOAT_EQ(a.width, 2.5f);
    EXPECT_TRUE(a.antialiased);
    EXPECT_TRUE(a.showControlPolygon);
    ASSERT_TRUE(a.constructionU.has_value());
    EXPECT_DOUBLE_EQ(*a.constructionU, 0.3);
    EXPECT_EQ(a.color.y, 0.5f);
    EXPECT_DOUBLE_EQ(a.tolerancePx, 0.25);

    const SceneCurve& r = f.scene.curves[1];
    EXPECT_EQ(r.kind, SceneCurve::Kind::Rational);
    EXPECT_EQ(r.weights.size(), 3u);
    EXPECT_DOUBLE_EQ(r.points[2].z, 0.0);  // [x, y] points get z = 0
    EXPECT_FALSE(r.antialiased);

    const SceneCurve& b = f.scene.curves[2];
    EXPECT_EQ(b.kind, SceneCurve::Kind::BSpline);
    EXPECT_EQ(b.degree, 2);
    EXPECT_EQ(b.knots.size(), 7u);
    EXPECT_DOUBLE_EQ(b.tolerancePx, 0.5);

    // Closed: the periodic curve wraps its first degree points and makes uniform knots.
    const SceneCurve& p = f.scene.curves[3];
    EXPECT_EQ(p.points.size(), 4u + 3u);
    EXPECT_EQ(p.knots.size(), p.points.size() + 4u);
    const BSpline<Vec3d> loop{p.degree, p.knots, p.points};
    const auto [lo, hi] = loop.domain();
    EXPECT_LT(length(deBoor(loop, lo) - deBoor(loop, hi)), 1e-9);

    // Default knots are clamped uniform; the group's scale reaches the points.
    const SceneCurve& d = f.scene.curves[4];
    EXPECT_EQ(d.knots, clampedUniformKnots(5, 3));
    EXPECT_DOUBLE_EQ(d.points[4].x, 8.0);
}

TEST(CurveScene, ErrorsNameThePlace) {
    // Unknown keys, with a suggestion.
    std::string e = errorOf(R"({"type": "curve", "points": [[0,0,0],[1,1,1]], "widht": 2})");
    EXPECT_TRUE(contains(e, "curves.json: /objects/0/widht: unknown key 'widht' (did you mean 'width'?)")) << e;
    e = errorOf(R"({"type": "teapot", "subdivision": 4})");
    EXPECT_TRUE(contains(e, "/objects/0/subdivision") && contains(e, "did you mean 'subdivisions'")) << e;
    // Bad knots: the curve library's message with the path.
    e = errorOf(R"({"type": "curve", "kind": "bspline", "degree": 2, "points": [[0,0,0],[1,1,0],[2,0,0],[3,1,0]],
                    "knots": [0,0,0,1,0.5,2,2]})");
    EXPECT_TRUE(contains(e, "curves.json: /objects/0/knots: ") && contains(e, "non-decreasing")) << e;
    e = errorOf(R"({"type": "curve", "kind": "bspline", "points": [[0,0,0],[1,1,0],[2,0,0],[3,1,0]], "knots": [0,1]})");
    EXPECT_TRUE(contains(e, "/objects/0/knots: ")) << e;
    // Weights.
    e = errorOf(R"({"type": "curve", "kind": "rational", "points": [[1,0],[1,1],[0,1]], "weights": [1, 1]})");
    EXPECT_TRUE(contains(e, "/objects/0/weights: expected 3 weights")) << e;
    e = errorOf(R"({"type": "curve", "kind": "rational", "points": [[1,0],[1,1],[0,1]], "weights": [1, -1, 1]})");
    EXPECT_TRUE(contains(e, "/objects/0/weights/1: weights must be > 0")) << e;
    e = errorOf(R"({"type": "curve", "points": [[1,0],[1,1],[0,1]], "weights": [1, 1, 1]})");
    EXPECT_TRUE(contains(e, "/objects/0/weights: weights make a curve rational")) << e;
    e = errorOf(R"({"type": "curve", "kind": "rational", "points": [[1,0],[1,1],[0,1]]})");
    EXPECT_TRUE(contains(e, "/objects/0: a rational curve needs \"weights\"")) << e;
    // Kinds, points, degrees, u.
    e = errorOf(R"({"type": "curve", "kind": "nurbs", "points": [[0,0],[1,1]]})");
    EXPECT_TRUE(contains(e, "/objects/0/kind: 'nurbs' is not one of bezier, rational, bspline")) << e;
    e = errorOf(R"({"type": "curve", "points": [[0,0,0]]})");
    EXPECT_TRUE(contains(e, "/objects/0/points: expected at least 2 control points")) << e;
    e = errorOf(R"({"type": "curve", "points": [[0,0,0],[1,2,3,4]]})");
    EXPECT_TRUE(contains(e, "/objects/0/points/1: expected a point")) << e;
    e = errorOf(R"({"type": "curve", "points": [[0,0],[1,1]], "degree": 2})");
    EXPECT_TRUE(contains(e, "/objects/0/degree: \"degree\" belongs to B-splines")) << e;
    e = errorOf(R"({"type": "curve", "kind": "bspline", "degree": 4, "points": [[0,0],[1,1],[2,0]]})");
    EXPECT_TRUE(contains(e, "/objects/0/points: a B-spline of degree 4 needs at least 5 control points")) << e;
    e = errorOf(R"({"type": "curve", "points": [[0,0],[1,1]], "construction_u": 1.5})");
    EXPECT_TRUE(contains(e, "/objects/0/construction_u: expected a number in [0, 1]")) << e;
    e = errorOf(R"({"type": "curve", "kind": "bspline", "points": [[0,0],[1,1],[2,0],[3,1]], "knots": [0,0,0,0,2,2,2,2],
                    "construction_u": 3})");
    EXPECT_TRUE(contains(e, "/objects/0/construction_u: expected a number in [0, 2]")) << e;
    e = errorOf(R"({"type": "curve", "kind": "bspline", "points": [[0,0],[1,1],[2,0],[3,1]], "closed": true, "knots": [0]})");
    EXPECT_TRUE(contains(e, "/objects/0/knots: a closed B-spline makes its own")) << e;
    e = errorOf(R"({"type": "curve", "points": [[0,0],[1,1]], "width": 0})");
    EXPECT_TRUE(contains(e, "/objects/0/width: expected a number in")) << e;
    // Patches.
    e = errorOf(R"({"type": "bezier_patch", "points": [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[2,2,2]]})");
    EXPECT_TRUE(contains(e, "/objects/0: a patch needs \"size\"")) << e;
    e = errorOf(R"({"type": "bezier_patch", "size": [2, 3], "points": [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[2,2,2]]})");
    EXPECT_TRUE(contains(e, "/objects/0/points: expected 6 points (size 2 x 3), got 5")) << e;
    e = errorOf(R"({"type": "bspline_patch", "size": [3, 3], "points": [[0,0,0],[1,0,0],[2,0,0],[0,1,0],[1,1,0],[2,1,0],[0,2,0],[1,2,0],[2,2,0]]})");
    EXPECT_TRUE(contains(e, "/objects/0/size: a B-spline patch of degree 3 x 3 needs at least 4 x 4")) << e;
    e = errorOf(R"({"type": "bspline_patch", "size": [3, 3], "degree": 2, "knots_v": [0,0,0,1,1],
                    "points": [[0,0,0],[1,0,0],[2,0,0],[0,1,0],[1,1,0],[2,1,0],[0,2,0],[1,2,0],[2,2,0]]})");
    EXPECT_TRUE(contains(e, "/objects/0/knots_v: ")) << e;
    e = errorOf(R"({"type": "teapot", "subdivisions": 0})");
    EXPECT_TRUE(contains(e, "/objects/0/subdivisions: expected an integer in [1, 64]")) << e;
    e = errorOf(R"({"type": "teapots"})");
    EXPECT_TRUE(contains(e, "/objects/0/type: 'teapots' is not an object type") && contains(e, "teapot")) << e;
}

TEST(CurveScene, TheDemoHasATeapotAndCurvesWithControlPolygons) {
    const SceneFile f = demoSceneFile();
    bool teapot = false;
    for (const MeshInstance& m : f.scene.meshes)
        for (std::size_t n = 2; n <= 64; ++n) teapot |= m.mesh->triangleCount() == 64 * n * n - 8 * n;
    EXPECT_TRUE(teapot);
    ASSERT_GE(f.scene.curves.size(), 2u);
    int withPolygon = 0;
    for (const SceneCurve& c : f.scene.curves) withPolygon += c.showControlPolygon;
    EXPECT_GE(withPolygon, 2);
}
