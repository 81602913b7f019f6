// prism/util/path.h -- the file-name helpers every stage and shell shares.
#pragma once

#include <string>

namespace prism {

/// The extension of the file name, dot included, in lower case: "model.PLY" -> ".ply",
/// "a/b.tar.gz" -> ".gz", "README" and ".hidden" -> "" (std::filesystem's rules). Formats are
/// chosen by it everywhere (meshes, scenes, images, AOVs), so one rule decides them all.
std::string lowerExtension(const std::string& path);

/// "out.png" -> "out_0007.png" for frame 7 (an orbit's frames, numbered from 0).
std::string numberedPath(const std::string& path, int frame);

}  // namespace prism
