// hello_prism: build a scene in code, render it with both renderers, write a PNG and print a
// pixel. Build it with the prism tree (PRISM_BUILD_EXAMPLES, on by default) or on its own
// against an installed prism (examples/CMakeLists.txt, find_package(prism)):
//
//     hello_prism [OUT.png] [MESH_FILE]
//
// With MESH_FILE it also loads that mesh, as `prism render MESH_FILE` would, and renders it to
// OUT-mesh.png.
#include <cstdio>
#include <string>

#include <prism/prism.h>

int main(int argc, char** argv) {
    const std::string out = argc > 1 ? argv[1] : "hello_prism.png";
    try {
        // The scene: a red sphere on a grey floor, a point light and a camera.
        prism::Scene scene;
        scene.camera.eye = {0, 1.5f, 5};
        scene.camera.target = {0, 0.6f, 0};
        scene.background = {0.1f, 0.1f, 0.15f};
        const int red = prism::addMaterial(
            scene, {.diffuse = {0.8f, 0.1f, 0.1f}, .specular = {0.6f, 0.6f, 0.6f}, .shininess = 40});
        const int grey = prism::addMaterial(scene, {.diffuse = {0.6f, 0.6f, 0.6f}});
        prism::addSphere(scene, {0, 1, 0}, 1, red);
        prism::addMesh(scene, prism::plane(3), prism::Mat4{}, grey);
        scene.lights.push_back(prism::pointLight({3, 4, 5}));

        // Render it: the rasterizer with per-pixel shading, then the ray caster with shadows.
        prism::Renderer renderer({.threads = 2});
        const prism::RenderSettings settings{.width = 320, .height = 240, .shade = prism::ShadeMode::Phong};
        const prism::Image image = renderer.render(scene, settings);
        image.save(out);
        const prism::Image::Pixel p = image.pixel(160, 100);  // row 0 is the top
        std::printf("wrote %s (%d x %d)\n", out.c_str(), image.width(), image.height());
        std::printf("pixel 160,100 = %d %d %d depth %.6f\n", p.r, p.g, p.b, image.depth(160, 100));

        prism::RenderSettings rayed = settings;
        rayed.shadows = true;
        const prism::Image traced = renderer.render(scene, rayed, prism::RendererKind::Raycast);
        const prism::Image::Pixel q = traced.pixel(160, 100);
        std::printf("raycast pixel 160,100 = %d %d %d\n", q.r, q.g, q.b);

        if (argc > 2) {
            // A mesh file, framed and lit as `prism render MESH_FILE` does.
            const prism::SceneFile file = prism::loadScene(argv[2]);
            const std::string meshOut = out.substr(0, out.rfind('.')) + "-mesh.png";
            renderer.render(file).save(meshOut);
            std::printf("wrote %s (%zu triangles)\n", meshOut.c_str(), file.scene.meshes[0].mesh->triangleCount());
        }
    } catch (const prism::Error& e) {  // bad input: a file, a setting, a camera
        std::fprintf(stderr, "hello_prism: %s\n", e.what());
        return 1;
    }
    return 0;
}
