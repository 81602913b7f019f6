// prism/util/temp_files.h -- temporary files removed when the process is stopped by a signal.
//
// writeFileAtomic writes each output to a temporary file beside its target (".NAME.tmp.XXXXXX")
// and renames it into place. A SIGINT or SIGTERM in between would leave the temporary file
// behind; a program that installs removeTempFilesOnSignals() (the prism CLI does, first thing)
// gets them removed, and then ends with the signal's usual status (the default action is
// re-raised: a shell sees 130 for SIGINT, 143 for SIGTERM).
//
// Signals are process-wide by nature, so this is the one process-wide table in prism: a fixed
// array of slots that the handler reads with async-signal-safe operations only (atomic loads,
// unlink, signal, raise). A library user that installs no handler pays two atomic stores per
// file written.
#pragma once

#include <string>
#include <vector>

namespace prism {

/// Registers a temporary file for removal on SIGINT/SIGTERM; returns its slot, or -1 when the
/// table is full or the path too long (the file is then simply not removed on a signal).
int trackTempFile(const char* path);
/// Forgets slot `slot` (from trackTempFile; -1 is ignored), once the file is renamed or removed.
void untrackTempFile(int slot);
/// Installs the SIGINT and SIGTERM handlers that remove every tracked file and re-raise the
/// signal. Call once, from main.
void removeTempFilesOnSignals();

/// Creates an empty, new temporary file ".NAME.tmp.XXXXXX" + suffix in the folder of `target`
/// (NAME its file name; six random characters, tried until unused; O_EXCL, mode 0600), so a
/// rename onto the target stays on one file system. The name is registered for removal on
/// SIGINT/SIGTERM *before* the file exists, so a signal at any moment finds it. Returns the open
/// descriptor and sets `name` and `slot` (the caller closes the one and untracks the other).
/// Throws prism::Error naming `target` when no file can be created.
int createTempFileBeside(const std::string& target, const std::string& suffix, std::string& name, int& slot);

/// The files of one operation, written all or none (the outputs of one render: the colour file
/// and its AOV files). stage(target) gives a temporary path beside the target, with the target's
/// extension (so a writer that picks the format by extension picks the same); the caller writes
/// the file there; commit() renames every staged file onto its target once all are written. If
/// anything throws before commit(), the destructor removes the staged files and no target has
/// changed. Staged files are tracked (trackTempFile), so SIGINT/SIGTERM removes them too.
class StagedFiles {
public:
    StagedFiles() = default;
    StagedFiles(const StagedFiles&) = delete;
    StagedFiles& operator=(const StagedFiles&) = delete;
    ~StagedFiles();

    /// Creates an empty temporary file ".NAME.tmp.XXXXXX.EXT" in target's folder and returns
    /// its path. Throws prism::Error naming the target when it cannot be created.
    std::string stage(const std::string& target);
    /// Renames every staged file onto its target, in the order staged. Throws prism::Error
    /// naming the file that could not be moved (the files before it are in place then: a rename
    /// within one folder fails only when the folder itself goes away).
    void commit();
    /// `message` with every staged file's temporary path replaced by its target's (for errors
    /// from writers that name the file they were given).
    std::string namingTargets(std::string message) const;

private:
    struct Entry {
        std::string temp, target;
        int slot = -1;
    };
    std::vector<Entry> entries_;
};

}  // namespace prism
