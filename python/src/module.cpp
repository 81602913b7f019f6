// The _prism extension module: the Python types of `import prism` over the C++ library.
//
// This file only translates: numpy arrays and Python values in, the library's Scene, Camera,
// Light, Material and Texture out, its renderers called (with the GIL released), its
// framebuffers copied into fresh numpy arrays. Validation messages for Python's own inputs
// (shapes, dtypes) are written here; everything the library checks keeps the library's message.
// The Python layer (python/prism/__init__.py) adds the docstrings users read and the pure-Python
// helpers.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include <unistd.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif
#include <string>
#include <vector>

#include "prism/explain/curve.h"
#include "prism/explain/normals.h"
#include "prism/explain/pixel.h"
#include "prism/explain/point.h"
#include "prism/explain/ray.h"
#include "prism/explain/shadow.h"
#include "prism/explain/texture.h"
#include "prism/math/chain.h"
#include "prism/prism.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/accel.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/intrinsics.h"
#include "prism/scene/primitive_ids.h"
#include "prism/scene/texturing.h"
#include "prism/scene/transform_expr.h"
#include "prism/shading/texture.h"
#include "prism/util/parallel.h"

namespace py = pybind11;
using namespace prism;

namespace {

// ---- errors ------------------------------------------------------------------------------------

/// Raises OSError(errno, message, path): Python picks the subclass (FileNotFoundError...).
[[noreturn]] void raiseOsError(int err, const std::string& message, const std::string& path) {
    PyErr_SetObject(PyExc_OSError, py::make_tuple(err, message, path).ptr());
    throw py::error_already_set();
}

/// Fails with OSError before a reader runs when `path` cannot be opened for reading.
void requireReadable(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) raiseOsError(EISDIR, path + ": is a folder, not a file", path);
    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        const int err = errno ? errno : ENOENT;
        raiseOsError(err, path + ": cannot open (" + std::strerror(err) + ")", path);
    }
}

/// Runs a library call that writes `path`: its prism::Error becomes OSError.
template <typename F>
void writing(const std::string& path, F&& write) {
    try {
        write();
    } catch (const Error& e) {
        raiseOsError(EIO, e.what(), path);
    }
}

// ---- reading Python values -----------------------------------------------------------------------

std::string dtypeName(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

std::string shapeText(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

/// `value` as an ndarray (lists and tuples converted; numpy arrays taken as they are).
py::array asArray(const py::handle& value) {
    return py::reinterpret_borrow<py::array>(py::module_::import("numpy").attr("asarray")(value));
}

bool isFloat(const py::array& a) { return a.dtype().kind() == 'f'; }
bool isInteger(const py::array& a) { return a.dtype().kind() == 'i' || a.dtype().kind() == 'u'; }

/// A float array of shape (N, cols) (cols in `allowed`) as float64, C order; ValueError otherwise.
py::array_t<double, py::array::c_style | py::array::forcecast> floatRows(const py::handle& value, const char* name,
                                                                        std::initializer_list<py::ssize_t> allowed,
                                                                        bool allowUint8 = false) {
    const py::array a = asArray(value);
    std::string want;
    bool colsOk = false;
    for (py::ssize_t c : allowed) {
        want += (want.empty() ? "" : " or ") + std::to_string(c);
        colsOk = colsOk || (a.ndim() == 2 && a.shape(1) == c);
    }
    if (!colsOk) throw py::value_error(std::string(name) + ": expected shape (N, " + want + "), got " + shapeText(a));
    if (!isFloat(a) && !(allowUint8 && a.dtype().is(py::dtype::of<std::uint8_t>())))
        throw py::value_error(std::string(name) + ": expected a float32 or float64 array" +
                              (allowUint8 ? " (or uint8)" : "") + ", got dtype " + dtypeName(a));
    return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

/// An (N, 2) or (N, 3) array of numbers (floats or integers) as float64.
py::array_t<double, py::array::c_style | py::array::forcecast> floatRowsOrInts(const py::handle& value, const char* name) {
    const py::array a = asArray(value);
    if (a.ndim() != 2 || (a.shape(1) != 2 && a.shape(1) != 3))
        throw py::value_error(std::string(name) + ": expected shape (N, 2) or (N, 3), got " + shapeText(a));
    if (!isFloat(a) && !isInteger(a)) throw py::value_error(std::string(name) + ": expected numbers, got dtype " + dtypeName(a));
    return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

/// A tuple of n finite numbers (a colour, a point, a direction).
template <int N>
std::array<double, N> numbers(const py::handle& value, const char* name) {
    const py::array_t<double, py::array::c_style | py::array::forcecast> a = [&] {
        try {
            return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(asArray(value));
        } catch (const py::error_already_set& e) {
            // Only a value numpy cannot take is the caller's mistake; anything else (numpy
            // missing: ImportError) is raised as it is.
            if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
            throw py::value_error(std::string(name) + ": expected " + std::to_string(N) + " numbers");
        }
    }();
    if (!a || a.ndim() != 1 || a.shape(0) != N)
        throw py::value_error(std::string(name) + ": expected " + std::to_string(N) + " numbers, got " +
                              (a ? shapeText(a) : std::string("something else")));
    std::array<double, N> out{};
    for (int i = 0; i < N; ++i) {
        out[std::size_t(i)] = a.at(i);
        if (!std::isfinite(out[std::size_t(i)]))
            throw py::value_error(std::string(name) + ": component " + std::to_string(i) + " is not finite");
    }
    return out;
}

Vec3 vec3(const py::handle& value, const char* name) {
    const auto v = numbers<3>(value, name);
    return {float(v[0]), float(v[1]), float(v[2])};
}

/// A colour: three numbers >= 0 (the CLI: "colour components must be >= 0").
Vec3 color3(const py::handle& value, const char* name) {
    const Vec3 c = vec3(value, name);
    if (c.x < 0 || c.y < 0 || c.z < 0) throw py::value_error(std::string(name) + ": colour components must be >= 0");
    return c;
}

/// A 4x4 matrix of finite numbers (row-major, as numpy prints it).
Mat4d matrix4(const py::handle& value, const char* name) {
    const py::array a = asArray(value);
    if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
        throw py::value_error(std::string(name) + ": expected a 4x4 matrix, got shape " + shapeText(a));
    if (!isFloat(a) && !isInteger(a))
        throw py::value_error(std::string(name) + ": expected numbers, got dtype " + dtypeName(a));
    const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    Mat4d m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            m(r, c) = d.at(r, c);
            if (!std::isfinite(m(r, c)))
                throw py::value_error(std::string(name) + "[" + std::to_string(r) + "][" + std::to_string(c) +
                                      "] is not finite");
        }
    return m;
}

Mat3d matrix3(const py::handle& value, const char* name) {
    const py::array a = asArray(value);
    if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3)
        throw py::value_error(std::string(name) + ": expected a 3x3 matrix, got shape " + shapeText(a));
    if (!isFloat(a) && !isInteger(a))
        throw py::value_error(std::string(name) + ": expected numbers, got dtype " + dtypeName(a));
    const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    Mat3d m;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m(r, c) = d.at(r, c);
    return m;
}

Mat4 toFloat(const Mat4d& m) {
    Mat4 f;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) f(r, c) = float(m(r, c));
    return f;
}

int sizeValue(int v, const char* name, int lo, int hi) {
    if (v < lo || v > hi)
        throw py::value_error(std::string(name) + ": " + std::to_string(v) + " is out of range [" + std::to_string(lo) +
                              ", " + std::to_string(hi) + "]");
    return v;
}

ShadeMode shadeOf(const std::string& v) {
    if (v == "flat") return ShadeMode::Flat;
    if (v == "gouraud") return ShadeMode::Gouraud;
    if (v == "phong") return ShadeMode::Phong;
    throw py::value_error("shade: '" + v + "' is not one of flat, gouraud, phong");
}
CullMode cullOf(const std::string& v) {
    if (v == "back") return CullMode::Back;
    if (v == "front") return CullMode::Front;
    if (v == "none") return CullMode::None;
    throw py::value_error("cull: '" + v + "' is not one of back, front, none");
}
RendererKind rendererOf(const std::string& v) {
    if (v == "raster") return RendererKind::Raster;
    if (v == "raycast") return RendererKind::Raycast;
    throw py::value_error("renderer: '" + v + "' is not one of raster, raycast");
}

// ---- textures and materials ----------------------------------------------------------------------

struct PyTexture {
    std::shared_ptr<const Texture> texture;
    Sampler sampler;
    int width = 0, height = 0;
};

/// An image array (H, W), (H, W, 3) or (H, W, 4), uint8 or float in [0, 1], row 0 at the top.
Image8 imageOf(const py::handle& value, const char* name) {
    const py::array a = asArray(value);
    if (a.ndim() != 2 && !(a.ndim() == 3 && (a.shape(2) == 1 || a.shape(2) == 3 || a.shape(2) == 4)))
        throw py::value_error(std::string(name) + ": expected shape (H, W), (H, W, 3) or (H, W, 4), got " + shapeText(a));
    if (a.shape(0) < 1 || a.shape(1) < 1) throw py::value_error(std::string(name) + ": the image is empty " + shapeText(a));
    if (a.shape(0) > kMaxTextureSize || a.shape(1) > kMaxTextureSize)
        throw py::value_error(std::string(name) + ": the image is larger than " + std::to_string(kMaxTextureSize) +
                              " texels on a side");
    const bool u8 = a.dtype().is(py::dtype::of<std::uint8_t>());
    if (!u8 && !isFloat(a))
        throw py::value_error(std::string(name) + ": expected uint8 (0-255) or float (0-1) values, got dtype " +
                              dtypeName(a));
    const int h = int(a.shape(0)), w = int(a.shape(1)), ch = a.ndim() == 2 ? 1 : int(a.shape(2));
    Image8 img;
    img.width = w;
    img.height = h;
    img.pixels.resize(std::size_t(w) * std::size_t(h));
    auto channelAt = [&](const auto& view, std::size_t i, int c) -> std::uint8_t {
        const double v = double(view[i * std::size_t(ch) + std::size_t(c)]);
        if (u8) return std::uint8_t(v);
        if (!(v >= 0 && v <= 1))
            throw py::value_error(std::string(name) + ": float values must be in [0, 1] (pixel " +
                                  std::to_string(i % std::size_t(w)) + ", row " + std::to_string(i / std::size_t(w)) + ")");
        return std::uint8_t(std::lround(v * 255.0));
    };
    auto fill = [&](const auto& arr) {
        const auto* data = arr.data();
        for (std::size_t i = 0; i < img.pixels.size(); ++i) {
            const std::uint8_t r = channelAt(data, i, 0);
            const std::uint8_t g = ch >= 3 ? channelAt(data, i, 1) : r;
            const std::uint8_t b = ch >= 3 ? channelAt(data, i, 2) : r;
            const std::uint8_t al = ch == 4 ? channelAt(data, i, 3) : 255;
            img.pixels[i] = packRgba8(r, g, b, al);
        }
    };
    if (u8) fill(py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(a));
    else fill(py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a));
    return img;
}

PyTexture newTexture(const py::handle& array, const std::string& wrap, const std::string& filter) {
    PyTexture t;
    const Image8 img = imageOf(array, "Texture");
    t.texture = std::make_shared<const Texture>(Texture::fromImage(img));
    t.width = img.width;
    t.height = img.height;
    const auto w = wrapFromName(wrap);
    if (!w) throw py::value_error("wrap: '" + wrap + "' is not one of " + std::string(wrapNames()));
    t.sampler.wrapS = t.sampler.wrapT = *w;
    // "trilinear" is the mipmap preset by its common name.
    const std::string preset = filter == "trilinear" ? "mipmap" : filter;
    if (!applyFilterPreset(preset, t.sampler))
        throw py::value_error("filter: '" + filter + "' is not one of trilinear, " + std::string(filterPresetNames()));
    return t;
}

struct PyMaterial {
    Material material;
    std::optional<PyTexture> texture;
    /// The maps beyond the base texture (prism/shading/surface_maps.h).
    std::optional<PyTexture> normalMap, bump, emissionTexture, occlusionTexture;
};

PyMaterial makeMaterial(const py::object& diffuse, const py::object& specular, double shininess, const py::object& ambient,
                        const py::object& emission, const std::optional<PyTexture>& texture, double reflectivity,
                        double transparency, double ior, double opacity, const std::optional<std::string>& alphaMode,
                        double alphaCutoff, const std::optional<PyTexture>& normalMap, double normalScale,
                        const std::optional<PyTexture>& bump, double bumpScale,
                        const std::optional<PyTexture>& emissionTexture, const std::optional<PyTexture>& occlusionTexture,
                        double occlusionStrength) {
    PyMaterial m;
    m.material.diffuse = color3(diffuse, "diffuse");
    m.material.specular = color3(specular, "specular");
    m.material.ambient = color3(ambient, "ambient");
    m.material.emission = color3(emission, "emission");
    if (!(shininess >= 0 && shininess <= 128)) throw py::value_error("shininess: must be in [0, 128] (as OpenGL)");
    m.material.shininess = float(shininess);
    if (!(reflectivity >= 0 && reflectivity <= 1)) throw py::value_error("reflectivity: must be in [0, 1]");
    if (!(transparency >= 0 && transparency <= 1)) throw py::value_error("transparency: must be in [0, 1]");
    if (!(ior > 0) || !std::isfinite(ior)) throw py::value_error("ior: must be > 0");
    m.material.reflectivity = float(reflectivity);
    m.material.transparency = float(transparency);
    m.material.ior = float(ior);
    // Alpha (prism/shading/blend.h), as prism render's --mat-opacity, --alpha-mode, --alpha-cutoff.
    if (!(opacity >= 0 && opacity <= 1)) throw py::value_error("opacity: must be in [0, 1]");
    if (!(alphaCutoff >= 0 && alphaCutoff <= 1)) throw py::value_error("alpha_cutoff: must be in [0, 1]");
    m.material.opacity = float(opacity);
    m.material.alphaCutoff = float(alphaCutoff);
    if (alphaMode) {
        const auto mode = alphaModeFromName(*alphaMode);
        if (!mode) throw py::value_error("alpha_mode: '" + *alphaMode + "' is not one of " + alphaModeNames());
        m.material.alphaMode = *mode;
    } else if (opacity < 1) {
        m.material.alphaMode = AlphaMode::Blend;
    }
    m.texture = texture;
    if (!std::isfinite(normalScale)) throw py::value_error("normal_scale: must be finite");
    if (!std::isfinite(bumpScale)) throw py::value_error("bump_scale: must be finite");
    if (!(occlusionStrength >= 0 && occlusionStrength <= 1)) throw py::value_error("occlusion_strength: must be in [0, 1]");
    m.material.normalScale = float(normalScale);
    m.material.bumpScale = float(bumpScale);
    m.material.occlusionStrength = float(occlusionStrength);
    m.normalMap = normalMap;
    m.bump = bump;
    m.emissionTexture = emissionTexture;
    m.occlusionTexture = occlusionTexture;
    return m;
}

// ---- lights and cameras --------------------------------------------------------------------------

struct PyLight {
    Light light;
};

struct PyCamera {
    Camera camera;
    /// A camera from intrinsics holds for this image size only.
    std::optional<std::pair<int, int>> size;
};

/// Library calls that validate their input: prism::Error becomes ValueError.
template <typename F>
auto validating(F&& f) {
    try {
        return f();
    } catch (const Error& e) {
        throw py::value_error(e.what());
    }
}

PyCamera lookAtCamera(const py::object& eye, const py::object& target, const py::object& up, double fovy, double near,
                      double far, const py::object& ortho) {
    PyCamera c;
    Camera& cam = c.camera;
    cam.eye = vec3(eye, "eye");
    cam.target = vec3(target, "target");
    cam.up = vec3(up, "up");
    if (!(fovy > 0 && fovy < 180)) throw py::value_error("fovy: must be in (0, 180) degrees");
    cam.fovy = float(fovy);
    cam.near = float(near);
    cam.far = float(far);
    if (!ortho.is_none()) {
        const double h = ortho.cast<double>();
        if (!(h > 0) || !std::isfinite(h)) throw py::value_error("ortho: HALF_HEIGHT must be > 0");
        cam.orthoHalfHeight = float(h);
    }
    validating([&] {
        (void)cam.view();
        (void)cam.projection(1.0f);
        return 0;
    });
    return c;
}

PyCamera intrinsicsCamera(const py::object& K, int width, int height, const py::object& pose, double near, double far,
                          const std::string& convention) {
    CameraAxes axes;
    if (convention == "opencv") axes = CameraAxes::OpenCv;
    else if (convention == "opengl") axes = CameraAxes::OpenGl;
    else throw py::value_error("convention: '" + convention + "' is not one of opencv, opengl");
    const Mat3d k = matrix3(K, "K");
    const Mat4d p = pose.is_none() ? Mat4d{} : matrix4(pose, "pose");
    PyCamera c;
    c.camera = validating([&] {
        return cameraFromIntrinsics(intrinsicsFromMatrix(k, width, height), p, axes, float(near), float(far));
    });
    validating([&] {
        (void)c.camera.view();
        (void)c.camera.projection(1.0f);
        return 0;
    });
    c.size = std::pair(width, height);
    return c;
}

// ---- scenes --------------------------------------------------------------------------------------

struct PyScene {
    Scene scene;
    /// What a loaded scene file asks for (shade, cull, samples, renderer...); defaults otherwise.
    RenderSettings settings;
    RendererKind renderer = RendererKind::Raster;
    /// The image size a camera from intrinsics set as scene.camera holds for.
    std::optional<std::pair<int, int>> cameraSize;
    /// The scene as the renderers last saw it, shared with them; null after any change, so a
    /// Renderer knows when its copy (and the ray caster's BVH) must be rebuilt.
    mutable std::shared_ptr<const Scene> frozen;

    void changed() { frozen.reset(); }
    std::shared_ptr<const Scene> snapshot() const {
        if (!frozen) frozen = std::make_shared<const Scene>(scene);
        return frozen;
    }
};

/// Changes the scene's fog with `edit`, refusing (ValueError) what prism render refuses (checkFog).
template <typename Edit>
void setFog(PyScene& s, Edit edit) {
    Fog f = s.scene.fog;
    edit(f);
    try {
        checkFog(f);
    } catch (const Error& e) {
        throw py::value_error(e.what());
    }
    s.scene.fog = f;
    s.changed();
}

/// Changes the scene's shadow-map settings with `edit`, refusing (ValueError) what prism render
/// refuses (checkShadowMapSettings).
template <typename Edit>
void setShadowMap(PyScene& s, Edit edit) {
    ShadowMapSettings m = s.settings.shadowMap;
    edit(m);
    try {
        checkShadowMapSettings(m);
    } catch (const Error& e) {
        throw py::value_error(e.what());
    }
    s.settings.shadowMap = m;
}

int addTextureMap(Scene& scene, const PyTexture& t) {
    TextureMap map;
    map.texture = t.texture;
    map.sampler = t.sampler;
    scene.textures.push_back(map);
    return int(scene.textures.size()) - 1;
}

/// Reads an (N, 3) float32 or float64 array row by row: float32 and float64 C-ordered arrays in
/// place (no float64 copy of float32 input), anything else converted as floatRows does. Calls
/// `size(N)` first, then `row(i, x, y, z)`. Returns N.
template <typename Size, typename Row>
py::ssize_t float3Rows(const py::handle& value, const char* name, Size&& size, Row&& row) {
    const py::array a = asArray(value);
    auto each = [&](const auto& arr) {
        const py::ssize_t count = arr.shape(0);
        size(count);
        const auto* d = arr.data();
        for (py::ssize_t i = 0; i < count; ++i) row(i, double(d[3 * i]), double(d[3 * i + 1]), double(d[3 * i + 2]));
        return count;
    };
    if (a.ndim() == 2 && a.shape(1) == 3 && a.dtype().is(py::dtype::of<float>()))
        return each(py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a));
    return each(floatRows(a, name, {3}));
}

int addMeshArrays(PyScene& ps, const py::object& vertices, const py::object& faces, const py::object& normals,
                  const py::object& uvs, const py::object& colors, const std::optional<PyMaterial>& material,
                  const py::object& transform, const std::optional<std::string>& shade) {
    Mesh mesh;
    const py::ssize_t n = float3Rows(vertices, "vertices", [&](py::ssize_t count) { mesh.positions.resize(std::size_t(count)); },
                                     [&](py::ssize_t i, double x, double y, double z) {
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
            throw py::value_error("vertices: row " + std::to_string(i) + " has a NaN or infinite coordinate");
        mesh.positions[std::size_t(i)] = Vec3{float(x), float(y), float(z)};
    });
    const py::array f = asArray(faces);
    if (f.ndim() != 2 || f.shape(1) != 3) throw py::value_error("faces: expected shape (M, 3), got " + shapeText(f));
    if (!isInteger(f) && !(f.size() == 0 && isFloat(f)))
        throw py::value_error("faces: expected an integer array (int32 or int64), got dtype " + dtypeName(f));
    auto readFaces = [&](const auto& fi) {
        const py::ssize_t m = fi.shape(0);
        mesh.indices.resize(std::size_t(m) * 3);
        const auto* d = fi.data();
        for (py::ssize_t i = 0; i < 3 * m; ++i) {
            const std::int64_t k = std::int64_t(d[i]);
            if (k < 0 || k >= n)
                throw py::value_error("faces: row " + std::to_string(i / 3) + " refers to vertex " + std::to_string(k) +
                                      ", but there are " + std::to_string(n) + " vertices (0 .. " +
                                      std::to_string(n - 1) + ")");
            mesh.indices[std::size_t(i)] = std::uint32_t(k);
        }
    };
    // int32 faces are read in place (no int64 copy); other integer types are converted.
    if (f.dtype().is(py::dtype::of<std::int32_t>()))
        readFaces(py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>::ensure(f));
    else
        readFaces(py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(f));
    auto sameCount = [&](const py::array& a, const char* name) {
        if (a.shape(0) != n)
            throw py::value_error(std::string(name) + ": " + std::to_string(a.shape(0)) + " rows for " + std::to_string(n) +
                                  " vertices");
    };
    if (!normals.is_none()) {
        float3Rows(normals, "normals", [&](py::ssize_t count) {
            if (count != n)
                throw py::value_error("normals: " + std::to_string(count) + " rows for " + std::to_string(n) + " vertices");
            mesh.normals.resize(std::size_t(n));
        }, [&](py::ssize_t i, double x, double y, double z) {
            const Vec3 nv{float(x), float(y), float(z)};
            if (!std::isfinite(nv.x) || !std::isfinite(nv.y) || !std::isfinite(nv.z))
                throw py::value_error("normals: row " + std::to_string(i) + " is not finite");
            mesh.normals[std::size_t(i)] = nv;
        });
    }
    if (!uvs.is_none()) {
        const auto a = floatRows(uvs, "uvs", {2});
        sameCount(a, "uvs");
        mesh.uvs.resize(std::size_t(n));
        for (py::ssize_t i = 0; i < n; ++i) {
            const Vec2 t(float(a.at(i, 0)), float(a.at(i, 1)));
            if (!std::isfinite(t.x) || !std::isfinite(t.y))
                throw py::value_error("uvs: row " + std::to_string(i) + " is not finite");
            mesh.uvs[std::size_t(i)] = t;
        }
    }
    if (!colors.is_none()) {
        const py::array raw = asArray(colors);
        const bool u8 = raw.dtype().is(py::dtype::of<std::uint8_t>());
        const auto a = floatRows(raw, "colors", {3, 4}, true);
        sameCount(a, "colors");
        mesh.colors.resize(std::size_t(n));
        const double scale = u8 ? 1.0 / 255.0 : 1.0;
        for (py::ssize_t i = 0; i < n; ++i) {
            const Vec3 c(float(a.at(i, 0) * scale), float(a.at(i, 1) * scale), float(a.at(i, 2) * scale));
            if (!(c.x >= 0 && c.x <= 1 && c.y >= 0 && c.y <= 1 && c.z >= 0 && c.z <= 1))
                throw py::value_error("colors: row " + std::to_string(i) + " is outside [0, 1]");
            mesh.colors[std::size_t(i)] = c;
        }
    }
    Mat4 model;
    if (!transform.is_none()) {
        const Mat4d t = matrix4(transform, "transform");
        validating([&] { return inverse(t); });  // a singular model matrix has no normal matrix
        model = toFloat(t);
    }
    std::optional<ShadeMode> shadeMode;
    if (shade) shadeMode = shadeOf(*shade);
    // Normals the mesh does not give are computed (area-weighted, as for mesh files).
    if (mesh.normals.empty() && !mesh.indices.empty()) computeVertexNormals(mesh);
    int materialIndex = 0;
    if (material) {
        Material mat = material->material;
        if (material->texture) mat.texture = addTextureMap(ps.scene, *material->texture);
        if (material->normalMap) mat.normalTexture = addTextureMap(ps.scene, *material->normalMap);
        if (material->bump) mat.bumpTexture = addTextureMap(ps.scene, *material->bump);
        if (material->emissionTexture) mat.emissiveTexture = addTextureMap(ps.scene, *material->emissionTexture);
        if (material->occlusionTexture) mat.occlusionTexture = addTextureMap(ps.scene, *material->occlusionTexture);
        // Normal and bump maps read a tangent frame: MikkTSpace's, from the uvs (tangents.h).
        if (mat.perturbsNormal() && !mesh.uvs.empty() && !mesh.normals.empty()) validating([&] { computeTangents(mesh); return 0; });
        materialIndex = addMaterial(ps.scene, mat);
    }
    MeshInstance& inst = addMesh(ps.scene, std::move(mesh), model, materialIndex);
    inst.shade = shadeMode;
    ps.changed();
    return int(ps.scene.meshes.size()) - 1;
}

std::shared_ptr<PyScene> loadPath(const std::string& path) {
    requireReadable(path);
    auto ps = std::make_shared<PyScene>();
    SceneFile file = validating([&] { return loadScene(path); });
    ps->scene = std::move(file.scene);
    ps->settings = file.settings;
    ps->renderer = file.renderer;
    return ps;
}

// ---- rendering -----------------------------------------------------------------------------------

enum Aov : unsigned {
    kColor = 1, kDepth = 2, kDistance = 4, kNormal = 8, kUv = 16, kTriangleId = 32, kObjectId = 64,
};
constexpr const char* kAovNames[] = {"color", "depth", "distance", "normal", "uv", "triangle_id", "object_id"};

unsigned aovMask(const py::object& aovs) {
    if (py::isinstance<py::str>(aovs))
        throw py::value_error("aovs: expected a sequence of names such as (\"color\", \"depth\"), got a string");
    unsigned mask = 0;
    for (const py::handle& h : aovs) {
        if (!py::isinstance<py::str>(h)) throw py::value_error("aovs: every entry must be a name (a str)");
        const std::string name = h.cast<std::string>();
        bool found = false;
        for (unsigned i = 0; i < 7; ++i)
            if (name == kAovNames[i]) {
                mask |= 1u << i;
                found = true;
            }
        if (!found)
            throw py::value_error("aovs: '" + name + "' is not one of color, depth, distance, normal, uv, triangle_id, object_id");
    }
    if (!mask) throw py::value_error("aovs: ask for at least one of color, depth, distance, normal, uv, triangle_id, object_id");
    return mask;
}

#if defined(__x86_64__)
/// RGBA -> RGB for four pixels a step with SSSE3's byte shuffle, storing 16 bytes of which the
/// last 4 the next step overwrites; stops while a store still ends inside the row (6 pixels
/// before its end). Returns the pixels done.
__attribute__((target("ssse3"))) std::size_t packRgbSsse3(const Rgba8* src, std::uint8_t* dst, std::size_t w) {
    const __m128i pick = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
    std::size_t x = 0;
    for (; x + 6 <= w; x += 4) {
        const __m128i px = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + x));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + 3 * x), _mm_shuffle_epi8(px, pick));
    }
    return x;
}
#endif

/// The pixels of a row that packRgbSsse3 packs where the CPU has SSSE3; 0 elsewhere.
std::size_t packRgbSimd(const Rgba8* src, std::uint8_t* dst, std::size_t w) {
#if defined(__x86_64__)
    if (__builtin_cpu_supports("ssse3")) return packRgbSsse3(src, dst, w);
#endif
    (void)src, (void)dst, (void)w;
    return 0;
}

/// Copies rows [y0, y1) of a bottom-row-first plane of `channels` values a pixel into `out`
/// (top row first).
template <typename T, typename U>
void flipRows(const std::vector<U>& plane, T* out, int width, int height, int channels, int y0, int y1) {
    static_assert(sizeof(U) == sizeof(T) * 1 || sizeof(U) % sizeof(T) == 0);
    const std::size_t row = std::size_t(width) * std::size_t(channels);
    const T* src = reinterpret_cast<const T*>(plane.data());
    for (int y = y0; y < y1; ++y)
        std::memcpy(out + std::size_t(height - 1 - y) * row, src + std::size_t(y) * row, row * sizeof(T));
}

class PyRenderer {
public:
    PyRenderer(int width, int height, int threads, int samples, std::size_t maxPixels)
        : width_(sizeValue(width, "width", 1, 16384)), height_(sizeValue(height, "height", 1, 16384)),
          samples_(samples) {
        if (threads < 0) throw py::value_error("threads: must be >= 0 (0: one per core)");
        if (threads > 256) throw py::value_error("threads: " + std::to_string(threads) + " is out of range [0, 256]");
        if (samples < 1 || samples > 64)
            throw py::value_error("samples: " + std::to_string(samples) + " is out of range [1, 64]");
        // The CLI's --max-pixels limit (its default 2^26), so a typo cannot ask for gigabytes.
        const std::size_t n = std::size_t(width_) * std::size_t(height_) * std::size_t(samples_);
        if (n > maxPixels)
            throw py::value_error(std::to_string(width_) + " x " + std::to_string(height_) + " pixels x " +
                                  std::to_string(samples_) + " samples = " + std::to_string(n) +
                                  " is over the limit of " + std::to_string(maxPixels) + " (max_pixels= raises it)");
        renderer_ = std::make_unique<Renderer>(RendererOptions{.threads = threads});
    }

    int width() const { return width_; }
    int height() const { return height_; }
    int threads() const { return renderer_->threads(); }
    int samples() const { return samples_; }
    /// The last frame's wall time in the renderer and in making its arrays (allocating and
    /// filling them), in milliseconds: what docs/PYTHON.md's "Fresh arrays" figure comes from.
    py::dict lastTimes() const {
        py::dict d;
        d["render_ms"] = lastRenderMs_;
        d["arrays_ms"] = lastArraysMs_;
        return d;
    }

    /// The arrays asked for, by name (the Python layer wraps them in prism.Output).
    py::dict render(const PyScene& ps, const std::optional<PyCamera>& camera, const std::optional<std::string>& shade,
                    const std::optional<std::string>& renderer, const py::object& aovs, const std::optional<std::string>& cull,
                    const std::optional<bool> shadows, const std::optional<int> bounces) {
        // Everything Python is read while the GIL is held.
        const unsigned mask = aovMask(aovs);
        RenderSettings s = ps.settings;
        s.width = width_;
        s.height = height_;
        s.samples = samples_;
        s.threads = 0;
        s.progress = nullptr;
        if (shade) s.shade = shadeOf(*shade);
        if (cull) s.cull = cullOf(*cull);
        if (shadows) s.shadows = *shadows;
        if (bounces) s.bounces = sizeValue(*bounces, "bounces", 0, 16);
        const RendererKind kind = renderer ? rendererOf(*renderer) : ps.renderer;
        s.wantDistance = (mask & (kDistance | kDepth)) != 0;
        s.wantNormal = (mask & kNormal) != 0;
        s.wantUv = (mask & kUv) != 0;
        s.wantTriangleId = (mask & (kTriangleId | kObjectId)) != 0;
        Camera cam = camera ? camera->camera : ps.scene.camera;
        const std::optional<std::pair<int, int>> size = camera ? camera->size : ps.cameraSize;
        if (size && (size->first != width_ || size->second != height_))
            throw py::value_error("camera: made from intrinsics for " + std::to_string(size->first) + " x " +
                                  std::to_string(size->second) + " pixels, but the renderer is " +
                                  std::to_string(width_) + " x " + std::to_string(height_));
        validating([&] {
            (void)cam.view();
            (void)cam.projection(float(width_) / float(height_));
            return 0;
        });
        const std::shared_ptr<const Scene> frozen = ps.snapshot();

        using Clock = std::chrono::steady_clock;
        const auto t0 = Clock::now();
        const py::ssize_t H = height_, W = width_;
        py::array_t<std::uint8_t> color;
        py::array_t<float> depth, distance, normal, uv;
        py::array_t<std::int32_t> triangleId, objectId;
        if (mask & kColor) color = py::array_t<std::uint8_t>({H, W, py::ssize_t(3)});
        if (mask & kDepth) depth = py::array_t<float>({H, W});
        if (mask & kDistance) distance = py::array_t<float>({H, W});
        if (mask & kNormal) normal = py::array_t<float>({H, W, py::ssize_t(3)});
        if (mask & kUv) uv = py::array_t<float>({H, W, py::ssize_t(2)});
        if (mask & kTriangleId) triangleId = py::array_t<std::int32_t>({H, W});
        if (mask & kObjectId) objectId = py::array_t<std::int32_t>({H, W});
        // Raw pointers taken now: the arrays are ours until returned, so filling them without the
        // GIL is safe.
        std::uint8_t* colorPtr = (mask & kColor) ? color.mutable_data() : nullptr;
        float* depthPtr = (mask & kDepth) ? depth.mutable_data() : nullptr;
        float* distancePtr = (mask & kDistance) ? distance.mutable_data() : nullptr;
        float* normalPtr = (mask & kNormal) ? normal.mutable_data() : nullptr;
        float* uvPtr = (mask & kUv) ? uv.mutable_data() : nullptr;
        std::int32_t* triPtr = (mask & kTriangleId) ? triangleId.mutable_data() : nullptr;
        std::int32_t* objPtr = (mask & kObjectId) ? objectId.mutable_data() : nullptr;

        {
            py::gil_scoped_release release;
            std::lock_guard lock(mutex_);
            const auto t1 = Clock::now();
            try {
                renderFrame(frozen, cam, s, kind);
            } catch (const Error& e) {
                py::gil_scoped_acquire acquire;
                throw py::value_error(e.what());
            }
            const auto t2 = Clock::now();
            const Framebuffer& fb = image_.framebuffer();
            if (objPtr) objectIds(*own_, fb.triangleId, scratchInt_);
            // The arrays are filled in bands of rows on the renderer's threads (idle now): each
            // band writes only its own rows, so the bytes do not depend on the split.
            const int bands = std::min(height_, 4 * renderer_->threads());
            renderer_->pool().parallelFor(bands, [&](int band, int) {
                const int y0 = int(std::int64_t(height_) * band / bands), y1 = int(std::int64_t(height_) * (band + 1) / bands);
                fillRows(fb, cam, y0, y1, colorPtr, depthPtr, distancePtr, normalPtr, uvPtr, triPtr, objPtr);
            });
            const auto t3 = Clock::now();
            lastRenderMs_ = std::chrono::duration<double, std::milli>(t2 - t1).count();
            lastArraysMs_ = std::chrono::duration<double, std::milli>((t1 - t0) + (t3 - t2)).count();
        }
        py::dict out;
        if (mask & kColor) out["color"] = color;
        if (mask & kDepth) out["depth"] = depth;
        if (mask & kDistance) out["distance"] = distance;
        if (mask & kNormal) out["normal"] = normal;
        if (mask & kUv) out["uv"] = uv;
        if (mask & kTriangleId) out["triangle_id"] = triangleId;
        if (mask & kObjectId) out["object_id"] = objectId;
        return out;
    }

private:
    /// Rows [y0, y1) of the framebuffer (bottom row first) into the arrays asked for (top row
    /// first): RGBA -> RGB, depth from the distance, NaN normals where nothing was drawn.
    void fillRows(const Framebuffer& fb, const Camera& cam, int y0, int y1, std::uint8_t* colorPtr, float* depthPtr,
                  float* distancePtr, float* normalPtr, float* uvPtr, std::int32_t* triPtr, std::int32_t* objPtr) const {
        const std::size_t W = std::size_t(width_);
        if (colorPtr)
            for (int y = y0; y < y1; ++y) {
                const Rgba8* src = fb.color.data() + std::size_t(y) * W;
                std::uint8_t* dst = colorPtr + std::size_t(height_ - 1 - y) * W * 3;
                // Each pixel's four bytes R, G, B, A stored at 3x (little-endian Rgba8), the next
                // pixel overwriting the A; the row's last pixel byte by byte, so no store crosses
                // into another row (another band's).
                std::size_t x = packRgbSimd(src, dst, W);
                if constexpr (std::endian::native == std::endian::little)
                    for (; x + 1 < W; ++x) {
                        const std::uint32_t p = std::uint32_t(src[x]);
                        std::memcpy(dst + 3 * x, &p, 4);
                    }
                for (; x < W; ++x) {
                    const Rgba8 p = src[x];
                    dst[3 * x] = std::uint8_t(p);
                    dst[3 * x + 1] = std::uint8_t(p >> 8);
                    dst[3 * x + 2] = std::uint8_t(p >> 16);
                }
            }
        if (depthPtr) depthAlongAxis(cam, width_, height_, fb.distance.data(), depthPtr, y0, y1, true);
        if (distancePtr) flipRows(fb.distance, distancePtr, width_, height_, 1, y0, y1);
        if (normalPtr) {
            flipRows(fb.normal, normalPtr, width_, height_, 3, y0, y1);
            const float nan = std::numeric_limits<float>::quiet_NaN();
            float* v = normalPtr + std::size_t(height_ - y1) * W * 3;
            for (std::size_t i = 0, n = std::size_t(y1 - y0) * W; i < n; ++i, v += 3)
                if (v[0] == 0 && v[1] == 0 && v[2] == 0) v[0] = v[1] = v[2] = nan;
        }
        if (uvPtr) flipRows(fb.uv, uvPtr, width_, height_, 2, y0, y1);
        if (triPtr) flipRows(fb.triangleId, triPtr, width_, height_, 1, y0, y1);
        if (objPtr) flipRows(scratchInt_, objPtr, width_, height_, 1, y0, y1);
    }

    /// Renders into image_ through the library's render-into call, which reuses the image's
    /// planes and the renderer's per-frame storage (vertex buffers, set-up batches, tile
    /// scratch) and, for the ray caster, the BVH while the scene's geometry is unchanged.
    void renderFrame(const std::shared_ptr<const Scene>& frozen, const Camera& cam, const RenderSettings& s,
                     RendererKind kind) {
        if (frozen != source_) {
            // The scene changed (or is another one): a private copy whose camera each frame sets.
            own_ = std::make_unique<Scene>(*frozen);
            source_ = frozen;
        }
        own_->camera = cam;
        renderer_->render(*own_, s, kind, image_);
    }

    int width_, height_, samples_;
    std::unique_ptr<Renderer> renderer_;
    std::mutex mutex_;  ///< one frame at a time per Renderer (one Renderer per thread renders in parallel)
    std::shared_ptr<const Scene> source_;
    std::unique_ptr<Scene> own_;
    Image image_;
    std::vector<std::int32_t> scratchInt_;
    double lastRenderMs_ = 0, lastArraysMs_ = 0;
};

// ---- images --------------------------------------------------------------------------------------

/// An image array (H, W, 3|4) uint8 as the library's Image8 (row 0 at the top).
Image8 image8Of(const py::handle& value) { return imageOf(value, "image"); }

/// The CLI's --png-level range and message.
int pngLevelOf(int level) {
    if (level < 0 || level > kMaxPngLevel)
        throw py::value_error("level: " + std::to_string(level) + " is out of range [0, " + std::to_string(kMaxPngLevel) +
                              "] (0 stored, " + std::to_string(kDefaultPngLevel) + " the default, " +
                              std::to_string(kMaxPngLevel) + " smallest)");
    return level;
}

/// PNG bytes of an image: the library's encoder, the bytes writeImage writes to a .png file.
py::bytes pngBytes(const py::handle& array, int level) {
    const int lv = pngLevelOf(level);
    const Image8 img = image8Of(array);
    std::string bytes;
    {
        py::gil_scoped_release release;
        bytes = validating([&] { return encodePng(img, lv); });
    }
    return py::bytes(bytes);
}

void writeImageFile(const std::string& path, const py::handle& array, int level) {
    const int lv = pngLevelOf(level);
    const Image8 img = image8Of(array);
    writing(path, [&] {
        py::gil_scoped_release release;
        writeImage(path, img, lv);
    });
}

/// A PFM of an (H, W) or (H, W, 3) float array given top row first (as render returns them).
void writePfmFile(const std::string& path, const py::handle& value) {
    const py::array a = asArray(value);
    if (!(a.ndim() == 2 || (a.ndim() == 3 && a.shape(2) == 3)))
        throw py::value_error("write_pfm: expected shape (H, W) or (H, W, 3), got " + shapeText(a));
    if (!isFloat(a)) throw py::value_error("write_pfm: expected a float array, got dtype " + dtypeName(a));
    if (a.shape(0) < 1 || a.shape(1) < 1) throw py::value_error("write_pfm: the array is empty " + shapeText(a));
    const auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
    const int h = int(a.shape(0)), w = int(a.shape(1)), ch = a.ndim() == 2 ? 1 : 3;
    std::vector<float> values(std::size_t(w) * std::size_t(h) * std::size_t(ch));
    const std::size_t row = std::size_t(w) * std::size_t(ch);
    for (int y = 0; y < h; ++y) std::memcpy(&values[std::size_t(h - 1 - y) * row], f.data() + std::size_t(y) * row, row * 4);
    writing(path, [&] {
        if (ch == 1) writePfm(path, w, h, values);
        else writePfm3(path, w, h, values);
    });
}

/// `prism explain --point ... --json`'s document: the same setup, the same library call.
std::string explainPointJson(const py::object& point, const py::object& model, const py::object& eye,
                             const py::object& target, const py::object& up, double fovy, double near, double far,
                             const py::object& ortho, int width, int height) {
    ChainSetup setup;
    const auto p = numbers<3>(point, "point");
    const auto e = numbers<3>(eye, "eye"), t = numbers<3>(target, "target"), u = numbers<3>(up, "up");
    setup.eye = {e[0], e[1], e[2]};
    setup.target = {t[0], t[1], t[2]};
    setup.up = {u[0], u[1], u[2]};
    setup.fovy = fovy;
    setup.near = near;
    setup.far = far;
    if (!ortho.is_none()) {
        setup.orthoHalfHeight = ortho.cast<double>();
        if (!(setup.orthoHalfHeight > 0)) throw py::value_error("ortho: the half height must be > 0");
    }
    setup.width = sizeValue(width, "width", 1, 65536);
    setup.height = sizeValue(height, "height", 1, 65536);
    std::vector<TransformFactor> factors;
    if (!model.is_none()) {
        if (py::isinstance<py::str>(model)) {
            const std::string text = model.cast<std::string>();
            factors = validating([&] { return parseTransformFactors(text); });
            setup.model = validating([&] { return parseTransform(text); });
        } else {
            setup.model = matrix4(model, "model");
        }
    }
    return validating([&] { return pointChainJson(traceChain({p[0], p[1], p[2]}, setup), factors); });
}

/// The pixel of an explain call, (x, y) with row 0 at the top: two whole numbers >= 0.
std::array<int, 2> pixelArgument(const py::object& at) {
    const auto p = numbers<2>(at, "at");
    for (double c : p)
        if (c != std::floor(c) || c < 0 || c > 1e6)
            throw py::value_error("at: expected two whole pixel coordinates (x, y) >= 0");
    return {int(p[0]), int(p[1])};
}

/// The render options an explain call shares with `prism render` (None: the scene's own).
struct ExplainOptions {
    std::optional<PyCamera> camera;
    std::optional<std::string> shade, cull;
    std::optional<int> samples, width, height;
};

/// The scene (its camera replaced by options.camera) and its settings with the options in place
/// of the CLI's flags, for an explain call that renders the scene.
std::pair<Scene, RenderSettings> explainedScene(const PyScene& ps, const ExplainOptions& o) {
    RenderSettings s = ps.settings;
    if (o.width) s.width = sizeValue(*o.width, "width", 1, 16384);
    if (o.height) s.height = sizeValue(*o.height, "height", 1, 16384);
    if (o.samples) s.samples = sizeValue(*o.samples, "samples", 1, 64);
    if (o.shade) s.shade = shadeOf(*o.shade);
    if (o.cull) s.cull = cullOf(*o.cull);
    s.progress = nullptr;
    const std::optional<std::pair<int, int>> size = o.camera ? o.camera->size : ps.cameraSize;
    if (size && (size->first != s.width || size->second != s.height))
        throw py::value_error("camera: made from intrinsics for " + std::to_string(size->first) + " x " +
                              std::to_string(size->second) + " pixels, but the image is " + std::to_string(s.width) +
                              " x " + std::to_string(s.height));
    Scene scene = ps.scene;
    if (o.camera) scene.camera = o.camera->camera;
    return {std::move(scene), s};
}

/// explain(pool)'s JSON, computed without the GIL on a pool of settings.threads; prism::Error
/// becomes ValueError.
template <class F>
std::string explainedWithoutGil(const RenderSettings& s, F&& explain) {
    py::gil_scoped_release release;
    try {
        ThreadPool pool(s.threads);
        return explain(pool);
    } catch (const Error& e) {
        py::gil_scoped_acquire acquire;
        throw py::value_error(e.what());
    }
}

/// `prism explain pixel SCENE --at X,Y [render options] --json`'s document for a prism.Scene:
/// the scene's own settings (a loaded scene file's, as the CLI reads them) with the options given
/// here in place of the CLI's, and the same library call (explainPixel).
std::string explainPixelJson(const PyScene& ps, const py::object& at, const std::optional<PyCamera>& camera,
                             const std::optional<std::string>& shade, const std::optional<std::string>& renderer,
                             const std::optional<std::string>& cull, const std::optional<bool> shadows,
                             const std::optional<int> bounces, const std::optional<int> samples,
                             const std::optional<int> width, const std::optional<int> height) {
    const std::array<int, 2> p = pixelArgument(at);
    auto [scene, s] = explainedScene(ps, {camera, shade, cull, samples, width, height});
    if (shadows) s.shadows = *shadows;
    if (bounces) s.bounces = sizeValue(*bounces, "bounces", 0, 16);
    const RendererKind kind = renderer ? rendererOf(*renderer) : ps.renderer;
    return explainedWithoutGil(s, [&](ThreadPool& pool) { return explainPixel(scene, s, kind, p[0], p[1], pool).json; });
}

/// `prism explain shadow SCENE --at X,Y [--light N] [render options] --json`'s document for a
/// prism.Scene: its settings (the shadow map's among them: Scene.shadow_*) with these options in
/// place of the CLI's, and the same library call (explainShadow; shadows implied).
std::string explainShadowJson(const PyScene& ps, const py::object& at, const std::optional<int> light,
                              const std::optional<PyCamera>& camera, const std::optional<std::string>& shade,
                              const std::optional<std::string>& cull, const std::optional<int> samples,
                              const std::optional<int> width, const std::optional<int> height) {
    const std::array<int, 2> p = pixelArgument(at);
    if (light && *light < 0) throw py::value_error("light: expected a light index >= 0, got " + std::to_string(*light));
    const auto [scene, s] = explainedScene(ps, {camera, shade, cull, samples, width, height});
    return explainedWithoutGil(
        s, [&](ThreadPool& pool) { return explainShadow(scene, s, p[0], p[1], light ? *light : -1, pool).json; });
}

/// `prism explain ray --origin ... --dir ... (--sphere | --plane | --triangle) --json`'s document:
/// exactly one primitive, its numbers as the CLI's flag takes them, the same library call.
std::string explainRayJsonOf(const py::object& origin, const py::object& dir, const py::object& sphere,
                             const py::object& plane, const py::object& triangle, const std::optional<double> tmin,
                             const std::optional<double> tmax) {
    Ray ray;
    ray.origin = vec3(origin, "origin");
    ray.dir = vec3(dir, "dir");
    if (tmin) ray.tMin = float(*tmin);
    if (tmax) ray.tMax = float(*tmax);
    const int given = int(!sphere.is_none()) + int(!plane.is_none()) + int(!triangle.is_none());
    if (given != 1) throw py::value_error("give exactly one of sphere=, plane= or triangle=");
    RayPrimitive prim;
    auto take = [&](const auto& values) {
        for (std::size_t i = 0; i < values.size(); ++i) prim.values[i] = float(values[i]);
    };
    if (!sphere.is_none()) {
        prim.kind = RayPrimitive::Kind::Sphere;
        take(numbers<4>(sphere, "sphere (cx, cy, cz, r)"));
    } else if (!triangle.is_none()) {
        prim.kind = RayPrimitive::Kind::Triangle;
        const py::array a = asArray(triangle);
        if (a.size() != 9) throw py::value_error("triangle: expected 9 numbers (3 points x, y, z), got " + shapeText(a));
        take(numbers<9>(a.attr("reshape")(9), "triangle"));
    } else {
        const py::array a = asArray(plane);
        if (a.ndim() == 1 && a.shape(0) == 6) {
            prim.kind = RayPrimitive::Kind::PlanePoint;
            take(numbers<6>(a, "plane (px, py, pz, nx, ny, nz)"));
        } else {
            prim.kind = RayPrimitive::Kind::PlaneEquation;
            take(numbers<4>(a, "plane (nx, ny, nz, d or px, py, pz, nx, ny, nz)"));
        }
    }
    return explainRayJson(ray, prim);
}

/// `prism explain normals --mesh NAME --vertex N [--weight W] [--no-weld] --json`'s document.
std::string explainNormalsJsonOf(const std::string& mesh, long long vertex, const std::string& weight, bool weld) {
    NormalWeighting weighting = NormalWeighting::Area;
    if (weight == "angle") weighting = NormalWeighting::Angle;
    else if (weight != "area") throw py::value_error("weight: '" + weight + "' is not a weighting (area, angle)");
    const bool builtin = mesh == "cube" || mesh == "sphere" || mesh == "cylinder" || mesh == "cone" || mesh == "torus" ||
                         mesh == "plane";
    if (!builtin) requireReadable(mesh);
    return validating([&] {
        const Mesh m = explainNormalsMesh(mesh);
        requireVertex(m, mesh, vertex);
        return explainNormalsJson(m, mesh, std::uint32_t(vertex), weighting, weld);
    });
}

/// Control points for `prism explain curve`: an (N, 2) or (N, 3) array; its dimension in `dim`.
std::vector<Vec3d> curvePoints(const py::handle& value, const char* name, int& dim) {
    const auto a = floatRowsOrInts(value, name);
    dim = int(a.shape(1));
    std::vector<Vec3d> pts;
    for (py::ssize_t i = 0; i < a.shape(0); ++i) {
        Vec3d p(a.at(i, 0), a.at(i, 1), dim == 3 ? a.at(i, 2) : 0.0);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw py::value_error(std::string(name) + ": point " + std::to_string(i) + " is not finite");
        pts.push_back(p);
    }
    if (pts.empty()) throw py::value_error(std::string(name) + ": no control points");
    return pts;
}

std::vector<double> numberList(const py::handle& value, const char* name) {
    const py::array a = asArray(value);
    if (a.ndim() != 1 || !(isFloat(a) || isInteger(a)))
        throw py::value_error(std::string(name) + ": expected a list of numbers, got shape " + shapeText(a));
    const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    std::vector<double> out(d.data(), d.data() + d.size());
    for (double v : out)
        if (!std::isfinite(v)) throw py::value_error(std::string(name) + ": every number must be finite");
    return out;
}

/// `prism explain curve (--bezier | --bspline) ... --json`'s document, the same library calls.
std::string explainCurveJsonOf(const py::object& bezier, const py::object& bspline, double u, const py::object& weights,
                               const std::optional<int> degree, const py::object& knots) {
    if (bezier.is_none() == bspline.is_none()) throw py::value_error("give exactly one of bezier= or bspline=");
    if (!std::isfinite(u)) throw py::value_error("u: must be finite");
    int dim = 0;
    if (!bezier.is_none()) {
        if (!knots.is_none() || degree) throw py::value_error("knots= and degree= are for bspline=");
        const auto pts = curvePoints(bezier, "bezier", dim);
        const auto w = weights.is_none() ? std::vector<double>{} : numberList(weights, "weights");
        return validating([&] { return explainBezierJson(pts, dim, u, w); });
    }
    if (!weights.is_none()) throw py::value_error("weights= is for bezier=");
    if (degree && (*degree < 0 || *degree > 64)) throw py::value_error("degree: " + std::to_string(*degree) + " is out of range [0, 64]");
    const auto pts = curvePoints(bspline, "bspline", dim);
    const auto k = knots.is_none() ? std::vector<double>{} : numberList(knots, "knots");
    return validating([&] { return explainBSplineJson(pts, dim, u, degree ? *degree : -1, k); });
}

/// `prism explain texture --uv S,T ... --json` or `--map ... --point ... --json`'s document: the
/// CLI's options as keywords, the same library calls (prism/explain/texture.h).
std::string explainTextureJsonOf(const py::object& uvValue, const py::object& texture, const py::object& sizeValue2,
                                 const std::optional<int> checker, bool srgb, const std::string& wrap,
                                 const std::optional<std::string>& wrapS, const std::optional<std::string>& wrapT,
                                 const py::object& border, const std::string& filter, const std::optional<double> lod,
                                 const py::object& duv, double bias, const std::string& lodMode,
                                 const std::optional<std::string>& map, const py::object& point, const py::object& center,
                                 const py::object& axis, const py::object& seam, double height, const py::object& triangle) {
    if (map) {
        if (*map != "sphere" && *map != "cylinder" && *map != "sphere-course")
            throw py::value_error("map: '" + *map + "' is not a mapping (sphere, cylinder, sphere-course)");
        if (point.is_none()) throw py::value_error("map= needs point=(x, y, z)");
        if (!uvValue.is_none() || lod || !duv.is_none())
            throw py::value_error("map= explains a mapping; uv=, lod= and duv= belong to a lookup");
        UvFrame frame;
        frame.center = vec3(center, "center");
        frame.axis = vec3(axis, "axis");
        frame.seam = vec3(seam, "seam");
        if (*map == "sphere-course") {
            // The course's atan2(z, x) about +y: axis +y, seam +x, theta clockwise from +y.
            if (frame.axis != Vec3(0, 1, 0) || frame.seam != Vec3(0, 0, -1))
                throw py::value_error("map='sphere-course' fixes the axis (+y) and the seam (+x); give center= only");
            frame = courseSphereFrame(frame.center);
        }
        if (!(height > 0) || !std::isfinite(height)) throw py::value_error("height: the cylinder's height must be > 0");
        std::optional<std::array<Vec3, 3>> tri;
        if (!triangle.is_none()) {
            const py::array a = asArray(triangle);
            if (a.size() != 9) throw py::value_error("triangle: expected 3 points (a 3x3 array or 9 numbers), got " + shapeText(a));
            const auto v = numbers<9>(a.attr("reshape")(9), "triangle");
            tri = std::array<Vec3, 3>{Vec3(float(v[0]), float(v[1]), float(v[2])), Vec3(float(v[3]), float(v[4]), float(v[5])),
                                      Vec3(float(v[6]), float(v[7]), float(v[8]))};
        }
        const Vec3 p = vec3(point, "point");
        const bool sphere = *map != "cylinder";
        return validating([&] { return explainUvMappingJson(explainUvMapping(sphere, p, frame, float(height), tri)); });
    }
    if (!point.is_none() || !triangle.is_none()) throw py::value_error("point= and triangle= need map='sphere' or 'cylinder'");
    if (uvValue.is_none()) throw py::value_error("uv=(s, t) is required (or map=)");
    if (lod && !duv.is_none()) throw py::value_error("give lod= or duv=, not both");
    if (!texture.is_none() && checker) throw py::value_error("give texture= or checker=, not both");
    const auto uv2 = numbers<2>(uvValue, "uv");
    TextureLookup lookup{Vec2(float(uv2[0]), float(uv2[1])), std::nullopt, std::nullopt};
    if (lod) {
        if (!std::isfinite(*lod)) throw py::value_error("lod: must be finite");
        lookup.lod = float(*lod);
    }
    if (!duv.is_none()) {
        const auto d = numbers<4>(duv, "duv (dsdx, dtdx, dsdy, dtdy)");
        lookup.duv = std::array<float, 4>{float(d[0]), float(d[1]), float(d[2]), float(d[3])};
    }
    Sampler s;
    auto wrapOf = [](const std::string& v, const char* name) {
        if (const auto w = wrapOfName(v)) return *w;
        throw py::value_error(std::string(name) + ": '" + v + "' is not a wrap mode (repeat, clamp, mirror, border)");
    };
    s.wrapS = s.wrapT = wrapOf(wrap, "wrap");
    if (wrapS) s.wrapS = wrapOf(*wrapS, "wrap_s");
    if (wrapT) s.wrapT = wrapOf(*wrapT, "wrap_t");
    const auto b = numbers<4>(border, "border");
    s.borderColor = Vec4(float(b[0]), float(b[1]), float(b[2]), float(b[3]));
    const auto f = filterOfName(filter);
    if (!f)
        throw py::value_error("filter: '" + filter +
                              "' is not a filter (nearest, linear, nearest-mipmap-nearest, linear-mipmap-nearest, "
                              "nearest-mipmap-linear, trilinear)");
    s.minFilter = *f;
    s.magFilter = magFilterOf(*f);
    if (!std::isfinite(bias)) throw py::value_error("bias: must be finite");
    s.lodBias = float(bias);
    if (lodMode == "exact") s.lodMode = LodMode::Exact;
    else if (lodMode == "llvmpipe") s.lodMode = LodMode::Llvmpipe;
    else throw py::value_error("lod_mode: '" + lodMode + "' is not a mode (llvmpipe, exact)");
    const ColorSpace space = srgb ? ColorSpace::Srgb : ColorSpace::Linear;

    Texture tex;
    std::string what;
    if (!texture.is_none() && py::isinstance<PyTexture>(texture)) {
        if (srgb) throw py::value_error("srgb=True: a prism.Texture is decoded already; give the file or the array");
        const PyTexture& t = texture.cast<const PyTexture&>();
        tex = *t.texture;
        what = "a " + std::to_string(t.width) + "x" + std::to_string(t.height) + " prism.Texture";
    } else if (!texture.is_none() && (py::isinstance<py::str>(texture) || py::hasattr(texture, "__fspath__"))) {
        const std::string path = py::module_::import("os").attr("fspath")(texture).cast<std::string>();
        requireReadable(path);
        tex = validating([&] { return Texture::load(path, space); });
        what = path;
    } else if (!texture.is_none()) {
        const Image8 img = imageOf(texture, "texture");
        tex = validating([&] { return Texture::fromImage(img, space); });
        what = "a " + std::to_string(img.width) + "x" + std::to_string(img.height) + " array";
    } else {
        const auto wh = numbers<2>(sizeValue2, "size (width, height)");
        int side[2];
        for (int i = 0; i < 2; ++i) {
            if (wh[std::size_t(i)] != std::floor(wh[std::size_t(i)]) || wh[std::size_t(i)] < 1 || wh[std::size_t(i)] > 4096)
                throw py::value_error("size: each side must be an integer in [1, 4096]");
            side[i] = int(wh[std::size_t(i)]);
        }
        if (checker) {
            const int n = sizeValue(*checker, "checker", 1, 4096);
            tex = validating([&] { return checkerTexture(side[0], side[1], n, n); });
            if (srgb) tex = Texture::fromTexels(side[0], side[1], tex.level(0).texels, space);
            what = "a " + std::to_string(n) + "x" + std::to_string(n) + " checkerboard";
        } else {
            tex = explainGradientTexture(side[0], side[1], space);
            what = "a gradient texture (red = i/(w-1), green = j/(h-1))";
        }
    }
    return validating([&] { return explainTextureLookupJson(tex, what, s, lookup); });
}

}  // namespace

PYBIND11_MODULE(_prism, m) {
    m.doc() = "prism's C++ library, bound for Python (see the prism package for the documented API)";
    m.attr("__version__") = prism::version();
    // Every array in and out is numpy's: without it, say so now rather than on the first call.
    try {
        py::module_::import("numpy");
    } catch (const py::error_already_set&) {
        throw py::import_error("prism needs numpy, and this interpreter (" +
                               py::module_::import("sys").attr("executable").cast<std::string>() +
                               ") has none (Debian: /usr/bin/python3 with python3-numpy)");
    }

    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const Error& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });

    py::class_<PyTexture>(m, "Texture")
        .def(py::init(&newTexture), py::arg("array"), py::arg("wrap") = "repeat", py::arg("filter") = "trilinear")
        .def_property_readonly("width", [](const PyTexture& t) { return t.width; })
        .def_property_readonly("height", [](const PyTexture& t) { return t.height; })
        .def("__repr__", [](const PyTexture& t) {
            return "prism.Texture(" + std::to_string(t.width) + " x " + std::to_string(t.height) + ")";
        });

    py::class_<PyMaterial>(m, "Material")
        .def(py::init(&makeMaterial), py::arg("diffuse") = py::make_tuple(0.8, 0.8, 0.8),
             py::arg("specular") = py::make_tuple(0, 0, 0), py::arg("shininess") = 32.0,
             py::arg("ambient") = py::make_tuple(0.2, 0.2, 0.2), py::arg("emission") = py::make_tuple(0, 0, 0),
             py::arg("texture") = py::none(), py::arg("reflectivity") = 0.0, py::arg("transparency") = 0.0,
             py::arg("ior") = 1.5, py::arg("opacity") = 1.0, py::arg("alpha_mode") = py::none(),
             py::arg("alpha_cutoff") = 0.5, py::arg("normal_map") = py::none(), py::arg("normal_scale") = 1.0,
             py::arg("bump") = py::none(), py::arg("bump_scale") = 1.0, py::arg("emission_texture") = py::none(),
             py::arg("occlusion_texture") = py::none(), py::arg("occlusion_strength") = 1.0)
        .def_property_readonly("opacity", [](const PyMaterial& p) { return p.material.opacity; })
        .def_property_readonly("alpha_mode", [](const PyMaterial& p) { return std::string(alphaModeName(p.material.alphaMode)); })
        .def_property_readonly("alpha_cutoff", [](const PyMaterial& p) { return p.material.alphaCutoff; })
        .def_property_readonly("diffuse", [](const PyMaterial& p) {
            return py::make_tuple(p.material.diffuse.x, p.material.diffuse.y, p.material.diffuse.z);
        })
        .def_property_readonly("specular", [](const PyMaterial& p) {
            return py::make_tuple(p.material.specular.x, p.material.specular.y, p.material.specular.z);
        })
        .def_property_readonly("shininess", [](const PyMaterial& p) { return p.material.shininess; })
        .def_property_readonly("normal_scale", [](const PyMaterial& p) { return p.material.normalScale; })
        .def_property_readonly("bump_scale", [](const PyMaterial& p) { return p.material.bumpScale; })
        .def_property_readonly("occlusion_strength", [](const PyMaterial& p) { return p.material.occlusionStrength; });

    py::class_<PyLight>(m, "Light")
        .def_static("point",
                    [](const py::object& position, const py::object& color, const py::object& attenuation,
                       const py::object& ambient) {
                        PyLight l;
                        l.light = validating([&] {
                            return pointLight(vec3(position, "position"), color3(color, "color"),
                                              vec3(attenuation, "attenuation"));
                        });
                        l.light.ambient = color3(ambient, "ambient");
                        return l;
                    },
                    py::arg("position"), py::arg("color") = py::make_tuple(1, 1, 1),
                    py::arg("attenuation") = py::make_tuple(1, 0, 0), py::arg("ambient") = py::make_tuple(0, 0, 0))
        .def_static("directional",
                    [](const py::object& direction, const py::object& color, const py::object& ambient) {
                        PyLight l;
                        l.light = validating(
                            [&] { return directionalLight(vec3(direction, "direction"), color3(color, "color")); });
                        l.light.ambient = color3(ambient, "ambient");
                        return l;
                    },
                    py::arg("direction"), py::arg("color") = py::make_tuple(1, 1, 1),
                    py::arg("ambient") = py::make_tuple(0, 0, 0))
        .def_static("spot",
                    [](const py::object& position, const py::object& direction, double cutoff, double exponent,
                       const py::object& color, const py::object& attenuation, const py::object& ambient) {
                        PyLight l;
                        l.light = validating([&] {
                            Light s = spotLight(vec3(position, "position"), vec3(direction, "direction"), float(cutoff),
                                                float(exponent), color3(color, "color"));
                            const Light a = pointLight(s.position.xyz(), s.diffuse, vec3(attenuation, "attenuation"));
                            s.constantAttenuation = a.constantAttenuation;
                            s.linearAttenuation = a.linearAttenuation;
                            s.quadraticAttenuation = a.quadraticAttenuation;
                            return s;
                        });
                        l.light.ambient = color3(ambient, "ambient");
                        return l;
                    },
                    py::arg("position"), py::arg("direction"), py::arg("cutoff") = 30.0, py::arg("exponent") = 0.0,
                    py::arg("color") = py::make_tuple(1, 1, 1), py::arg("attenuation") = py::make_tuple(1, 0, 0),
                    py::arg("ambient") = py::make_tuple(0, 0, 0))
        .def_property_readonly("positional", [](const PyLight& l) { return l.light.positional(); })
        .def_property_readonly("position", [](const PyLight& l) {
            const Vec4& p = l.light.position;
            return py::make_tuple(p.x, p.y, p.z, p.w);
        });

    py::class_<PyCamera>(m, "Camera")
        .def_static("look_at", &lookAtCamera, py::arg("eye"), py::arg("target") = py::make_tuple(0, 0, 0),
                    py::arg("up") = py::make_tuple(0, 1, 0), py::arg("fovy") = 45.0, py::arg("near") = 0.1,
                    py::arg("far") = 100.0, py::arg("ortho") = py::none())
        .def_static("from_intrinsics", &intrinsicsCamera, py::arg("K"), py::arg("width"), py::arg("height"),
                    py::arg("pose") = py::none(), py::arg("near") = 0.05, py::arg("far") = 100.0,
                    py::arg("convention") = "opencv")
        .def_property_readonly("eye", [](const PyCamera& c) { return py::make_tuple(c.camera.eye.x, c.camera.eye.y, c.camera.eye.z); })
        .def_property_readonly("target", [](const PyCamera& c) {
            return py::make_tuple(c.camera.target.x, c.camera.target.y, c.camera.target.z);
        })
        .def_property_readonly("up", [](const PyCamera& c) { return py::make_tuple(c.camera.up.x, c.camera.up.y, c.camera.up.z); })
        .def_property_readonly("near", [](const PyCamera& c) { return c.camera.near; })
        .def_property_readonly("far", [](const PyCamera& c) { return c.camera.far; })
        .def_property_readonly("fovy", [](const PyCamera& c) { return c.camera.fovy; })
        .def_property_readonly("ortho", [](const PyCamera& c) -> py::object {
            if (!c.camera.orthographic()) return py::none();
            return py::float_(c.camera.orthoHalfHeight);
        })
        .def("view_matrix", [](const PyCamera& c) {
            const Mat4 v = validating([&] { return c.camera.view(); });
            py::array_t<double> a({4, 4});
            for (int r = 0; r < 4; ++r)
                for (int k = 0; k < 4; ++k) a.mutable_at(r, k) = v(r, k);
            return a;
        })
        .def("projection_matrix", [](const PyCamera& c, double aspect) {
            const Mat4 p = validating([&] { return c.camera.projection(float(aspect)); });
            py::array_t<double> a({4, 4});
            for (int r = 0; r < 4; ++r)
                for (int k = 0; k < 4; ++k) a.mutable_at(r, k) = p(r, k);
            return a;
        }, py::arg("aspect"));

    py::class_<PyScene, std::shared_ptr<PyScene>>(m, "Scene")
        .def(py::init([] { return std::make_shared<PyScene>(); }))
        .def("add_mesh", &addMeshArrays, py::arg("vertices"), py::arg("faces"), py::arg("normals") = py::none(),
             py::arg("uvs") = py::none(), py::arg("colors") = py::none(), py::arg("material") = py::none(),
             py::arg("transform") = py::none(), py::arg("shade") = py::none())
        .def("add_light", [](PyScene& s, const PyLight& l) {
            s.scene.lights.push_back(l.light);
            s.changed();
        }, py::arg("light"))
        .def("clear_lights", [](PyScene& s) {
            s.scene.lights.clear();
            s.changed();
        })
        .def("set_transform", [](PyScene& s, int object, const py::object& transform) {
            if (object < 0 || object >= int(s.scene.meshes.size()))
                throw py::value_error("set_transform: object " + std::to_string(object) + " is not one of the scene's " +
                                      std::to_string(s.scene.meshes.size()) + " meshes");
            const Mat4d t = matrix4(transform, "transform");
            validating([&] { return inverse(t); });
            s.scene.meshes[std::size_t(object)].model = toFloat(t);
            s.changed();
        }, py::arg("object"), py::arg("transform"))
        .def_property("camera",
                      [](const PyScene& s) {
                          PyCamera c;
                          c.camera = s.scene.camera;
                          c.size = s.cameraSize;
                          return c;
                      },
                      [](PyScene& s, const PyCamera& c) {
                          s.scene.camera = c.camera;
                          s.cameraSize = c.size;
                          s.changed();
                      })
        .def_property("background",
                      [](const PyScene& s) { return py::make_tuple(s.scene.background.x, s.scene.background.y, s.scene.background.z); },
                      [](PyScene& s, const py::object& c) {
                          s.scene.background = color3(c, "background");
                          s.changed();
                      })
        .def_property("ambient",
                      [](const PyScene& s) {
                          const Vec3& a = s.scene.lightModel.ambient;
                          return py::make_tuple(a.x, a.y, a.z);
                      },
                      [](PyScene& s, const py::object& c) {
                          s.scene.lightModel.ambient = color3(c, "ambient");
                          s.changed();
                      })
        .def_property("two_sided", [](const PyScene& s) { return s.scene.lightModel.twoSided; },
                      [](PyScene& s, bool v) {
                          s.scene.lightModel.twoSided = v;
                          s.changed();
                      })
        // OpenGL's fog (prism/shading/fog.h), as `prism render --fog ...`: checked as each value is set.
        .def_property("fog", [](const PyScene& s) { return std::string(fogModeName(s.scene.fog.mode)); },
                      [](PyScene& s, const std::string& mode) {
                          const auto m = fogModeFromName(mode);
                          if (!m) throw py::value_error("fog: '" + mode + "' is not one of " + fogModeNames());
                          setFog(s, [&](Fog& f) { f.mode = *m; });
                      })
        .def_property("fog_color",
                      [](const PyScene& s) { return py::make_tuple(s.scene.fog.color.x, s.scene.fog.color.y, s.scene.fog.color.z); },
                      [](PyScene& s, const py::object& c) {
                          const Vec3 v = color3(c, "fog_color");
                          setFog(s, [&](Fog& f) { f.color = v; });
                      })
        .def_property("fog_start", [](const PyScene& s) { return s.scene.fog.start; },
                      [](PyScene& s, float v) { setFog(s, [&](Fog& f) { f.start = v; }); })
        .def_property("fog_end", [](const PyScene& s) { return s.scene.fog.end; },
                      [](PyScene& s, float v) { setFog(s, [&](Fog& f) { f.end = v; }); })
        .def_property("fog_density", [](const PyScene& s) { return s.scene.fog.density; },
                      [](PyScene& s, float v) { setFog(s, [&](Fog& f) { f.density = v; }); })
        // The rasterizer's shadow maps (prism/shading/shadow.h), as `prism render --shadow-filter
        // none|pcf N --shadow-resolution N --shadow-bias B --shadow-slope-bias S`; render(shadows=True).
        .def_property("shadow_filter", [](const PyScene& s) { return std::string(shadowFilterName(s.settings.shadowMap.filter)); },
                      [](PyScene& s, const std::string& name) {
                          const auto f = shadowFilterFromName(name);
                          if (!f) throw py::value_error("shadow_filter: '" + name + "' is not one of none, pcf");
                          setShadowMap(s, [&](ShadowMapSettings& m) { m.filter = *f; });
                      })
        .def_property("shadow_pcf_size", [](const PyScene& s) { return s.settings.shadowMap.pcfSize; },
                      [](PyScene& s, int v) { setShadowMap(s, [&](ShadowMapSettings& m) { m.pcfSize = v; }); })
        .def_property("shadow_resolution", [](const PyScene& s) { return s.settings.shadowMap.resolution; },
                      [](PyScene& s, int v) { setShadowMap(s, [&](ShadowMapSettings& m) { m.resolution = v; }); })
        .def_property("shadow_bias", [](const PyScene& s) { return s.settings.shadowMap.bias; },
                      [](PyScene& s, float v) { setShadowMap(s, [&](ShadowMapSettings& m) { m.bias = v; }); })
        .def_property("shadow_slope_bias", [](const PyScene& s) { return s.settings.shadowMap.slopeBias; },
                      [](PyScene& s, float v) { setShadowMap(s, [&](ShadowMapSettings& m) { m.slopeBias = v; }); })
        // How the rasterizer draws blended materials, as `prism render --transparency`.
        .def_property("transparency", [](const PyScene& s) { return std::string(transparencyModeName(s.settings.transparency)); },
                      [](PyScene& s, const std::string& mode) {
                          const auto m = transparencyModeFromName(mode);
                          if (!m) throw py::value_error("transparency: '" + mode + "' is not one of " + transparencyModeNames());
                          s.settings.transparency = *m;
                          s.changed();
                      })
        .def_property_readonly("mesh_count", [](const PyScene& s) { return s.scene.meshes.size(); })
        .def_property_readonly("light_count", [](const PyScene& s) { return s.scene.lights.size(); })
        .def_property_readonly("triangle_count", [](const PyScene& s) {
            std::size_t n = 0;
            for (const auto& inst : s.scene.meshes) n += inst.mesh ? inst.mesh->triangleCount() : 0;
            return n;
        })
        .def_property_readonly("size", [](const PyScene& s) { return py::make_tuple(s.settings.width, s.settings.height); })
        .def("bounds", [](const PyScene& s) -> py::object {
            const Aabb b = prism::bounds(s.scene);
            if (b.empty()) return py::none();
            return py::make_tuple(py::make_tuple(b.lo.x, b.lo.y, b.lo.z), py::make_tuple(b.hi.x, b.hi.y, b.hi.z));
        });

    m.def("load", &loadPath, py::arg("path"));

    py::class_<PyRenderer>(m, "Renderer")
        .def(py::init<int, int, int, int, std::size_t>(), py::arg("width"), py::arg("height"), py::arg("threads") = 0,
             py::arg("samples") = 1, py::arg("max_pixels") = std::size_t(1) << 26)
        .def_property_readonly("width", &PyRenderer::width)
        .def_property_readonly("height", &PyRenderer::height)
        .def_property_readonly("threads", &PyRenderer::threads)
        .def_property_readonly("samples", &PyRenderer::samples)
        .def_property_readonly("last_times", &PyRenderer::lastTimes)
        .def("render", &PyRenderer::render, py::arg("scene"), py::arg("camera") = py::none(), py::arg("shade") = py::none(),
             py::arg("renderer") = py::none(), py::arg("aovs") = py::make_tuple("color", "depth"),
             py::arg("cull") = py::none(), py::arg("shadows") = py::none(), py::arg("bounces") = py::none());

    m.def("_explain_point_json", &explainPointJson, py::arg("point"), py::arg("model") = py::none(),
          py::arg("eye") = py::make_tuple(0, 0, 5), py::arg("target") = py::make_tuple(0, 0, 0),
          py::arg("up") = py::make_tuple(0, 1, 0), py::arg("fovy") = 45.0, py::arg("near") = 0.1, py::arg("far") = 100.0,
          py::arg("ortho") = py::none(), py::arg("width") = 640, py::arg("height") = 480);
    m.def("_explain_shadow_json", &explainShadowJson, py::arg("scene"), py::arg("at"), py::arg("light") = py::none(),
          py::arg("camera") = py::none(), py::arg("shade") = py::none(), py::arg("cull") = py::none(),
          py::arg("samples") = py::none(), py::arg("width") = py::none(), py::arg("height") = py::none());
    m.def("_explain_pixel_json", &explainPixelJson, py::arg("scene"), py::arg("at"), py::arg("camera") = py::none(),
          py::arg("shade") = py::none(), py::arg("renderer") = py::none(), py::arg("cull") = py::none(),
          py::arg("shadows") = py::none(), py::arg("bounces") = py::none(), py::arg("samples") = py::none(),
          py::arg("width") = py::none(), py::arg("height") = py::none());
    m.def("_explain_ray_json", &explainRayJsonOf, py::arg("origin"), py::arg("dir"), py::arg("sphere") = py::none(),
          py::arg("plane") = py::none(), py::arg("triangle") = py::none(), py::arg("tmin") = py::none(),
          py::arg("tmax") = py::none());
    m.def("_explain_normals_json", &explainNormalsJsonOf, py::arg("mesh"), py::arg("vertex"), py::arg("weight") = "area",
          py::arg("weld") = true);
    m.def("_explain_curve_json", &explainCurveJsonOf, py::arg("bezier") = py::none(), py::arg("bspline") = py::none(),
          py::arg("u") = 0.5, py::arg("weights") = py::none(), py::arg("degree") = py::none(), py::arg("knots") = py::none());
    m.def("_explain_texture_json", &explainTextureJsonOf, py::arg("uv"), py::arg("texture"), py::arg("size"),
          py::arg("checker"), py::arg("srgb"), py::arg("wrap"), py::arg("wrap_s"), py::arg("wrap_t"), py::arg("border"),
          py::arg("filter"), py::arg("lod"), py::arg("duv"), py::arg("bias"), py::arg("lod_mode"), py::arg("map"),
          py::arg("point"), py::arg("center"), py::arg("axis"), py::arg("seam"), py::arg("height"), py::arg("triangle"));
    m.def("_png_bytes", &pngBytes, py::arg("array"), py::arg("level") = kDefaultPngLevel);
    m.def("write_png", &writeImageFile, py::arg("path"), py::arg("array"), py::arg("level") = kDefaultPngLevel);
    m.def("write_pfm", &writePfmFile, py::arg("path"), py::arg("array"));
}
