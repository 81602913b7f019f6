// src/geometry/normals.cpp -- vertex normals by area- or angle-weighted averaging, and --fit.
#include "prism/geometry/normals.h"

#include <algorithm>
#include <cmath>

#include "geometry/normals_weld.h"
#include "prism/math/transform.h"
#include "prism/util/error.h"

namespace prism {

Vec3 faceNormal(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3d n = cross(Vec3d(b) - Vec3d(a), Vec3d(c) - Vec3d(a));
    const double len = length(n);
    if (!(len > 0) || !std::isfinite(len)) return {0, 0, 0};
    return Vec3(n / len);
}

namespace {

/// The angle at corner p between the edges to q and r, in [0, pi]; 0 if an edge has no length.
double cornerAngle(const Vec3d& p, const Vec3d& q, const Vec3d& r) {
    const Vec3d e1 = q - p, e2 = r - p;
    // atan2(|e1 x e2|, e1 . e2) is accurate for small and for nearly straight angles alike.
    const double s = length(cross(e1, e2)), c = dot(e1, e2);
    return s == 0 && c == 0 ? 0.0 : std::atan2(s, c);
}

/// A corner's weight in its vertex's sum (`len` = |(b - a) x (c - a)| of the triangle).
double cornerWeight(NormalWeighting weighting, double len, const Vec3d p[3], int k) {
    return weighting == NormalWeighting::Area ? 0.5 * len : cornerAngle(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
}

/// Whether a summed normal of length `len` is too short (relative to the total weight) to give
/// a direction, so the fallback is taken.
bool sumVanishes(double len, double totalWeight) {
    return !(std::isfinite(len) && len > 1e-9 * totalWeight && len > 0);
}

}  // namespace

void addToNormalSums(const Vec3 corners[3], NormalWeighting weighting, NormalSum* const sums[3]) {
    const Vec3d p[3] = {Vec3d(corners[0]), Vec3d(corners[1]), Vec3d(corners[2])};
    const Vec3d c = cross(p[1] - p[0], p[2] - p[0]);  // |c| = twice the area
    const double len = length(c);
    if (!(len > 0) || !std::isfinite(len)) return;  // zero-area faces contribute nothing
    const Vec3d unit = c / len;
    for (int k = 0; k < 3; ++k) {
        if (!sums[k]) continue;
        const double w = cornerWeight(weighting, len, p, k);
        sums[k]->sum += unit * w;
        sums[k]->weight += w;
        if (sums[k]->fallback == Vec3{0, 0, 0}) sums[k]->fallback = Vec3(unit);
    }
}

Vec3 normalOfSum(const NormalSum& s) {
    const double len = length(s.sum);
    if (!sumVanishes(len, s.weight)) return Vec3(s.sum / len);
    return s.fallback == Vec3{0, 0, 0} ? Vec3{0, 0, 1} : s.fallback;
}

void computeVertexNormals(Mesh& mesh, NormalWeighting weighting, bool weldByPosition) {
    const std::size_t n = mesh.positions.size();
    // Group vertices that share a position (or each on its own without welding).
    // (The large arrays below on huge pages: reserved and advised before they are written.)
    std::vector<std::uint32_t> group;
    reserveAdvised(group, n);
    group.resize(n);
    std::size_t groups = 0;
    if (weldByPosition) {
        weld::PositionMap map;
        map.reserve(n);
        for (std::size_t i = 0; i < n; ++i) {
            const auto [id, inserted] = map.try_emplace(weld::PositionKey(mesh.positions[i]), std::uint32_t(groups));
            if (inserted) ++groups;
            group[i] = id;
        }
    } else {
        for (std::size_t i = 0; i < n; ++i) group[i] = std::uint32_t(i);
        groups = n;
    }

    // Accumulate the weighted face normals of every triangle into its corners' groups (double,
    // so the sum of many small faces keeps its precision).
    std::vector<NormalSum> sums;
    reserveAdvised(sums, groups);
    sums.resize(groups);
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t ids[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
        if (ids[0] >= n || ids[1] >= n || ids[2] >= n) continue;  // not ours to judge: skip
        const Vec3 corners[3] = {mesh.positions[ids[0]], mesh.positions[ids[1]], mesh.positions[ids[2]]};
        NormalSum* const at[3] = {&sums[group[ids[0]]], &sums[group[ids[1]]], &sums[group[ids[2]]]};
        addToNormalSums(corners, weighting, at);
    }

    // Normalise; a (near) zero sum -- opposite faces cancel, or no faces at all -- takes the
    // fallback. "Near" is relative to the total weight, so rounding noise never picks a direction.
    std::vector<Vec3> result;
    reserveAdvised(result, groups);
    result.resize(groups);
    for (std::size_t g = 0; g < groups; ++g) result[g] = normalOfSum(sums[g]);
    reserveAdvised(mesh.normals, n);
    mesh.normals.resize(n);
    for (std::size_t i = 0; i < n; ++i) mesh.normals[i] = result[group[i]];
}

VertexNormalExplanation explainVertexNormal(const Mesh& mesh, std::uint32_t vertex, NormalWeighting weighting,
                                            bool weldByPosition) {
    const std::size_t n = mesh.positions.size();
    if (vertex >= n)
        throw Error("vertex " + std::to_string(vertex) + " does not exist: the mesh has " + std::to_string(n) +
                    " vertices (0.." + std::to_string(n == 0 ? 0 : n - 1) + ")");
    VertexNormalExplanation e;
    std::vector<char> member(n, 0);
    const weld::PositionKey key(mesh.positions[vertex]);
    e.welded.push_back(vertex);
    member[vertex] = 1;
    if (weldByPosition)
        for (std::size_t i = 0; i < n; ++i)
            if (i != vertex && weld::PositionKey(mesh.positions[i]) == key) {
                e.welded.push_back(std::uint32_t(i));
                member[i] = 1;
            }
    // The same loop as computeVertexNormals, restricted to the corners in this vertex's group.
    Vec3 fallback{0, 0, 0};
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t ids[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
        if (ids[0] >= n || ids[1] >= n || ids[2] >= n) continue;
        const Vec3d p[3] = {Vec3d(mesh.positions[ids[0]]), Vec3d(mesh.positions[ids[1]]), Vec3d(mesh.positions[ids[2]])};
        const Vec3d c = cross(p[1] - p[0], p[2] - p[0]);
        const double len = length(c);
        const bool degenerate = !(len > 0) || !std::isfinite(len);
        for (int k = 0; k < 3; ++k) {
            if (!member[ids[k]]) continue;
            VertexNormalTerm term;
            term.triangle = t / 3;
            for (int q = 0; q < 3; ++q) term.corners[q] = ids[q];
            term.corner = k;
            term.area = degenerate ? 0.0 : 0.5 * len;
            term.angle = cornerAngle(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            if (!degenerate) {
                term.faceNormal = c / len;
                term.weight = cornerWeight(weighting, len, p, k);
                e.sum += term.faceNormal * term.weight;
                e.totalWeight += term.weight;
                if (fallback == Vec3{0, 0, 0}) fallback = Vec3(term.faceNormal);
            }
            e.terms.push_back(term);
        }
    }
    const double len = length(e.sum);
    e.fallback = sumVanishes(len, e.totalWeight);
    if (!e.fallback) e.normal = Vec3(e.sum / len);
    else e.normal = fallback == Vec3{0, 0, 0} ? Vec3{0, 0, 1} : fallback;
    return e;
}

Mat4 fitTransform(const Aabb& box) {
    if (box.empty() || !isFinite(box.lo) || !isFinite(box.hi)) return Mat4{};
    const Vec3 d = box.diagonal();
    const float extent = maxComponent(d);
    const Mat4 toOrigin = translate(-box.center());
    if (!(extent > 0)) return toOrigin;
    return scale(Vec3(2.0f / extent)) * toOrigin;
}

}  // namespace prism
