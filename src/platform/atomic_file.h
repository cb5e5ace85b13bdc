// Files read whole, and output files written whole or not at all: into a temporary file beside
// the target, then renamed over it.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace urplan {

// The most urplan reads from one input file (a problem, trajectory, program, scene, obstacle
// list): 256 MiB, some 20 times a 10^5-waypoint trajectory.
constexpr std::size_t kMaxInputBytes = std::size_t{256} << 20;

// A file's bytes; throws InputError naming the path when it cannot be read, is a folder, or is
// larger than max_bytes.
std::string ReadFileBytes(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

// Creates a folder and its parents as needed; throws InputError naming it when it cannot.
void CreateFolder(const std::string& path);

// Throws InputError naming the path when it cannot be written; leaves no partial file.
void WriteFileAtomically(const std::string& path, const std::string& content);

// The same without waiting for the disk (no fsync): for the many frames of a playback, where
// a crash may lose frames but never leaves a partial one.
void WriteFrameAtomically(const std::string& path, const std::string& content);

// Several files that belong together: all are written to temporaries first, and only when every
// one succeeded are they renamed into place.
void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace urplan
