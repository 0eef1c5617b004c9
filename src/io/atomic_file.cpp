#include "scanmend/io/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <random>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

std::string errno_text(int err) {
  return std::strerror(err);
}

/// A name no other writer uses at the same time: process id, a per-process counter and a random
/// tag (O_EXCL refuses a collision anyway).
std::filesystem::path temporary_name(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  static const unsigned tag = std::random_device{}();
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  return folder /
         (std::string(".") + path.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
          std::to_string(counter++) + "-" + std::to_string(tag));
}

/// Removes the temporary file and throws ProcessingError naming the destination.
[[noreturn]] void fail(const std::filesystem::path& path, const std::filesystem::path& temp, int fd,
                       const std::string& problem) {
  if (fd >= 0) ::close(fd);
  if (!temp.empty()) ::unlink(temp.c_str());
  throw ProcessingError("cannot write " + path.string() + ": " + problem);
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
  if (path.empty() || !path.has_filename())
    throw ProcessingError("cannot write '" + path.string() + "': not a file name");
  std::filesystem::path temp;
  int fd = -1;
  for (int attempt = 0; attempt < 8 && fd < 0; ++attempt) {
    temp = temporary_name(path);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) fail(path, {}, -1, "cannot create a temporary file (" + errno_text(errno) + ")");

  // Replacing an existing file keeps its permissions.
  struct stat existing {};
  if (::stat(path.c_str(), &existing) == 0 && S_ISREG(existing.st_mode))
    ::fchmod(fd, existing.st_mode & 07777);

  const std::uint8_t* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, temp, fd, errno_text(errno));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail(path, temp, fd, "fsync failed (" + errno_text(errno) + ")");
  const int closed = ::close(fd);
  if (closed != 0) fail(path, temp, -1, "close failed (" + errno_text(errno) + ")");
  if (::rename(temp.c_str(), path.c_str()) != 0)
    fail(path, temp, -1, "cannot rename the temporary file into place (" + errno_text(errno) + ")");
  // Make the rename itself durable; a failure here loses nothing already written.
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  write_file_atomically(path, std::span<const std::uint8_t>(
                                  reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

void check_not_same_file(const std::filesystem::path& output, const std::filesystem::path& input) {
  std::error_code ec;
  if (!std::filesystem::exists(output, ec) || !std::filesystem::exists(input, ec)) return;
  if (std::filesystem::equivalent(output, input, ec) && !ec)
    throw ProcessingError("output " + output.string() + " is the input file " + input.string() +
                          "; refusing to overwrite the input");
}

}  // namespace scanmend
