// Files read whole, and output files written whole or not at all: into a temporary file beside
// the target, then renamed over it.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace urplan {

// A file's bytes; throws InputError "PATH: cannot be read" when it cannot be opened.
std::string ReadFileBytes(const std::string& path);

// Throws InputError naming the path when it cannot be written; leaves no partial file.
void WriteFileAtomically(const std::string& path, const std::string& content);

// The same without waiting for the disk (no fsync): for the many frames of a playback, where
// a crash may lose frames but never leaves a partial one.
void WriteFrameAtomically(const std::string& path, const std::string& content);

// Several files that belong together: all are written to temporaries first, and only when every
// one succeeded are they renamed into place.
void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace urplan
