// prism/scene/demo.h -- the built-in demo scene (scenes/demo.json, compiled in).
#pragma once

#include "prism/scene/scene_file.h"

namespace prism {

/// The text of scenes/demo.json as it was at build time.
const char* demoSceneJson();
/// The demo scene and its render settings.
SceneFile demoSceneFile();

}  // namespace prism
