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

namespace prism {

/// Registers a temporary file for removal on SIGINT/SIGTERM; returns its slot, or -1 when the
/// table is full or the path too long (the file is then simply not removed on a signal).
int trackTempFile(const char* path);
/// Forgets slot `slot` (from trackTempFile; -1 is ignored), once the file is renamed or removed.
void untrackTempFile(int slot);
/// Installs the SIGINT and SIGTERM handlers that remove every tracked file and re-raise the
/// signal. Call once, from main.
void removeTempFilesOnSignals();

}  // namespace prism
