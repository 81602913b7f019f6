// Curves at render time: each SceneCurve is flattened with the frame's own projection, so the
// number of segments follows the curve's size on screen (docs/ALGORITHMS.md section 10), and
// expanded into the strokes that teach it: the control polygon, the curve, the construction of
// one point.
#include <algorithm>
#include <string>

#include "prism/geometry/bezier.h"
#include "prism/geometry/bspline.h"
#include "prism/geometry/flatten.h"
#include "prism/raster/pipeline.h"
#include "prism/util/error.h"

namespace prism::raster {

namespace {

/// Distinct, saturated colours that read on dark and light backgrounds.
constexpr float kPalette[][3] = {
    {1.00f, 0.25f, 0.30f},  // C(u)
    {1.00f, 0.62f, 0.15f},  // level 1: orange
    {0.35f, 0.85f, 0.35f},  // level 2: green
    {0.30f, 0.65f, 1.00f},  // level 3: blue
    {0.85f, 0.45f, 1.00f},  // level 4: violet
    {1.00f, 0.90f, 0.25f},  // level 5: yellow
    {0.30f, 0.95f, 0.90f},  // level 6: cyan
};
constexpr int kPaletteLevels = int(std::size(kPalette)) - 1;

Stroke stroke(std::vector<Vec3> points, const Vec3& color, float width, const LineStyle& style) {
    Stroke s;
    s.points = std::move(points);
    s.color = color;
    s.width = width;
    s.style = style;
    return s;
}

/// The construction levels, level 0 (the control points that act) first, in world space.
std::vector<std::vector<Vec3d>> constructionLevels(const SceneCurve& c, double u) {
    std::vector<std::vector<Vec3d>> levels;
    switch (c.kind) {
        case SceneCurve::Kind::Bezier:
            return deCasteljauPyramid(c.points, std::clamp(u, 0.0, 1.0));
        case SceneCurve::Kind::Rational: {
            // de Casteljau on the homogeneous points (w P, w); each point divided by its w is
            // the point of the rational construction.
            for (const auto& level : deCasteljauPyramid(homogeneous(c.points, c.weights), std::clamp(u, 0.0, 1.0))) {
                std::vector<Vec3d> pts;
                for (const Vec4d& h : level) pts.push_back(h.xyz() / h.w);
                levels.push_back(std::move(pts));
            }
            return levels;
        }
        case SceneCurve::Kind::BSpline: {
            BSpline<Vec3d> b{c.degree, c.knots, c.points};
            const auto [lo, hi] = b.domain();
            return deBoorSteps(b, std::clamp(u, lo, hi)).levels;
        }
    }
    return levels;
}

}  // namespace

Vec3 constructionLevelColor(int level) {
    const float* c = kPalette[level <= 0 ? 0 : 1 + (level - 1) % kPaletteLevels];
    return {c[0], c[1], c[2]};
}

std::vector<Stroke> curveStrokes(const SceneCurve& c, const Mat4& viewProjection, int width, int height,
                                 const Vec3& background) {
    // Validate first, so the overlays never see a bad curve.
    const std::size_t n = c.points.size();
    if (n < 2) throw Error("curve: needs at least 2 control points, got " + std::to_string(n));
    if (c.kind == SceneCurve::Kind::Rational) {
        if (c.weights.size() != n)
            throw Error("curve: a rational curve needs one weight per control point (" + std::to_string(n) +
                        "), got " + std::to_string(c.weights.size()));
        for (double w : c.weights)
            if (!(w > 0)) throw Error("curve: rational weights must be > 0");
    }
    if (c.kind == SceneCurve::Kind::BSpline) validateKnots(c.knots, n, c.degree);

    // Wholly behind the near plane: so are the curve and every construction point (they lie in
    // the control points' convex hull), and a curve behind the eye would flatten to the depth
    // limit for nothing.
    bool behind = true;
    for (const Vec3d& p : c.points) {
        const Vec4 q = viewProjection * Vec4(Vec3(p), 1.0f);
        behind = behind && q.z < -q.w;
    }
    if (behind) return {};

    FlattenOptions fo;
    fo.tolerancePx = c.tolerancePx;
    fo.maxDepth = 12;  // a curve crossing the eye plane stops at 4096 segments per Bezier piece
    const PixelProjection project = projectionFromMatrix(viewProjection, width, height);
    std::vector<Vec3> curve;
    switch (c.kind) {
        case SceneCurve::Kind::Bezier: curve = flatten(c.points, project, fo); break;
        case SceneCurve::Kind::Rational: curve = toFloat(flattenRationalBezier(c.points, c.weights, project, fo)); break;
        case SceneCurve::Kind::BSpline: curve = flatten(BSpline<Vec3d>{c.degree, c.knots, c.points}, project, fo); break;
    }

    const bool construction = c.constructionU.has_value();
    LineStyle main;
    main.antialiased = c.antialiased;
    LineStyle overlay = main;
    overlay.depthWrite = false;
    overlay.depthBias = kOverlayDepthBias;
    LineStyle markers = overlay;
    markers.marker = true;
    const float w = c.width;
    const float thin = std::max(1.0f, 0.5f * w);
    const float dot = std::max(3.0f, w + 2.0f);

    std::vector<Stroke> out;
    // The control polygon under the curve, its points over it: the curve's colour halfway to
    // the background.
    const bool polygon = c.showControlPolygon || construction;
    const Vec3 dim = lerp(c.color, background, 0.45f);
    if (polygon) out.push_back(stroke(controlPolygon(c.points), dim, thin, overlay));
    out.push_back(stroke(std::move(curve), c.color, w, main));
    if (polygon) out.push_back(stroke(controlPolygon(c.points), dim, dot, markers));
    if (construction) {
        const auto levels = constructionLevels(c, *c.constructionU);
        // Level 0 is the control polygon (drawn above); levels 1 .. last - 1 join the
        // interpolated points; the last level is the single point C(u).
        for (std::size_t r = 1; r + 1 < levels.size(); ++r) {
            const Vec3 color = constructionLevelColor(int(r));
            out.push_back(stroke(toFloat(levels[r]), color, thin, overlay));
            out.push_back(stroke(toFloat(levels[r]), color, std::max(3.0f, w + 1.0f), markers));
        }
        out.push_back(stroke(toFloat(levels.back()), constructionLevelColor(0), dot + 2.0f, markers));
    }
    return out;
}

}  // namespace prism::raster
