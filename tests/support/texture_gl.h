// support/texture_gl.h -- hands a prism Texture and Sampler to OpenGL (the OSMesa reference) with
// the same parameters, so the differential tests compare like with like: every level of
// prism's own box-filtered mip chain is uploaded with glTexImage2D (GL never builds its own),
// and the wrap modes, filters, LOD clamp/bias, border colour and anisotropy are set to match.
// Needs a current GL context (the OSMesa reference makes one).
#pragma once

#ifdef PRISM_HAVE_OSMESA

#include <GL/gl.h>

#include "prism/shading/texenv.h"
#include "prism/shading/texture.h"

namespace prism::test {

GLenum glWrapMode(Wrap mode);
GLenum glFilterMode(Filter filter);
GLenum glTexEnvMode(TexEnv mode);

/// Creates a texture object, uploads all of tex's levels (GL_RGBA8, or GL_SRGB8_ALPHA8 for an
/// sRGB texture), sets the sampler's parameters and leaves it bound to GL_TEXTURE_2D (texturing
/// itself is not enabled). Returns the texture name; delete it with glDeleteTextures.
GLuint uploadTextureGL(const Texture& tex, const Sampler& sampler);

/// glTexEnv for texture unit 0: GL_TEXTURE_ENV_MODE and GL_TEXTURE_ENV_COLOR.
void setTexEnvGL(TexEnv mode, const Vec3& envColor = {0, 0, 0});

}  // namespace prism::test

#endif  // PRISM_HAVE_OSMESA
