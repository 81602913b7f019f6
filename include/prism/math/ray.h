// prism/math/ray.h -- rays and axis-aligned boxes.
#pragma once

#include <limits>

#include "prism/math/vec.h"

namespace prism {

/// The points o + t d for t in [tMin, tMax].
struct Ray {
    Vec3 origin;
    Vec3 dir;
    float tMin = 0.0f;
    float tMax = std::numeric_limits<float>::infinity();
    Vec3 at(float t) const { return origin + dir * t; }
};

/// An axis-aligned bounding box; empty (min > max) by default.
struct Aabb {
    Vec3 lo{std::numeric_limits<float>::infinity()};
    Vec3 hi{-std::numeric_limits<float>::infinity()};

    bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    void extend(const Vec3& p) { lo = min(lo, p); hi = max(hi, p); }
    void extend(const Aabb& b) { lo = min(lo, b.lo); hi = max(hi, b.hi); }
    Vec3 center() const { return (lo + hi) * 0.5f; }
    Vec3 diagonal() const { return hi - lo; }
    float surfaceArea() const {
        if (empty()) return 0.0f;
        const Vec3 d = diagonal();
        return 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
    }
    /// The axis (0, 1, 2) along which the box is longest.
    int longestAxis() const {
        const Vec3 d = diagonal();
        return d.x >= d.y && d.x >= d.z ? 0 : (d.y >= d.z ? 1 : 2);
    }
    bool contains(const Vec3& p) const {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
    }
};

}  // namespace prism
