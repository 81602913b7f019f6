// The OpenGL reference renderer: a prism Scene drawn through OSMesa with fixed-function GL (and,
// for Phong when asked, a GLSL per-pixel Blinn-Phong program over the same GL state).
#include "support/osmesa_reference.h"

#include "prism/util/error.h"

#ifdef PRISM_HAVE_OSMESA

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include "support/texture_gl.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <utility>
#include <vector>

namespace prism::test {

namespace {

// ---- process-wide Mesa configuration ---------------------------------------------------------

/// Mesa reads GALLIUM_DRIVER and LP_NUM_THREADS when it creates its screen, once per process,
/// so they are set (if at all) before the first context.
void configureMesa(const OsmesaOptions& options) {
    static bool configured = false;
    if (configured) return;
    configured = true;
    if (!options.driver.empty()) setenv("GALLIUM_DRIVER", options.driver.c_str(), 0);
    if (options.threads > 0) setenv("LP_NUM_THREADS", std::to_string(options.threads).c_str(), 1);
}

OSMesaContext createContext(const OsmesaOptions& options) {
    configureMesa(options);
    // A compatibility profile (fixed function), RGBA, the deepest depth buffer Mesa gives (24).
    const int attribs[] = {OSMESA_FORMAT,  OSMESA_RGBA,           OSMESA_DEPTH_BITS,           32,
                           OSMESA_STENCIL_BITS, 0,                OSMESA_ACCUM_BITS,           0,
                           OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 2,
                           OSMESA_CONTEXT_MINOR_VERSION, 1,       0};
    OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx) throw Error("OSMesa: cannot create a context (OSMesaCreateContextAttribs failed)");
    return ctx;
}

void checkGl(const char* where) {
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR) throw Error(std::string("OSMesa reference: GL error 0x") + [e] {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%04x", unsigned(e));
        return std::string(buf);
    }() + " after " + where);
}

std::array<GLfloat, 4> rgba(const Vec3& c, float a = 1.0f) { return {c.x, c.y, c.z, a}; }

/// The smallest shininess Mesa's fixed-function program treats as non-zero: pow(n.h, 1e-30) is 1
/// to float precision for every n.h > 0, as the spec's (n.h)^0 = 1.
constexpr float kTinyShininess = 1e-30f;

void setMaterial(const Material& m, bool shininessZeroWorkaround) {
    if (m.shininess < 0 || m.shininess > 128)
        throw Error("OSMesa reference: shininess " + std::to_string(m.shininess) + " outside GL's [0, 128]");
    const GLenum face = GL_FRONT_AND_BACK;
    // Mesa 22.3's ffvertex_prog.c, for shininess exactly 0 and a light with distance or spot
    // attenuation, fills every component of its "dots" register with n.l and then runs LIT, so
    // the specular factor becomes (n.l)^(n.l) instead of (n.h)^0 = 1. A tiny positive shininess
    // takes Mesa's general path, which follows the spec.
    const float shininess = shininessZeroWorkaround && m.shininess == 0.0f ? kTinyShininess : m.shininess;
    glMaterialfv(face, GL_AMBIENT, rgba(m.ambient).data());
    // The diffuse alpha is the lit colour's alpha (GL 2.1, 2.14.1): the material's opacity.
    glMaterialfv(face, GL_DIFFUSE, rgba(m.diffuse, std::clamp(m.opacity, 0.0f, 1.0f)).data());
    glMaterialfv(face, GL_SPECULAR, rgba(m.specular).data());
    glMaterialfv(face, GL_EMISSION, rgba(m.emission).data());
    glMaterialf(face, GL_SHININESS, shininess);
}

/// Light i as glLightfv describes it; the current modelview must be the view matrix, so GL
/// carries the world-space position and spot direction into eye space.
void setLight(int i, const Light& L) {
    const GLenum id = GLenum(GL_LIGHT0 + i);
    glEnable(id);
    const GLfloat position[4] = {L.position.x, L.position.y, L.position.z, L.position.w};
    glLightfv(id, GL_POSITION, position);
    glLightfv(id, GL_AMBIENT, rgba(L.ambient).data());
    glLightfv(id, GL_DIFFUSE, rgba(L.diffuse).data());
    glLightfv(id, GL_SPECULAR, rgba(L.specular).data());
    glLightf(id, GL_CONSTANT_ATTENUATION, L.constantAttenuation);
    glLightf(id, GL_LINEAR_ATTENUATION, L.linearAttenuation);
    glLightf(id, GL_QUADRATIC_ATTENUATION, L.quadraticAttenuation);
    const GLfloat dir[3] = {L.spotDirection.x, L.spotDirection.y, L.spotDirection.z};
    glLightfv(id, GL_SPOT_DIRECTION, dir);
    glLightf(id, GL_SPOT_CUTOFF, L.spotCutoff);
    glLightf(id, GL_SPOT_EXPONENT, L.spotExponent);
}

/// A run of triangles drawn with one material: indices [first, first + count) of the mesh's
/// index buffer. materialId < 0: the instance's scene material.
struct DrawRange {
    int materialId = -1;
    GLsizei first = 0, count = 0;
};

/// One mesh in GL buffer objects.
struct GpuMesh {
    GLuint positions = 0, normals = 0, colors = 0, uvs = 0, indices = 0;
    std::vector<DrawRange> ranges;
    std::size_t triangles = 0;
};

/// A mesh as arrays ready for upload: vertices shared as in the mesh, or unshared (three per
/// triangle) carrying face normals. Triangles keep the mesh's order (so depth ties between
/// coplanar triangles resolve as in prism, first drawn wins under GL_LESS), one draw range per
/// run of consecutive triangles with the same material.
struct HostMesh {
    std::vector<Vec3> positions, normals, colors;
    std::vector<Vec2> uvs;
    std::vector<GLuint> indices;
    std::vector<DrawRange> ranges;
};

Vec3 faceNormal(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = cross(b - a, c - a);
    const float len = length(n);
    // A zero-area triangle covers no pixel; give it a harmless normal rather than NaN.
    return len > 0.0f ? n / len : Vec3(0, 0, 1);
}

HostMesh buildHostMesh(const Mesh& mesh, bool unshare) {
    const std::size_t nt = mesh.triangleCount();
    const bool ownMaterials = !mesh.materials.empty();
    auto materialOf = [&](std::size_t t) -> int {
        if (!ownMaterials) return -1;
        const int id = mesh.materialIds.empty() ? 0 : mesh.materialIds[t];
        if (id < 0 || std::size_t(id) >= mesh.materials.size())
            throw Error("OSMesa reference: triangle " + std::to_string(t) + " has material id " + std::to_string(id) +
                        " but the mesh has " + std::to_string(mesh.materials.size()) + " materials");
        return id;
    };
    std::vector<int> ids(nt);
    for (std::size_t t = 0; t < nt; ++t) ids[t] = materialOf(t);

    HostMesh h;
    const bool hasNormals = !mesh.normals.empty() && !unshare;
    const bool hasColors = !mesh.colors.empty();
    const bool hasUvs = !mesh.uvs.empty();
    if (!unshare) {
        h.positions = mesh.positions;
        if (hasNormals) h.normals = mesh.normals;
        if (hasColors) h.colors = mesh.colors;
        if (hasUvs) h.uvs = mesh.uvs;
    } else {
        h.positions.reserve(3 * nt);
        h.normals.reserve(3 * nt);
        if (hasColors) h.colors.reserve(3 * nt);
    }
    h.indices.reserve(3 * nt);
    for (std::size_t t = 0; t < nt; ++t) {
        if (h.ranges.empty() || h.ranges.back().materialId != ids[t])
            h.ranges.push_back({ids[t], GLsizei(h.indices.size()), 0});
        h.ranges.back().count += 3;
        const std::uint32_t* tri = &mesh.indices[3 * std::size_t(t)];
        if (!unshare) {
            h.indices.insert(h.indices.end(), tri, tri + 3);
            continue;
        }
        const Vec3 n = faceNormal(mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]]);
        for (int j = 0; j < 3; ++j) {
            h.indices.push_back(GLuint(h.positions.size()));
            h.positions.push_back(mesh.positions[tri[j]]);
            h.normals.push_back(n);
            if (hasColors) h.colors.push_back(mesh.colors[tri[j]]);
            if (hasUvs) h.uvs.push_back(mesh.uvs[tri[j]]);
        }
    }
    return h;
}

GLuint uploadBuffer(GLenum target, const void* data, std::size_t bytes) {
    if (bytes == 0) return 0;
    GLuint b = 0;
    glGenBuffers(1, &b);
    glBindBuffer(target, b);
    glBufferData(target, GLsizeiptr(bytes), data, GL_STATIC_DRAW);
    glBindBuffer(target, 0);
    return b;
}

// ---- the GLSL per-pixel Blinn-Phong program (OsmesaOptions::glslPhong) --------------------
//
// What prism's Phong computes per fragment (prism::blinnPhongOf, then the texture applied to the
// clamped lit colour as applyTextureToLitColor does), written in GLSL 1.20 against the same
// fixed-function state the Gouraud path sets: gl_LightSource[i], gl_FrontMaterial,
// gl_LightModel, gl_TextureEnvColor[0]. Lighting runs in eye space (GL's light positions and
// spot directions are stored there; the eye is the origin), prism's in world space: the view is
// rigid, so the two agree up to float rounding. The normal is normalized per vertex, interpolated
// and renormalized per fragment, the position interpolated, both perspective-correct, as prism's.
// The light loop is unrolled at prepare() from the scene's lights (positional or directional,
// spot or not, spot exponent 0): the same program a hand-written shader for that scene would be,
// with no per-fragment branches on light kinds.

/// Which program a draw range needs: vertex colours (ambient = diffuse = the colour, as
/// GL_COLOR_MATERIAL(GL_AMBIENT_AND_DIFFUSE)), a texture, and its environment.
struct PhongVariant {
    bool colorMaterial = false;
    bool textured = false;
    TexEnv env = TexEnv::Modulate;
    int key() const { return (colorMaterial ? 1 : 0) | (textured ? 2 : 0) | (textured ? int(env) << 2 : 0); }
};

const char* const kPhongVertexShader = R"(#version 120
varying vec3 prismEyePosition;
varying vec3 prismEyeNormal;
void main() {
    vec4 pe = gl_ModelViewMatrix * gl_Vertex;
    prismEyePosition = pe.xyz / pe.w;
    prismEyeNormal = normalize(gl_NormalMatrix * gl_Normal);
    gl_FrontColor = gl_Color;
    gl_BackColor = gl_Color;
    gl_TexCoord[0] = gl_MultiTexCoord0;
    gl_Position = ftransform();
}
)";

std::string phongFragmentShader(const std::vector<Light>& lights, bool twoSided, const PhongVariant& v) {
    std::string s = "#version 120\n"
                    "varying vec3 prismEyePosition;\n"
                    "varying vec3 prismEyeNormal;\n"
                    "uniform sampler2D prismTexture;\n"
                    "void main() {\n"
                    "    vec3 p = prismEyePosition;\n"
                    "    vec3 n = normalize(prismEyeNormal);\n";
    if (twoSided) s += "    if (!gl_FrontFacing) n = -n;\n";
    if (v.colorMaterial)
        s += "    vec3 ka = gl_Color.rgb;\n"
             "    vec3 kd = gl_Color.rgb;\n";
    else
        s += "    vec3 ka = gl_FrontMaterial.ambient.rgb;\n"
             "    vec3 kd = gl_FrontMaterial.diffuse.rgb;\n";
    s += "    vec3 ks = gl_FrontMaterial.specular.rgb;\n"
         "    float shininess = gl_FrontMaterial.shininess;\n"
         "    vec3 c = gl_FrontMaterial.emission.rgb + ka * gl_LightModel.ambient.rgb;\n"
         "    float eyeDist = length(p);\n"
         "    vec3 v = eyeDist > 0.0 ? -p / eyeDist : vec3(0.0, 0.0, 1.0);\n";
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& L = lights[i];
        const std::string ls = "gl_LightSource[" + std::to_string(i) + "]";
        s += "    {\n";
        if (L.positional()) {
            s += "        vec3 toLight = " + ls + ".position.xyz / " + ls + ".position.w - p;\n"
                 "        float d = length(toLight);\n"
                 "        vec3 l = d > 0.0 ? toLight / d : vec3(0.0);\n"
                 "        float att = 1.0 / (" + ls + ".constantAttenuation + " + ls + ".linearAttenuation * d + " +
                 ls + ".quadraticAttenuation * d * d);\n";
        } else {
            s += "        vec3 l = normalize(" + ls + ".position.xyz);\n"
                 "        float att = 1.0;\n";
        }
        if (L.spotCutoff != 180.0f) {
            // pow(x, 0) is undefined in GLSL for x = 0; C's (and prism's) is 1.
            const std::string spot = L.spotExponent == 0.0f ? "1.0" : "pow(max(cosAngle, 0.0), " + ls + ".spotExponent)";
            s += "        float cosAngle = dot(-l, normalize(" + ls + ".spotDirection));\n"
                 "        att *= cosAngle < " + ls + ".spotCosCutoff ? 0.0 : " + spot + ";\n";
        }
        s += "        vec3 term = ka * " + ls + ".ambient.rgb;\n"
             "        float nl = dot(n, l);\n"
             "        if (nl > 0.0) {\n"
             "            term += kd * " + ls + ".diffuse.rgb * nl;\n"
             "            vec3 hsum = l + v;\n"
             "            float hlen = length(hsum);\n"
             "            if (hlen > 0.0) {\n"
             "                float nh = max(dot(n, hsum / hlen), 0.0);\n"
             "                float spec = shininess == 0.0 ? 1.0 : pow(nh, shininess);\n"
             "                term += ks * " + ls + ".specular.rgb * spec;\n"
             "            }\n"
             "        }\n"
             "        c += term * att;\n"
             "    }\n";
    }
    s += "    vec3 cf = clamp(c, 0.0, 1.0);\n"
         "    float af = gl_FrontMaterial.diffuse.a;\n";  // the lit alpha: the material's opacity
    if (!v.textured) {
        s += "    gl_FragColor = vec4(cf, af);\n";
    } else {
        // The texture environment on the lit colour (texEnvCombine with Af = 1).
        s += "    vec4 t = texture2D(prismTexture, gl_TexCoord[0].st);\n";
        switch (v.env) {
            case TexEnv::Modulate: s += "    gl_FragColor = vec4(cf * t.rgb, af * t.a);\n"; break;
            case TexEnv::Replace: s += "    gl_FragColor = t;\n"; break;
            case TexEnv::Decal: s += "    gl_FragColor = vec4(mix(cf, t.rgb, t.a), af);\n"; break;
            case TexEnv::Blend:
                s += "    gl_FragColor = vec4(cf * (vec3(1.0) - t.rgb) + gl_TextureEnvColor[0].rgb * t.rgb, af * t.a);\n";
                break;
            case TexEnv::Add: s += "    gl_FragColor = vec4(min(cf + t.rgb, vec3(1.0)), af * t.a);\n"; break;
        }
    }
    s += "}\n";
    return s;
}

GLuint compileShader(GLenum type, const std::string& source) {
    const GLuint sh = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(sh, 1, &text, nullptr);
    glCompileShader(sh);
    GLint ok = 0;
    glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = "";
        glGetShaderInfoLog(sh, sizeof log, nullptr, log);
        glDeleteShader(sh);
        throw Error(std::string("OSMesa reference: GLSL compile error: ") + log + "\n" + source);
    }
    return sh;
}

GLuint linkPhongProgram(const std::vector<Light>& lights, bool twoSided, const PhongVariant& v) {
    const GLuint vs = compileShader(GL_VERTEX_SHADER, kPhongVertexShader);
    GLuint fs = 0;
    try {
        fs = compileShader(GL_FRAGMENT_SHADER, phongFragmentShader(lights, twoSided, v));
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    const GLuint prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    glDeleteShader(vs);  // flagged; freed with the program
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(prog, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048] = "";
        glGetProgramInfoLog(prog, sizeof log, nullptr, log);
        glDeleteProgram(prog);
        throw Error(std::string("OSMesa reference: GLSL link error: ") + log);
    }
    glUseProgram(prog);
    const GLint unit = glGetUniformLocation(prog, "prismTexture");
    if (unit >= 0) glUniform1i(unit, 0);
    glUseProgram(0);
    return prog;
}

struct ContextInfo {
    std::string renderer;
    bool ok = false;
};

}  // namespace

// ---- the renderer ----------------------------------------------------------------------------

struct OsmesaRenderer::Impl {
    OsmesaOptions options;
    OSMesaContext ctx = nullptr;
    std::vector<Rgba8> colorBuffer;  // OSMesa's colour buffer, bottom row first (OSMESA_Y_UP)
    int width = 0, height = 0;
    bool current = false;

    // Multisampling: a framebuffer object drawn into and resolved into the OSMesa buffer.
    GLuint msFbo = 0, msColor = 0, msDepth = 0;
    int msSamples = 0;

    // The prepared scene.
    Scene scene;
    RenderSettings settings;
    std::vector<GpuMesh> gpuMeshes;
    std::vector<std::pair<int, Mat4>> instances;  // gpu mesh, model matrix
    std::vector<int> instanceMaterial;
    std::vector<const Mesh*> instanceMesh;
    std::vector<GLuint> textures;  // one GL texture object per Scene::textures entry (0: none)
    std::map<int, GLuint> phongPrograms;  // PhongVariant::key -> program (glslPhong only)

    void makeCurrent(int w, int h) {
        if (current && w == width && h == height) {
            if (OSMesaGetCurrentContext() == ctx) return;
        }
        if (w != width || h != height) colorBuffer.assign(std::size_t(w) * std::size_t(h), 0);
        width = w;
        height = h;
        if (!OSMesaMakeCurrent(ctx, colorBuffer.data(), GL_UNSIGNED_BYTE, w, h))
            throw Error("OSMesa: OSMesaMakeCurrent failed for " + std::to_string(w) + "x" + std::to_string(h));
        OSMesaPixelStore(OSMESA_Y_UP, 1);
        current = true;
    }

    void releaseScene() {
        for (GpuMesh& m : gpuMeshes) {
            const GLuint b[5] = {m.positions, m.normals, m.colors, m.uvs, m.indices};
            for (GLuint x : b)
                if (x) glDeleteBuffers(1, &x);
        }
        gpuMeshes.clear();
        for (GLuint t : textures)
            if (t) glDeleteTextures(1, &t);
        textures.clear();
        for (const auto& [key, prog] : phongPrograms) glDeleteProgram(prog);
        phongPrograms.clear();
        instances.clear();
        instanceMaterial.clear();
        instanceMesh.clear();
        releaseMultisample();
    }

    const Material& rangeMaterial(std::size_t instance, const DrawRange& r) const {
        return r.materialId < 0 ? scene.materials[std::size_t(instanceMaterial[instance])]
                                : instanceMesh[instance]->materials[std::size_t(r.materialId)];
    }
    /// The texture object of a material, 0 when it has none.
    GLuint textureOf(const Material& mat) const {
        return mat.texture >= 0 && std::size_t(mat.texture) < textures.size() ? textures[std::size_t(mat.texture)] : 0;
    }
    PhongVariant phongVariant(const GpuMesh& g, std::size_t instance, const DrawRange& r) const {
        const Material& mat = rangeMaterial(instance, r);
        PhongVariant v;
        v.colorMaterial = g.colors != 0;
        v.textured = textureOf(mat) != 0;
        if (v.textured) v.env = scene.textures[std::size_t(mat.texture)].env;
        return v;
    }

    void releaseMultisample() {
        if (msFbo) glDeleteFramebuffers(1, &msFbo);
        if (msColor) glDeleteRenderbuffers(1, &msColor);
        if (msDepth) glDeleteRenderbuffers(1, &msDepth);
        msFbo = msColor = msDepth = 0;
        msSamples = 0;
    }

    void setupMultisample(int samples) {
        GLint maxSamples = 0;
        glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
        if (samples > maxSamples)
            throw Error("OSMesa reference: " + std::to_string(samples) + " samples asked, GL_MAX_SAMPLES is " +
                        std::to_string(maxSamples));
        glGenFramebuffers(1, &msFbo);
        glGenRenderbuffers(1, &msColor);
        glGenRenderbuffers(1, &msDepth);
        glBindRenderbuffer(GL_RENDERBUFFER, msColor);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
        glBindRenderbuffer(GL_RENDERBUFFER, msDepth);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
        glBindRenderbuffer(GL_RENDERBUFFER, 0);
        glBindFramebuffer(GL_FRAMEBUFFER, msFbo);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msColor);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msDepth);
        const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        if (status != GL_FRAMEBUFFER_COMPLETE) throw Error("OSMesa reference: multisampled framebuffer incomplete");
        msSamples = samples;
        checkGl("creating the multisampled framebuffer");
    }
};

OsmesaRenderer::OsmesaRenderer(const OsmesaOptions& options) : impl_(std::make_unique<Impl>()) {
    impl_->options = options;
    impl_->ctx = createContext(options);
}

OsmesaRenderer::~OsmesaRenderer() {
    if (!impl_->ctx) return;
    if (impl_->current) {
        // GL objects belong to the context; make it current to free them, then let it go.
        if (OSMesaMakeCurrent(impl_->ctx, impl_->colorBuffer.data(), GL_UNSIGNED_BYTE, impl_->width, impl_->height))
            impl_->releaseScene();
    }
    OSMesaDestroyContext(impl_->ctx);
}

std::size_t OsmesaRenderer::triangleCount() const {
    std::size_t n = 0;
    for (const auto& inst : impl_->instances) n += impl_->gpuMeshes[std::size_t(inst.first)].triangles;
    return n;
}

void OsmesaRenderer::prepare(const Scene& scene, const RenderSettings& settings) {
    Impl& m = *impl_;
    if (settings.width <= 0 || settings.height <= 0) throw Error("OSMesa reference: empty image size");
    if (settings.shade == ShadeMode::Phong && !m.options.glslPhong)
        throw Error("OSMesa reference: Phong shading has no fixed-function GL twin (OsmesaOptions::glslPhong)");
    m.makeCurrent(settings.width, settings.height);
    m.releaseScene();

    GLint maxLights = 0;
    glGetIntegerv(GL_MAX_LIGHTS, &maxLights);
    if (scene.lights.size() > std::size_t(maxLights))
        throw Error("OSMesa reference: " + std::to_string(scene.lights.size()) + " lights, GL has " +
                    std::to_string(maxLights));
    m.scene.camera = scene.camera;
    m.scene.lights = scene.lights;
    m.scene.lightModel = scene.lightModel;
    m.scene.materials = scene.materials;
    m.scene.background = scene.background;
    m.scene.fog = scene.fog;
    m.settings = settings;
    if (scene.fog.enabled() && settings.shade == ShadeMode::Phong)
        throw Error("OSMesa reference: the GLSL Phong program does not fog (fixed-function fog only)");

    // Upload each distinct mesh once; instances share its buffers.
    const bool unshareAll = settings.shade == ShadeMode::Flat && m.options.flatFaceNormals;
    std::map<std::pair<const Mesh*, bool>, int> uploaded;
    for (const MeshInstance& inst : scene.meshes) {
        if (!inst.mesh || inst.mesh->triangleCount() == 0) continue;
        const Mesh& mesh = *inst.mesh;
        if (mesh.materials.empty() && (inst.material < 0 || std::size_t(inst.material) >= scene.materials.size()))
            throw Error("OSMesa reference: instance material " + std::to_string(inst.material) + " out of range");
        const bool unshare = unshareAll || mesh.normals.empty();
        const auto key = std::make_pair(inst.mesh.get(), unshare);
        auto it = uploaded.find(key);
        if (it == uploaded.end()) {
            const HostMesh h = buildHostMesh(mesh, unshare);
            GpuMesh g;
            g.positions = uploadBuffer(GL_ARRAY_BUFFER, h.positions.data(), h.positions.size() * sizeof(Vec3));
            g.normals = uploadBuffer(GL_ARRAY_BUFFER, h.normals.data(), h.normals.size() * sizeof(Vec3));
            g.colors = uploadBuffer(GL_ARRAY_BUFFER, h.colors.data(), h.colors.size() * sizeof(Vec3));
            g.uvs = uploadBuffer(GL_ARRAY_BUFFER, h.uvs.data(), h.uvs.size() * sizeof(Vec2));
            g.indices = uploadBuffer(GL_ELEMENT_ARRAY_BUFFER, h.indices.data(), h.indices.size() * sizeof(GLuint));
            g.ranges = h.ranges;
            g.triangles = mesh.triangleCount();
            m.gpuMeshes.push_back(std::move(g));
            it = uploaded.emplace(key, int(m.gpuMeshes.size()) - 1).first;
        }
        m.instances.emplace_back(it->second, inst.model);
        m.instanceMaterial.push_back(inst.material);
        m.instanceMesh.push_back(inst.mesh.get());
    }
    // Keep the meshes' own materials alive with the scene copy (the instances hold the meshes).
    m.scene.meshes = scene.meshes;
    // Textures: prism's own mip chains and parameters (texture_gl.h), one object per map.
    m.scene.textures = scene.textures;
    for (const TextureMap& map : scene.textures)
        m.textures.push_back(map.texture ? uploadTextureGL(*map.texture, map.sampler) : 0);
    glBindTexture(GL_TEXTURE_2D, 0);
    if (settings.shade == ShadeMode::Phong) {
        // One program per variant the draw ranges need, compiled here, not in draw().
        for (std::size_t k = 0; k < m.instances.size(); ++k) {
            const GpuMesh& g = m.gpuMeshes[std::size_t(m.instances[k].first)];
            for (const DrawRange& r : g.ranges) {
                const PhongVariant v = m.phongVariant(g, k, r);
                if (!m.phongPrograms.count(v.key()))
                    m.phongPrograms[v.key()] = linkPhongProgram(m.scene.lights, m.scene.lightModel.twoSided, v);
            }
        }
    }

    if (settings.samples > 1) m.setupMultisample(settings.samples);
    checkGl("uploading the scene");
}

void OsmesaRenderer::draw() {
    Impl& m = *impl_;
    m.makeCurrent(m.width, m.height);
    const Scene& scene = m.scene;
    const RenderSettings& s = m.settings;

    glBindFramebuffer(GL_FRAMEBUFFER, m.msFbo);  // 0: OSMesa's own buffer
    if (m.msFbo) glEnable(GL_MULTISAMPLE);
    glViewport(0, 0, m.width, m.height);
    glDepthRange(0.0, 1.0);
    glClearColor(scene.background.x, scene.background.y, scene.background.z, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    // Fixed state: depth test, no dithering or blending, lighting with a local viewer.
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glEnable(GL_LIGHTING);
    glEnable(GL_NORMALIZE);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, rgba(scene.lightModel.ambient).data());
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, scene.lightModel.twoSided ? GL_TRUE : GL_FALSE);
    glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SINGLE_COLOR);
    glShadeModel(s.shade == ShadeMode::Flat ? GL_FLAT : GL_SMOOTH);
    glFrontFace(GL_CCW);
    if (s.cull == CullMode::None) {
        glDisable(GL_CULL_FACE);
    } else {
        glEnable(GL_CULL_FACE);
        glCullFace(s.cull == CullMode::Back ? GL_BACK : GL_FRONT);
    }
    glPolygonMode(GL_FRONT_AND_BACK, s.wireframe ? GL_LINE : GL_FILL);
    // Fog: fixed-function glFog, its coordinate Mesa's default (the fragment depth, |z_eye|).
    if (scene.fog.enabled()) {
        glEnable(GL_FOG);
        glFogi(GL_FOG_MODE, scene.fog.mode == FogMode::Linear ? GL_LINEAR : scene.fog.mode == FogMode::Exp ? GL_EXP : GL_EXP2);
        glFogfv(GL_FOG_COLOR, rgba(scene.fog.color).data());
        glFogf(GL_FOG_START, scene.fog.start);
        glFogf(GL_FOG_END, scene.fog.end);
        glFogf(GL_FOG_DENSITY, scene.fog.density);
        glFogi(GL_FOG_COORD_SRC, GL_FRAGMENT_DEPTH);
    } else {
        glDisable(GL_FOG);
    }

    // Camera: projection, then the view matrix while the lights are specified.
    const float aspect = float(m.width) / float(m.height);
    const Mat4 projection = scene.camera.projection(aspect);
    const Mat4 view = scene.camera.view();
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(projection.data());
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(view.data());
    GLint maxLights = 0;
    glGetIntegerv(GL_MAX_LIGHTS, &maxLights);
    for (int i = 0; i < maxLights; ++i) {
        if (std::size_t(i) < scene.lights.size())
            setLight(i, scene.lights[std::size_t(i)]);
        else
            glDisable(GLenum(GL_LIGHT0 + i));
    }

    glEnableClientState(GL_VERTEX_ARRAY);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    const bool phong = s.shade == ShadeMode::Phong;  // GLSL per-pixel (prepare checked glslPhong)
    // Alpha (prism/shading/blend.h), as an application orders it: every non-Blend range of
    // every instance first (Mask ones under the alpha test), then the Blend ranges in instance
    // order with glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA) and depth writes off. (A
    // sorted draw order is the caller's: it orders scene.meshes.) Wireframe ignores alpha.
    for (int pass = 0; pass < (s.wireframe ? 1 : 2); ++pass)
    for (std::size_t k = 0; k < m.instances.size(); ++k) {
        const GpuMesh& g = m.gpuMeshes[std::size_t(m.instances[k].first)];
        const Mat4 modelView = view * m.instances[k].second;
        glLoadMatrixf(modelView.data());

        glBindBuffer(GL_ARRAY_BUFFER, g.positions);
        glVertexPointer(3, GL_FLOAT, 0, nullptr);
        if (g.normals) {
            glEnableClientState(GL_NORMAL_ARRAY);
            glBindBuffer(GL_ARRAY_BUFFER, g.normals);
            glNormalPointer(GL_FLOAT, 0, nullptr);
        } else {
            glDisableClientState(GL_NORMAL_ARRAY);
            glNormal3f(0, 0, 1);
        }
        if (g.uvs) {
            glEnableClientState(GL_TEXTURE_COORD_ARRAY);
            glBindBuffer(GL_ARRAY_BUFFER, g.uvs);
            glTexCoordPointer(2, GL_FLOAT, 0, nullptr);
        } else {
            glDisableClientState(GL_TEXTURE_COORD_ARRAY);
            glTexCoord2f(0, 0);
        }
        if (g.colors) {
            glEnableClientState(GL_COLOR_ARRAY);
            glBindBuffer(GL_ARRAY_BUFFER, g.colors);
            glColorPointer(3, GL_FLOAT, 0, nullptr);
        } else {
            glDisableClientState(GL_COLOR_ARRAY);
        }
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.indices);

        for (const DrawRange& r : g.ranges) {
            const Material& mat = m.rangeMaterial(k, r);
            const bool blend = !s.wireframe && mat.alphaMode == AlphaMode::Blend;
            if (blend != (pass == 1)) continue;
            if (blend) {
                glEnable(GL_BLEND);
                glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
                glDepthMask(GL_FALSE);
            } else {
                glDisable(GL_BLEND);
                glDepthMask(GL_TRUE);
            }
            if (!s.wireframe && mat.alphaMode == AlphaMode::Mask) {
                glEnable(GL_ALPHA_TEST);
                glAlphaFunc(GL_GEQUAL, mat.alphaCutoff);
            } else {
                glDisable(GL_ALPHA_TEST);
            }
            // Colour material off while the material is set, so glMaterial is not overridden.
            glDisable(GL_COLOR_MATERIAL);
            setMaterial(mat, m.options.shininessZeroWorkaround);
            if (g.colors && !phong) glEnable(GL_COLOR_MATERIAL);  // the program reads gl_Color itself
            if (phong) glUseProgram(m.phongPrograms.at(m.phongVariant(g, k, r).key()));
            // Texturing after lighting: GL_TEXTURE_ENV_MODE on the lit (single) colour.
            if (const GLuint tex = m.textureOf(mat)) {
                const TextureMap& map = scene.textures[std::size_t(mat.texture)];
                glBindTexture(GL_TEXTURE_2D, tex);
                setTexEnvGL(map.env, map.envColor);
                glEnable(GL_TEXTURE_2D);
            } else {
                glDisable(GL_TEXTURE_2D);
            }
            glDrawElements(GL_TRIANGLES, r.count, GL_UNSIGNED_INT,
                           reinterpret_cast<const void*>(std::uintptr_t(r.first) * sizeof(GLuint)));
        }
    }
    glUseProgram(0);
    glDisable(GL_BLEND);
    glDisable(GL_ALPHA_TEST);
    glDepthMask(GL_TRUE);
    glDisable(GL_COLOR_MATERIAL);
    glDisable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, 0);
    glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    glDisableClientState(GL_COLOR_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_VERTEX_ARRAY);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);

    if (m.msFbo) {
        // Resolve the samples into OSMesa's buffer (depth: one sample per pixel, GL's choice).
        glBindFramebuffer(GL_READ_FRAMEBUFFER, m.msFbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        glBlitFramebuffer(0, 0, m.width, m.height, 0, 0, m.width, m.height, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT,
                          GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    glFinish();
    checkGl("drawing the scene");
}

Framebuffer OsmesaRenderer::readBack() const {
    const Impl& m = *impl_;
    Framebuffer fb;
    fb.width = m.width;
    fb.height = m.height;
    fb.color = m.colorBuffer;  // RGBA bytes, bottom row first: prism's Rgba8 layout
    fb.depth.assign(m.colorBuffer.size(), 1.0f);
    if (m.options.readDepth) {
        glPixelStorei(GL_PACK_ALIGNMENT, 4);
        glReadPixels(0, 0, m.width, m.height, GL_DEPTH_COMPONENT, GL_FLOAT, fb.depth.data());
        checkGl("reading the depth buffer");
    }
    return fb;
}

Framebuffer OsmesaRenderer::render(const Scene& scene, const RenderSettings& settings) {
    prepare(scene, settings);
    draw();
    return readBack();
}

Framebuffer renderOsmesa(const Scene& scene, const RenderSettings& settings, const OsmesaOptions& options) {
    OsmesaRenderer r(options);
    return r.render(scene, settings);
}

namespace {
const ContextInfo& contextInfo() {
    static const ContextInfo info = [] {
        ContextInfo i;
        try {
            OSMesaContext ctx = createContext(OsmesaOptions{});
            std::vector<Rgba8> buf(16);
            if (OSMesaMakeCurrent(ctx, buf.data(), GL_UNSIGNED_BYTE, 4, 4)) {
                const auto str = [](GLenum e) {
                    const GLubyte* s = glGetString(e);
                    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
                };
                i.renderer = str(GL_RENDERER) + "; " + str(GL_VERSION);
                i.ok = true;
            }
            OSMesaDestroyContext(ctx);
        } catch (const Error&) {
            i.ok = false;
        }
        return i;
    }();
    return info;
}
}  // namespace

bool osmesaAvailable() { return contextInfo().ok; }
std::string osmesaRendererString() { return contextInfo().ok ? contextInfo().renderer : "unavailable"; }

}  // namespace prism::test

#else  // !PRISM_HAVE_OSMESA: the tests skip themselves.

namespace prism::test {

struct OsmesaRenderer::Impl {};
OsmesaRenderer::OsmesaRenderer(const OsmesaOptions&) { throw Error("prism was built without OSMesa"); }
OsmesaRenderer::~OsmesaRenderer() = default;
void OsmesaRenderer::prepare(const Scene&, const RenderSettings&) {}
void OsmesaRenderer::draw() {}
Framebuffer OsmesaRenderer::readBack() const { return {}; }
Framebuffer OsmesaRenderer::render(const Scene&, const RenderSettings&) { return {}; }
std::size_t OsmesaRenderer::triangleCount() const { return 0; }
Framebuffer renderOsmesa(const Scene&, const RenderSettings&, const OsmesaOptions&) {
    throw Error("prism was built without OSMesa");
}
bool osmesaAvailable() { return false; }
std::string osmesaRendererString() { return "unavailable"; }

}  // namespace prism::test

#endif
