#include "atomic_file.hpp"

#include <sph/io/fields.hpp>

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace sph::io::detail {

namespace fs = std::filesystem;

namespace {

/// fsync a file or folder; returns 0 or the errno. Filesystems that cannot sync (EINVAL) count as 0.
int sync_path(const fs::path& p, int flags) {
  const int fd = ::open(p.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return errno;
  const int err = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return err == EINVAL || err == EROFS ? 0 : err;
}

}  // namespace

fs::path temporary_path(const fs::path& target) {
  fs::path tmp = target;
  tmp += ".tmp";
  return tmp;
}

void commit_file(const fs::path& tmp, const fs::path& target) {
  if (const int err = sync_path(tmp, O_RDONLY); err != 0)
    throw IoError(fmt::format("cannot sync '{}' to disk: {}", tmp.string(), std::strerror(err)));
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) throw IoError(fmt::format("cannot rename '{}' onto '{}': {}", tmp.string(), target.string(), ec.message()));
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  (void)sync_path(dir, O_RDONLY | O_DIRECTORY);  // best effort: the data are already in place
}

void discard_file(const fs::path& tmp) noexcept {
  std::error_code ec;
  if (fs::is_regular_file(tmp, ec)) fs::remove(tmp, ec);
}

void write_text_atomically(const fs::path& target, std::string_view text, std::string_view what) {
  const fs::path tmp = temporary_path(target);
  try {
    const auto closer = [](std::FILE* fp) { std::fclose(fp); };
    std::unique_ptr<std::FILE, decltype(closer)> f(std::fopen(tmp.c_str(), "wb"), closer);
    if (!f)
      throw IoError(
          fmt::format("{} '{}': cannot create '{}': {}", what, target.string(), tmp.string(), std::strerror(errno)));
    if (std::fwrite(text.data(), 1, text.size(), f.get()) != text.size() || std::fflush(f.get()) != 0)
      throw IoError(
          fmt::format("{} '{}': cannot write '{}': {}", what, target.string(), tmp.string(), std::strerror(errno)));
    if (std::fclose(f.release()) != 0)
      throw IoError(
          fmt::format("{} '{}': cannot close '{}': {}", what, target.string(), tmp.string(), std::strerror(errno)));
    commit_file(tmp, target);
  } catch (...) {
    discard_file(tmp);
    throw;
  }
}

}  // namespace sph::io::detail
