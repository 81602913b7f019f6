// The math core against GLM (an independent implementation of the same OpenGL matrices) and
// against the properties the textbook states.
#include <gtest/gtest.h>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "prism/math/transform.h"
#include "prism/util/error.h"

using namespace prism;

namespace {

constexpr double kTol = 1e-6;

glm::dvec3 g(const Vec3d& v) { return {v.x, v.y, v.z}; }

void expectNear(const Mat4d& a, const glm::dmat4& b, double tol = kTol) {
    // glm is column-major too: b[col][row].
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            const double scale = std::max(1.0, std::abs(b[c][r]));
            EXPECT_NEAR(a(r, c), b[c][r], tol * scale) << "row " << r << " col " << c;
        }
}
void expectNear(const Mat4d& a, const Mat4d& b, double tol = kTol) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(a(r, c), b(r, c), tol * std::max(1.0, std::abs(b(r, c)))) << r << "," << c;
}

struct Random {
    std::mt19937_64 rng{12345};
    double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
    Vec3d vec(double lo, double hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }
    Vec3d nonZeroVec() {
        Vec3d v;
        do v = vec(-1, 1);
        while (length(v) < 0.1);
        return v;
    }
};

}  // namespace

TEST(Transform, TranslateScaleRotateEqualGlm) {
    Random r;
    for (int i = 0; i < 200; ++i) {
        const Vec3d t = r.vec(-10, 10), s = r.vec(0.1, 5);
        expectNear(translate(t), glm::translate(glm::dmat4(1), g(t)));
        expectNear(scale(s), glm::scale(glm::dmat4(1), g(s)));
        const double deg = r.uniform(-360, 360);
        const Vec3d axis = r.nonZeroVec();
        expectNear(rotate(deg, axis), glm::rotate(glm::dmat4(1), glm::radians(deg), g(axis)));
        expectNear(rotateX(deg), glm::rotate(glm::dmat4(1), glm::radians(deg), glm::dvec3(1, 0, 0)));
        expectNear(rotateY(deg), glm::rotate(glm::dmat4(1), glm::radians(deg), glm::dvec3(0, 1, 0)));
        expectNear(rotateZ(deg), glm::rotate(glm::dmat4(1), glm::radians(deg), glm::dvec3(0, 0, 1)));
    }
}

TEST(Transform, RotationIsCounterClockwiseAboutAxis) {
    // 90 degrees about +z takes +x to +y (right-handed, counter-clockwise seen from +z).
    const Vec3d p = transformPoint(rotateZ(90.0), Vec3d(1, 0, 0));
    EXPECT_NEAR(p.x, 0, 1e-12);
    EXPECT_NEAR(p.y, 1, 1e-12);
    // Rodrigues about (1,1,1) by 120 degrees permutes the axes x -> y -> z.
    const Vec3d q = transformPoint(rotate(120.0, Vec3d(1, 1, 1)), Vec3d(1, 0, 0));
    EXPECT_NEAR(q.x, 0, 1e-12);
    EXPECT_NEAR(q.y, 1, 1e-12);
    EXPECT_NEAR(q.z, 0, 1e-12);
}

TEST(Transform, ShearByHand) {
    const Mat4d m = shear(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
    const Vec3d p = transformPoint(m, Vec3d(1, 10, 100));
    EXPECT_DOUBLE_EQ(p.x, 1 + 1 * 10 + 2 * 100);
    EXPECT_DOUBLE_EQ(p.y, 10 + 3 * 1 + 4 * 100);
    EXPECT_DOUBLE_EQ(p.z, 100 + 5 * 1 + 6 * 10);
}

TEST(Transform, ProductsInverseDeterminantTransposeEqualGlm) {
    Random r;
    for (int i = 0; i < 200; ++i) {
        Mat4d m;
        glm::dmat4 gm;
        for (int c = 0; c < 4; ++c)
            for (int k = 0; k < 4; ++k) gm[c][k] = m(k, c) = r.uniform(-3, 3);
        Mat4d n = rotate(r.uniform(0, 360), r.nonZeroVec()) * translate(r.vec(-5, 5)) * scale(r.vec(0.5, 2));
        glm::dmat4 gn;
        for (int c = 0; c < 4; ++c)
            for (int k = 0; k < 4; ++k) gn[c][k] = n(k, c);
        expectNear(m * n, gm * gn);
        expectNear(transpose(m), glm::transpose(gm));
        EXPECT_NEAR(determinant(m), glm::determinant(gm), 1e-9 * std::max(1.0, std::abs(glm::determinant(gm))));
        if (std::abs(glm::determinant(gm)) > 1e-3) {
            expectNear(inverse(m), glm::inverse(gm), 1e-6);
            expectNear(inverse(m) * m, Mat4d(), 1e-9);
        }
        expectNear(inverse(n) * n, Mat4d(), 1e-9);
        const Vec4d v{r.vec(-2, 2), 1.0};
        const Vec4d mv = m * v;
        const glm::dvec4 gv = gm * glm::dvec4(v.x, v.y, v.z, v.w);
        for (int k = 0; k < 4; ++k) EXPECT_NEAR(mv[k], gv[k], 1e-12);
    }
}

TEST(Transform, Mat3InverseAndDeterminant) {
    Random r;
    for (int i = 0; i < 100; ++i) {
        const Mat3d m = (rotate(r.uniform(0, 360), r.nonZeroVec()) * scale(r.vec(0.2, 3))).upper3x3();
        const Mat3d p = inverse(m) * m;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) EXPECT_NEAR(p(a, b), a == b ? 1.0 : 0.0, 1e-12);
        glm::dmat3 gm;
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) gm[c][k] = m(k, c);
        EXPECT_NEAR(determinant(m), glm::determinant(gm), 1e-12);
    }
}

TEST(Transform, SingularMatricesAreRejected) {
    EXPECT_THROW(inverse(scale(Vec3d(1, 0, 1))), Error);
    Mat4d zero;
    for (auto& c : zero.c) c = {0, 0, 0, 0};
    EXPECT_THROW(inverse(zero), Error);
    EXPECT_THROW(inverse(Mat3d(Vec3d(1, 2, 3), Vec3d(2, 4, 6), Vec3d(0, 0, 1))), Error);
}

TEST(Transform, NormalMatrixEqualsGlmAndKeepsNormalsPerpendicular) {
    Random r;
    for (int i = 0; i < 100; ++i) {
        const Mat4d m = rotate(r.uniform(0, 360), r.nonZeroVec()) * scale(r.vec(0.2, 4)) * shear(0.3, 0.0, 0.0, 0.2, 0.0, 0.0);
        glm::dmat3 gm;
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) gm[c][k] = m(k, c);
        const glm::dmat3 gn = glm::inverseTranspose(gm);
        const Mat3d n = normalMatrix(m);
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(n(k, c), gn[c][k], 1e-9);
        // A tangent of a surface stays perpendicular to the transformed normal.
        const Vec3d normal = normalize(r.nonZeroVec());
        Vec3d tangent = cross(normal, r.nonZeroVec());
        EXPECT_NEAR(dot(n * normal, transformVector(m, tangent)), 0.0, 1e-9);
    }
}

TEST(Transform, LookAtEqualsGlmAndMapsEyeAndTarget) {
    Random r;
    for (int i = 0; i < 200; ++i) {
        const Vec3d eye = r.vec(-10, 10), target = r.vec(-10, 10);
        if (distance(eye, target) < 0.5) continue;
        const Vec3d up = r.nonZeroVec();
        if (length(cross(normalize(up), normalize(eye - target))) < 0.05) continue;
        const TLookAt<double> f = lookAtFrame(eye, target, up);
        expectNear(f.view, glm::lookAt(g(eye), g(target), g(up)));
        // The eye goes to the origin, the target onto the -Z axis.
        const Vec3d e = transformPoint(f.view, eye);
        EXPECT_NEAR(length(e), 0.0, 1e-9);
        const Vec3d t = transformPoint(f.view, target);
        EXPECT_NEAR(t.x, 0.0, 1e-9);
        EXPECT_NEAR(t.y, 0.0, 1e-9);
        EXPECT_NEAR(t.z, -distance(eye, target), 1e-9);
        // R is orthonormal with determinant +1 (a rotation, no reflection), and V = R * T.
        const Mat3d R = f.rotation.upper3x3();
        const Mat3d rrt = R * transpose(R);
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) EXPECT_NEAR(rrt(a, b), a == b ? 1.0 : 0.0, 1e-12);
        EXPECT_NEAR(determinant(R), 1.0, 1e-12);
        expectNear(f.rotation * f.translation, f.view, 1e-12);
        // The up vector projects into the camera's upper half plane.
        EXPECT_GT(dot(f.v, up), 0.0);
    }
}

TEST(Transform, ProjectionsEqualGlm) {
    Random r;
    for (int i = 0; i < 200; ++i) {
        const double n = r.uniform(0.01, 5), f = n + r.uniform(0.5, 500);
        const double fovy = r.uniform(5, 170), aspect = r.uniform(0.3, 3);
        expectNear(perspective(fovy, aspect, n, f), glm::perspective(glm::radians(fovy), aspect, n, f));
        const double l = r.uniform(-5, -0.1), rt = r.uniform(0.1, 5), b = r.uniform(-5, -0.1), t = r.uniform(0.1, 5);
        expectNear(frustum(l, rt, b, t, n, f), glm::frustum(l, rt, b, t, n, f));
        expectNear(orthographic(l, rt, b, t, n, f), glm::ortho(l, rt, b, t, n, f));
        // The squish construction: M_persp = M_ortho * M_persp->ortho.
        expectNear(perspectiveAsSquish(fovy, aspect, n, f), perspective(fovy, aspect, n, f), 1e-9);
    }
}

TEST(Transform, PerspectiveMapsNearToMinusOneFarToPlusOneAndKeepsFrustumInside) {
    Random r;
    const double n = 0.5, f = 50, fovy = 60, aspect = 1.5;
    const Mat4d P = perspective(fovy, aspect, n, f);
    auto ndc = [&](const Vec3d& p) {
        const Vec4d c = P * Vec4d(p, 1.0);
        return c.xyz() / c.w;
    };
    EXPECT_NEAR(ndc({0.1, 0.2, -n}).z, -1.0, 1e-12);
    EXPECT_NEAR(ndc({3, -2, -f}).z, 1.0, 1e-12);
    const double tanHalf = std::tan(radians(fovy) / 2);
    for (int i = 0; i < 1000; ++i) {
        const double d = r.uniform(n, f);
        const Vec3d p{r.uniform(-1, 1) * d * tanHalf * aspect, r.uniform(-1, 1) * d * tanHalf, -d};
        const Vec3d q = ndc(p);
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(q[k], -1.0 - 1e-12);
            EXPECT_LE(q[k], 1.0 + 1e-12);
        }
    }
    // Beyond the far plane, z leaves the cube.
    EXPECT_GT(ndc({0, 0, -2 * f}).z, 1.0);
    // Orthographic: near -> -1, far -> +1 as well.
    const Mat4d O = orthographic(-2.0, 2.0, -1.0, 1.0, n, f);
    EXPECT_NEAR((O * Vec4d(0, 0, -n, 1)).z, -1.0, 1e-12);
    EXPECT_NEAR((O * Vec4d(0, 0, -f, 1)).z, 1.0, 1e-12);
}

TEST(Transform, ViewportMapsTheCubeToTheWindow) {
    const Mat4d V = viewport(640.0, 480.0);
    const Vec3d lo = transformPoint(V, Vec3d(-1, -1, -1)), hi = transformPoint(V, Vec3d(1, 1, 1));
    EXPECT_DOUBLE_EQ(lo.x, 0);
    EXPECT_DOUBLE_EQ(lo.y, 0);
    EXPECT_DOUBLE_EQ(lo.z, 0);
    EXPECT_DOUBLE_EQ(hi.x, 640);
    EXPECT_DOUBLE_EQ(hi.y, 480);
    EXPECT_DOUBLE_EQ(hi.z, 1);
}

TEST(Transform, DegenerateInputIsRejectedNotNaN) {
    EXPECT_THROW(lookAt(Vec3d(0, 0, 5), Vec3d(0, 0, 0), Vec3d(0, 0, 1)), Error);   // up parallel to gaze
    EXPECT_THROW(lookAt(Vec3d(0, 0, 5), Vec3d(0, 0, 0), Vec3d(0, 0, 0)), Error);   // zero up
    EXPECT_THROW(lookAt(Vec3d(1, 1, 1), Vec3d(1, 1, 1), Vec3d(0, 1, 0)), Error);   // eye == target
    EXPECT_THROW(rotate(30.0, Vec3d(0, 0, 0)), Error);                              // zero-length axis
    EXPECT_THROW(perspective(45.0, 1.0, 0.0, 10.0), Error);                         // near == 0
    EXPECT_THROW(perspective(45.0, 1.0, -1.0, 10.0), Error);                        // near < 0
    EXPECT_THROW(perspective(45.0, 1.0, 1.0, 1.0), Error);                          // near == far
    EXPECT_THROW(perspective(0.0, 1.0, 1.0, 10.0), Error);                          // fovy 0
    EXPECT_THROW(perspective(180.0, 1.0, 1.0, 10.0), Error);                        // fovy 180
    EXPECT_THROW(perspective(45.0, 0.0, 1.0, 10.0), Error);                         // aspect 0
    EXPECT_THROW(orthographic(1.0, 1.0, -1.0, 1.0, 0.1, 10.0), Error);              // l == r
    EXPECT_THROW(orthographic(-1.0, 1.0, -1.0, 1.0, 2.0, 2.0), Error);              // near == far
    EXPECT_THROW(frustum(-1.0, 1.0, -1.0, 1.0, 0.0, 10.0), Error);
    EXPECT_THROW(translate(Vec3d(std::nan(""), 0, 0)), Error);
    EXPECT_THROW(viewport(0.0, 10.0), Error);
    try {
        lookAt(Vec3d(0, 5, 0), Vec3d(0, 0, 0), Vec3d(0, 1, 0));
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("parallel"), std::string::npos) << e.what();
    }
}

TEST(Transform, FloatAndDoubleAgree) {
    const Mat4 mf = perspective(45.0f, 1.5f, 0.1f, 100.0f) * lookAt(Vec3(1, 2, 3), Vec3(0, 0, 0), Vec3(0, 1, 0));
    const Mat4d md = perspective(45.0, 1.5, 0.1, 100.0) * lookAt(Vec3d(1, 2, 3), Vec3d(0, 0, 0), Vec3d(0, 1, 0));
    expectNear(Mat4d(mf), md, 1e-5);
}
