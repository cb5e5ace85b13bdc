#include "src/platform/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "src/core/types.h"
#include "src/platform/interrupt.h"

namespace urplan {
namespace {

[[noreturn]] void Fail(const std::string& path, int error) {
  throw InputError("cannot write '" + path + "': " + std::strerror(error));
}

// Writes `content` to a new temporary file beside `path` and returns the temporary's name.
std::string WriteTemporary(const std::string& path, const std::string& content, bool sync) {
  const std::filesystem::path target(path);
  std::string temp =
      (target.parent_path() / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  const int fd = mkstemp(temp.data());
  if (fd < 0) Fail(path, errno);
  std::size_t written = 0;
  int error = 0;
  while (written < content.size() && error == 0) {
    const ssize_t n = write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      error = errno;
    } else {
      written += static_cast<std::size_t>(n);
    }
  }
  // Readable by all like a file made with the usual umask, instead of mkstemp's 0600.
  if (error == 0 && fchmod(fd, 0644) != 0) error = errno;
  if (error == 0 && sync && fsync(fd) != 0) error = errno;
  if (close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    unlink(temp.c_str());
    Fail(path, error);
  }
  return temp;
}

}  // namespace

std::string ReadFileBytes(const std::string& path, std::size_t max_bytes) {
  struct stat info;
  if (stat(path.c_str(), &info) != 0) {
    const std::string message = path + ": cannot be read: " + std::strerror(errno);
    if (errno == ENOENT) throw MissingFileError(message);
    throw InputError(message);
  }
  if (S_ISDIR(info.st_mode)) throw InputError(path + ": is a folder, not a file");
  if (!S_ISREG(info.st_mode)) throw InputError(path + ": is not a regular file");
  if (static_cast<std::uint64_t>(info.st_size) > max_bytes) {
    throw InputError(path + ": " + std::to_string(info.st_size >> 20) + " MiB, more than the " +
                     std::to_string(max_bytes >> 20) + " MiB urplan reads from one input file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot be read");
  return bytes.str();
}

void CreateFolder(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path)) {
    throw InputError("cannot create the folder '" + path +
                     "': " + (ec ? ec.message() : "a file of that name is in the way"));
  }
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  WriteFilesAtomically({{path, content}});
}

void WriteFrameAtomically(const std::string& path, const std::string& content) {
  // SIGINT/SIGTERM wait until the temporary is renamed or removed.
  const BlockInterrupts blocked;
  const std::string temp = WriteTemporary(path, content, false);
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    unlink(temp.c_str());
    Fail(path, error);
  }
}

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  // SIGINT/SIGTERM wait until every temporary is renamed or removed: an interrupted urplan
  // leaves all the files or none, and no temporaries.
  const BlockInterrupts blocked;
  std::vector<std::string> temps;
  try {
    for (const auto& [path, content] : files) temps.push_back(WriteTemporary(path, content, true));
  } catch (...) {
    for (const auto& temp : temps) unlink(temp.c_str());
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (std::rename(temps[i].c_str(), files[i].first.c_str()) != 0) {
      const int error = errno;
      for (std::size_t k = i; k < temps.size(); ++k) unlink(temps[k].c_str());
      Fail(files[i].first, error);
    }
  }
}

}  // namespace urplan
