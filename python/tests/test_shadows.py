"""Shadows from Python: the rasterizer's shadow maps (scene.shadow_* as prism render's
--shadow-* flags) against the ray caster's shadow rays, and the settings' checks."""

import numpy as np
import pytest

import prism
from conftest import quad

W, H = 96, 72


def occluded_floor():
    # A floor at z = 0 and a square one unit above it, both facing +z, lit from +z.
    scene = prism.Scene()
    for (x0, x1, y0, y1, z) in [(-2, 2, -2, 2, 0.0), (-0.5, 0.5, -0.5, 0.5, 1.0)]:
        v, f = quad(x0, x1, y0, y1, z)
        scene.add_mesh(v, f, material=prism.Material(diffuse=(0.8, 0.8, 0.8), ambient=(0.2, 0.2, 0.2)))
    scene.add_light(prism.Light.directional((-1.0, -0.6, -1.0)))  # travelling towards -z
    return scene


def test_shadow_maps_agree_with_shadow_rays_and_follow_the_settings():
    scene = occluded_floor()
    cam = prism.Camera.look_at(eye=(0.4, -0.6, 6), target=(0, 0, 0), fovy=45)
    r = prism.Renderer(W, H, threads=2)
    assert (scene.shadow_filter, scene.shadow_pcf_size, scene.shadow_resolution) == ("none", 3, 1024)
    lit = r.render(scene, cam, aovs=("color",)).color.astype(int).sum(axis=2)
    ras = r.render(scene, cam, shadows=True, aovs=("color",)).color.astype(int).sum(axis=2)
    ray = r.render(scene, cam, renderer="raycast", shadows=True, aovs=("color",)).color.astype(int).sum(axis=2)
    shadow_ras, shadow_ray = ras < lit - 100, ray < lit - 100
    assert shadow_ray.sum() > 100
    # The same pixels are in shadow, but for a pixel or so along the edges.
    assert (shadow_ras != shadow_ray).sum() <= 0.1 * shadow_ray.sum()
    # PCF: intermediate values along the shadow's edges.
    scene.shadow_filter, scene.shadow_pcf_size, scene.shadow_resolution = "pcf", 5, 64
    soft = r.render(scene, cam, shadows=True, aovs=("color",)).color.astype(int).sum(axis=2)
    ambient = ras[shadow_ras].max()  # the shadowed floor's colour: only the ambient terms left
    def between(img):
        return ((img > ambient + 10) & (img < lit - 10)).sum()
    assert between(soft) > 10
    assert between(soft) > 3 * between(ras)
    with pytest.raises(ValueError):
        scene.shadow_filter = "vsm"
    with pytest.raises(ValueError):
        scene.shadow_resolution = 0
    with pytest.raises(ValueError):
        scene.shadow_bias = -1.0
    with pytest.raises(ValueError):
        scene.shadow_pcf_size = 99
    assert scene.shadow_resolution == 64  # a refused value changes nothing
