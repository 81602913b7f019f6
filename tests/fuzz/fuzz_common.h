// tests/fuzz/fuzz_common.h -- what the libFuzzer targets share.
//
// The importers read files by path (they resolve companion files -- MTL, glTF buffers --
// against the file's folder), so each input is written to a file in a private folder on a
// tmpfs (/dev/shm when there is one) and loaded from there: no change to the importers, and
// the code path is exactly the one `prism render model.obj` takes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include <unistd.h>

namespace prism::fuzz {

/// A private folder for this process, created on first use and removed at exit.
inline const std::string& scratchFolder() {
    static const std::string dir = [] {
        const char* base = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
        std::string tmpl = std::string(base) + "/prism-fuzz-XXXXXX";
        if (!::mkdtemp(tmpl.data())) std::abort();
        static std::string keep = tmpl;
        std::atexit([] {
            const std::string cmd = "rm -rf '" + keep + "'";
            if (std::system(cmd.c_str()) != 0) {}
        });
        return tmpl;
    }();
    return dir;
}

/// Writes bytes to scratchFolder()/name (replacing it) and returns the path.
inline std::string writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const std::string path = scratchFolder() + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) std::abort();
    if (size && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
    return path;
}

inline std::string_view bytes(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

}  // namespace prism::fuzz
