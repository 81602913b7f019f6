// Normal, bump, occlusion and emissive maps (see surface_maps.h).
#include "prism/shading/surface_maps.h"

#include <cmath>
#include <string>

#include "prism/util/error.h"

namespace prism {

namespace {

Vec3 unitOr(const Vec3& v, const Vec3& fallback) {
    const float l = length(v);
    return l > 0.0f && std::isfinite(l) ? v / l : fallback;
}

/// The normal map's normal in the point's tangent frame.
Vec3 normalMapped(const Material& m, const TextureMap& map, const SurfaceFrame& f, const MapLookup& at) {
    const Vec3 n = f.normal;
    const Vec4 texel = sample(map, at.uv, at.duvdx, at.duvdy);
    const Vec3 local = unitOr(Vec3(texel.x * 2.0f - 1.0f, texel.y * 2.0f - 1.0f, texel.z * 2.0f - 1.0f) *
                                  Vec3(m.normalScale, m.normalScale, 1.0f),
                              Vec3(0, 0, 1));
    // Gram-Schmidt: the tangent made orthogonal to the interpolated normal.
    const Vec3 t = f.tangent.xyz();
    const Vec3 tangent = unitOr(t - n * dot(n, t), Vec3(0, 0, 0));
    if (tangent == Vec3(0, 0, 0)) return n;
    const Vec3 bitangent = cross(n, tangent) * (f.tangent.w < 0.0f ? -1.0f : 1.0f);
    return unitOr(tangent * local.x + bitangent * local.y + n * local.z, n);
}

/// The bump map's normal: the displaced surface's, from central differences of the heights.
Vec3 bumpMapped(const Material& m, const TextureMap& map, const SurfaceFrame& f, const MapLookup& at) {
    const Vec3 n = f.normal;
    if (!map.texture || map.texture->empty()) return n;
    const Texture& tex = *map.texture;
    auto h = [&](float s, float t) { return sampleLevel(tex, map.sampler, {s, t}, 0, true).x; };
    const float ds = 1.0f / float(tex.width()), dt = 1.0f / float(tex.height());
    const float hs = (h(at.uv.x + ds, at.uv.y) - h(at.uv.x - ds, at.uv.y)) / (2.0f * ds);
    const float ht = (h(at.uv.x, at.uv.y + dt) - h(at.uv.x, at.uv.y - dt)) / (2.0f * dt);
    const Vec3 ps = f.dpds - n * dot(n, f.dpds), pt = f.dpdt - n * dot(n, f.dpdt);
    const Vec3 c = cross(ps, pt);
    if (!(length(c) > 0.0f)) return n;
    const float k = m.bumpScale;
    const Vec3 displaced = c + cross(ps, n) * (k * ht) + cross(n, pt) * (k * hs);
    return unitOr(dot(c, n) < 0.0f ? -displaced : displaced, n);
}

}  // namespace

Vec3 perturbedNormal(const Material& m, std::span<const TextureMap> textures, const SurfaceFrame& frame,
                     const MapLookup& at) {
    if (const TextureMap* map = mapAt(textures, m.normalTexture)) return normalMapped(m, *map, frame, at);
    if (const TextureMap* map = mapAt(textures, m.bumpTexture)) return bumpMapped(m, *map, frame, at);
    return frame.normal;
}

void applyOcclusion(const Material& m, std::span<const TextureMap> textures, const MapLookup& at,
                    SurfaceColors& colors) {
    if (const TextureMap* map = mapAt(textures, m.occlusionTexture)) {
        const float r = sample(*map, at.uv, at.duvdx, at.duvdy).x;
        colors.ambient = colors.ambient * (1.0f + m.occlusionStrength * (r - 1.0f));
    }
}

Vec3 textureEmission(const Material& m, std::span<const TextureMap> textures, const MapLookup& at) {
    const TextureMap* map = mapAt(textures, m.emissiveTexture);
    return map ? m.emission * sample(*map, at.uv, at.duvdx, at.duvdy).xyz() : Vec3(0, 0, 0);
}

void checkMaterialMaps(const Material& m, std::size_t count) {
    auto check = [&](int index, const char* what) {
        if (index >= 0 && std::size_t(index) >= count)
            throw Error(std::string("a material's ") + what + " is texture " + std::to_string(index) + " but the scene has " +
                        std::to_string(count));
    };
    check(m.texture, "texture");
    check(m.normalTexture, "normal map");
    check(m.bumpTexture, "bump map");
    check(m.emissiveTexture, "emissive texture");
    check(m.occlusionTexture, "occlusion texture");
}

}  // namespace prism
