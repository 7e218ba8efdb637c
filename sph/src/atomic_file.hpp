#pragma once
/// Internal to sph/io: replacing a file atomically (write a temporary, sync it, rename it).
#include <filesystem>
#include <string_view>

namespace sph::io::detail {

/// The temporary a write goes to before it replaces `target`: `target + ".tmp"`.
std::filesystem::path temporary_path(const std::filesystem::path& target);

/// Flush `tmp` to disk, rename it onto `target` (atomic on POSIX), flush the folder. Throws IoError.
void commit_file(const std::filesystem::path& tmp, const std::filesystem::path& target);

/// Remove `tmp` if it exists, ignoring errors (cleanup after a failed write).
void discard_file(const std::filesystem::path& tmp) noexcept;

/// Write `text` to `target` through a temporary; an existing `target` stays intact on any error.
void write_text_atomically(const std::filesystem::path& target, std::string_view text, std::string_view what);

}  // namespace sph::io::detail
