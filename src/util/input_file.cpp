// src/util/input_file.cpp -- readInputFile and resolveReference (prism/util/input_file.h).
#include "prism/util/input_file.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>

#include "prism/util/error.h"
#include "util/huge_pages.h"

namespace prism {

namespace fs = std::filesystem;

namespace {

const char* kindOfMode(mode_t mode) {
    if (S_ISREG(mode)) return "";
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a file";
}

/// Closes the descriptor on every way out.
struct Fd {
    int fd;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

std::string fileKind(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return "missing";
    return kindOfMode(st.st_mode);
}

std::string readInputFile(const std::string& path, std::uint64_t maxBytes, const std::string& limitName) {
    if (path.empty()) throw Error("an input file name is empty");
    if (path.find('\0') != std::string::npos) throw Error(path + ": a file name cannot hold a NUL byte");
    // O_NONBLOCK: opening a FIFO without a writer would otherwise wait forever. It is cleared
    // again once fstat has shown a regular file (where it changes nothing anyway).
    Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
    if (f.fd < 0) {
        const int err = errno;
        if (err == ENOENT) throw Error(path + ": no such file");
        if (err == ENOTDIR) throw Error(path + ": no such file (a part of the path is not a folder)");
        throw Error(path + ": cannot open the file for reading (" + std::strerror(err) + ")");
    }
    struct stat st {};
    if (::fstat(f.fd, &st) != 0) throw Error(path + ": cannot read the file's status (" + std::strerror(errno) + ")");
    if (S_ISDIR(st.st_mode)) throw Error(path + ": is a folder, not a file");
    if (!S_ISREG(st.st_mode))
        throw Error(path + ": not a regular file (" + kindOfMode(st.st_mode) +
                    "); prism reads inputs only from regular files");
    const int flags = ::fcntl(f.fd, F_GETFL);
    if (flags >= 0) (void)::fcntl(f.fd, F_SETFL, flags & ~O_NONBLOCK);
    const auto size = static_cast<std::uint64_t>(st.st_size);
    auto overLimit = [&](const std::string& how) {
        throw Error(path + ": larger than the limit of " + std::to_string(maxBytes) + " bytes (" + how +
                    (limitName.empty() ? std::string(")") : "; " + limitName + " raises it)"));
    };
    if (size > maxBytes) overLimit("the file is " + std::to_string(size) + " bytes");
    // Read up to the size fstat gave, then check for more: a file that grows while it is read is
    // read at most to maxBytes + 1 bytes. The check reads into a small buffer, so a file that
    // does not grow costs one more read() that returns 0, not a second, larger copy of it.
    auto readSome = [&](char* into, std::size_t n) {
        for (;;) {
            const ssize_t got = ::read(f.fd, into, n);
            if (got >= 0) return std::size_t(got);
            if (errno != EINTR) throw Error(path + ": read error (" + std::strerror(errno) + ")");
        }
    };
    std::string data;
    reserveAdvised(data, static_cast<std::size_t>(size));  // (a large file: huge pages)
    data.resize(static_cast<std::size_t>(size));
    std::size_t got = 0;
    bool atEnd = false;
    while (got < data.size() && !atEnd) {
        const std::size_t n = readSome(data.data() + got, data.size() - got);
        got += n;
        atEnd = n == 0;
    }
    data.resize(got);
    while (!atEnd) {
        char more[16384];
        const std::size_t n = readSome(more, std::min<std::uint64_t>(sizeof more, maxBytes + 1 - data.size()));
        data.append(more, n);
        if (data.size() > maxBytes) overLimit("it grew while it was read");
        atEnd = n == 0;
    }
    return data;
}

std::string resolveReference(const std::string& namingFile, const std::string& reference, bool allowOutside,
                             const std::string& where) {
    if (reference.find('\0') != std::string::npos)
        throw Error(namingFile + ": " + (where.empty() ? std::string() : where + ": ") + "'" + reference +
                    "': a file name cannot hold a NUL byte");
    const fs::path ref(reference);
    const fs::path folder = fs::path(namingFile).parent_path();
    const std::string at = namingFile + ": " + (where.empty() ? std::string() : where + ": ");
    const std::string lift =
        "; references must stay inside the folder of the file that names them (prism render "
        "--allow-outside-paths, or \"allow_outside_paths\": true in a scene file, allows others)";
    if (ref.is_absolute()) {
        if (!allowOutside) throw Error(at + "'" + reference + "' is an absolute path" + lift);
        return ref.lexically_normal().string();
    }
    const fs::path normal = ref.lexically_normal();
    const fs::path resolved = (folder / normal).lexically_normal();
    if (allowOutside) return resolved.string();
    if (!normal.empty() && *normal.begin() == "..")
        throw Error(at + "'" + reference + "' leads outside the folder of " + namingFile + lift);
    // A symbolic link inside the folder may still point out of it.
    std::error_code ec;
    if (fs::exists(fs::symlink_status(resolved, ec))) {
        const fs::path realFolder = fs::weakly_canonical(folder.empty() ? fs::path(".") : folder, ec);
        const fs::path realFile = fs::weakly_canonical(resolved, ec);
        if (!ec) {
            const fs::path rel = realFile.lexically_relative(realFolder);
            if (rel.empty() || *rel.begin() == "..")
                throw Error(at + "'" + reference + "' is a symbolic link to " + realFile.string() +
                            ", outside the folder of " + namingFile + lift);
        }
    }
    return resolved.string();
}

}  // namespace prism
