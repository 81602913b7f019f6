// Uploading prism textures to OpenGL with identical parameters (see texture_gl.h).
#include "support/texture_gl.h"

#ifdef PRISM_HAVE_OSMESA

#include <GL/glext.h>

#include <algorithm>
#include <cstring>

namespace prism::test {

GLenum glWrapMode(Wrap mode) {
    switch (mode) {
        case Wrap::Repeat: return GL_REPEAT;
        case Wrap::ClampToEdge: return GL_CLAMP_TO_EDGE;
        case Wrap::MirroredRepeat: return GL_MIRRORED_REPEAT;
        case Wrap::ClampToBorder: return GL_CLAMP_TO_BORDER;
    }
    return GL_REPEAT;
}

GLenum glFilterMode(Filter filter) {
    switch (filter) {
        case Filter::Nearest: return GL_NEAREST;
        case Filter::Linear: return GL_LINEAR;
        case Filter::NearestMipmapNearest: return GL_NEAREST_MIPMAP_NEAREST;
        case Filter::LinearMipmapNearest: return GL_LINEAR_MIPMAP_NEAREST;
        case Filter::NearestMipmapLinear: return GL_NEAREST_MIPMAP_LINEAR;
        case Filter::LinearMipmapLinear: return GL_LINEAR_MIPMAP_LINEAR;
    }
    return GL_LINEAR;
}

GLenum glTexEnvMode(TexEnv mode) {
    switch (mode) {
        case TexEnv::Modulate: return GL_MODULATE;
        case TexEnv::Replace: return GL_REPLACE;
        case TexEnv::Decal: return GL_DECAL;
        case TexEnv::Blend: return GL_BLEND;
        case TexEnv::Add: return GL_ADD;
    }
    return GL_MODULATE;
}

GLuint uploadTextureGL(const Texture& tex, const Sampler& s) {
    GLuint name = 0;
    glGenTextures(1, &name);
    glBindTexture(GL_TEXTURE_2D, name);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    const GLint internal = tex.colorSpace() == ColorSpace::Srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
    // Level rows are t = 0 first, as glTexImage2D expects; Rgba8 is R, G, B, A in memory order
    // on little-endian machines (R | G << 8 | ...).
    for (int k = 0; k < tex.levelCount(); ++k) {
        const TextureLevel& l = tex.level(k);
        glTexImage2D(GL_TEXTURE_2D, k, internal, l.width, l.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, l.texels.data());
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, std::max(0, std::min(tex.levelCount() - 1, s.maxLevel)));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GLint(glWrapMode(s.wrapS)));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GLint(glWrapMode(s.wrapT)));
    // GL's magnification filter is NEAREST or LINEAR only.
    const bool magLinear = s.magFilter == Filter::Linear || s.magFilter == Filter::LinearMipmapNearest ||
                           s.magFilter == Filter::LinearMipmapLinear;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, magLinear ? GL_LINEAR : GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GLint(glFilterMode(s.minFilter)));
    const GLfloat border[4] = {s.borderColor.x, s.borderColor.y, s.borderColor.z, s.borderColor.w};
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MIN_LOD, s.minLod);
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_LOD, s.maxLod);
    glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_LOD_BIAS, s.lodBias);
    const char* ext = reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS));
    if (ext && std::strstr(ext, "GL_EXT_texture_filter_anisotropic"))
        glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY_EXT, std::max(1.0f, s.maxAnisotropy));
    return name;
}

void setTexEnvGL(TexEnv mode, const Vec3& envColor) {
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GLint(glTexEnvMode(mode)));
    const GLfloat c[4] = {envColor.x, envColor.y, envColor.z, 0.0f};
    glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, c);
}

}  // namespace prism::test

#endif  // PRISM_HAVE_OSMESA
