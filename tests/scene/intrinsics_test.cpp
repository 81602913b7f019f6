// Cameras from intrinsics (K and a pose), depth along the optical axis and object ids: the
// library parts every shell (Python, the CLI) builds its vision-style outputs on.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "prism/prism.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/intrinsics.h"
#include "prism/util/parallel.h"

using namespace prism;

namespace {

Mat3d kMatrix(double fx, double fy, double cx, double cy) {
    Mat3d K;
    K(0, 0) = fx;
    K(1, 1) = fy;
    K(0, 2) = cx;
    K(1, 2) = cy;
    K(2, 2) = 1;
    return K;
}

/// A camera-to-world pose: rotation about y by `yawDeg`, then a translation.
Mat4d poseOf(double yawDeg, const Vec3d& t) {
    const double a = yawDeg * 3.14159265358979323846 / 180;
    Mat4d m;
    m(0, 0) = std::cos(a);
    m(0, 2) = std::sin(a);
    m(2, 0) = -std::sin(a);
    m(2, 2) = std::cos(a);
    m(0, 3) = t.x;
    m(1, 3) = t.y;
    m(2, 3) = t.z;
    return m;
}

std::string intrinsicsErrorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Intrinsics, ProjectionPutsPointsWhereKSays) {
    // Off-centre principal point, fx != fy, a rotated and moved camera.
    const int W = 160, H = 120;
    const Intrinsics k = intrinsicsFromMatrix(kMatrix(150, 130, 70.25, 50.75), W, H);
    const Mat4d pose = poseOf(30, {0.5, -0.25, 2});
    for (CameraAxes axes : {CameraAxes::OpenCv, CameraAxes::OpenGl}) {
        const Camera cam = cameraFromIntrinsics(k, pose, axes, 0.1f, 50);
        const Mat4 vp = cam.projection(float(W) / float(H)) * cam.view();
        const Mat4d world = pose;
        for (const Vec3d& pc : {Vec3d(0.1, 0.2, 3), Vec3d(-0.4, 0.3, 1.5), Vec3d(0.6, -0.5, 4)}) {
            // pc in the OpenCV camera frame; for OpenGL's axes the same point is (x, -y, -z).
            const Vec3d local = axes == CameraAxes::OpenCv ? pc : Vec3d(pc.x, -pc.y, -pc.z);
            const Vec4d pw = world * Vec4d(local.x, local.y, local.z, 1);
            const double u = 150 * pc.x / pc.z + 70.25, v = 130 * pc.y / pc.z + 50.75;
            const Vec4 clip = vp * Vec4(float(pw.x), float(pw.y), float(pw.z), 1);
            const double wx = (clip.x / clip.w + 1) * 0.5 * W, wy = (clip.y / clip.w + 1) * 0.5 * H;
            EXPECT_NEAR(wx, u + 0.5, 2e-3);
            EXPECT_NEAR(wy, H - (v + 0.5), 2e-3);
            // The ray caster's ray through that window point goes through the point.
            const RayCamera rc(cam, W, H);
            const Ray r = rc.ray(float(wx), float(wy));
            const Vec3 toPoint = normalize(Vec3(float(pw.x), float(pw.y), float(pw.z)) - r.origin);
            EXPECT_GT(dot(normalize(r.dir), toPoint), 1 - 1e-6f);
        }
    }
}

TEST(Intrinsics, BadInputIsRefusedWithItsReason) {
    EXPECT_NE(intrinsicsErrorOf([] { intrinsicsFromMatrix(kMatrix(0, 100, 50, 50), 100, 100); }).find("fx"), std::string::npos);
    Mat3d skew = kMatrix(100, 100, 50, 50);
    skew(0, 1) = 1;
    EXPECT_NE(intrinsicsErrorOf([&] { intrinsicsFromMatrix(skew, 100, 100); }).find("skew"), std::string::npos);
    Mat3d nan = kMatrix(100, 100, 50, 50);
    nan(1, 2) = std::nan("");
    EXPECT_NE(intrinsicsErrorOf([&] { intrinsicsFromMatrix(nan, 100, 100); }).find("not finite"), std::string::npos);
    EXPECT_NE(intrinsicsErrorOf([] { intrinsicsFromMatrix(kMatrix(100, 100, 50, 50), 0, 100); }).find("size"), std::string::npos);
    const Intrinsics k = intrinsicsFromMatrix(kMatrix(100, 100, 50, 50), 100, 100);
    Mat4d singular = poseOf(0, {0, 0, 0});
    singular(2, 2) = 0;
    EXPECT_NE(intrinsicsErrorOf([&] { cameraFromIntrinsics(k, singular, CameraAxes::OpenCv, 0.1f, 10); }).find("not invertible"),
              std::string::npos);
    Mat4d scaled = poseOf(0, {0, 0, 0});
    scaled(0, 0) = 2;
    EXPECT_NE(intrinsicsErrorOf([&] { cameraFromIntrinsics(k, scaled, CameraAxes::OpenCv, 0.1f, 10); }).find("orthonormal"),
              std::string::npos);
    Mat4d mirror = poseOf(0, {0, 0, 0});
    mirror(0, 0) = -1;
    EXPECT_NE(intrinsicsErrorOf([&] { cameraFromIntrinsics(k, mirror, CameraAxes::OpenCv, 0.1f, 10); }).find("determinant"),
              std::string::npos);
    EXPECT_NE(intrinsicsErrorOf([&] { cameraFromIntrinsics(k, poseOf(0, {}), CameraAxes::OpenCv, 0, 10); }).find("near"),
              std::string::npos);
    EXPECT_NE(intrinsicsErrorOf([&] { cameraFromIntrinsics(k, poseOf(0, {}), CameraAxes::OpenCv, 1, 1); }).find("far"),
              std::string::npos);
}

TEST(DepthAlongAxis, AFacingPlaneHasOneDepthAndDistanceGrowsOffAxis) {
    // A large square at z = -3 seen from the origin: depth 3 everywhere, distance 3 / cos.
    Scene scene;
    scene.camera.eye = {0, 0, 0};
    scene.camera.target = {0, 0, -1};
    scene.camera.near = 0.5f;
    scene.camera.far = 10;
    scene.camera.fovy = 60;
    Mesh quad;
    quad.positions = {{-10, -10, -3}, {10, -10, -3}, {10, 10, -3}, {-10, 10, -3}};
    quad.indices = {0, 1, 2, 0, 2, 3};
    addMesh(scene, quad);
    RenderSettings s;
    s.width = 64;
    s.height = 48;
    s.wantDistance = true;
    ThreadPool pool(2);
    for (bool raycast : {false, true}) {
        const Framebuffer fb = raycast ? renderRaycast(scene, s, pool) : renderRaster(scene, s, pool);
        std::vector<float> depth;
        depthAlongAxis(scene.camera, s.width, s.height, fb.distance, depth);
        for (float d : depth) ASSERT_NEAR(d, 3.0f, 3e-4f);
        EXPECT_GT(fb.distance[0], 3.5f);  // a corner is well off the axis
    }
    // Nothing drawn: 0; orthographic: the distance itself.
    std::vector<float> depth;
    depthAlongAxis(scene.camera, 2, 1, {INFINITY, 2.0f}, depth);
    EXPECT_EQ(depth[0], 0.0f);
    scene.camera.orthoHalfHeight = 1;
    depthAlongAxis(scene.camera, 2, 1, {INFINITY, 2.0f}, depth);
    EXPECT_EQ(depth[1], 2.0f);
}

TEST(ObjectIds, MapTriangleIdsToInstancesSpheresAndPlanes) {
    Scene scene;
    addMesh(scene, cube(1));          // object 0: triangles 0-11
    addMesh(scene, Mesh{});           // object 1: no triangles
    addMesh(scene, cube(1));          // object 2: triangles 12-23
    addSphere(scene, {0, 0, 0}, 1);   // object 3: id 24
    scene.planes.push_back(Plane{});  // object 4: id 25
    const PrimitiveIds ids = primitiveIds(scene);
    std::vector<std::int32_t> objects;
    objectIds(scene, {-1, -2, 0, 11, 12, 23, 24, 25, 26}, objects);
    EXPECT_EQ(objects, (std::vector<std::int32_t>{-1, -2, 0, 0, 2, 2, 3, 4, 26}));
    EXPECT_EQ(objectOfPrimitive(ids, 5), 0);
}
