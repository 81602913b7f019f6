#include "prism/scene/demo.h"

namespace prism {

SceneFile demoSceneFile() { return parseSceneFile(demoSceneJson(), "<built-in demo scene>"); }

}  // namespace prism
