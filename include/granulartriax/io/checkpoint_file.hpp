// SPDX-License-Identifier: MIT
// Checkpoint files: a versioned header, the payload and its checksum, written atomically (a
// temporary file, flushed to disk, then renamed), and the search for the newest good one.
#pragma once

#include <granulartriax/core/error.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace granulartriax::io {

/// Layout version of the checkpoint payload; a file of another version is refused.
inline constexpr std::uint32_t checkpoint_version = 1;
/// The first eight bytes of every checkpoint file.
inline constexpr char checkpoint_magic[9] = "GRTXCKPT";
/// magic[8], version u32, byte-order mark u32, payload size u64, checksum u64.
inline constexpr std::size_t checkpoint_header_size = 32;

/// FNV-1a, 64 bits, over 8-byte words (then the tail bytes): detects flipped bits and cut files.
[[nodiscard]] inline std::uint64_t checksum64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const std::uint64_t prime = 0x100000001b3ull;
  std::size_t k = 0;
  for (; k + 8 <= bytes.size(); k += 8) {
    std::uint64_t w;
    std::memcpy(&w, bytes.data() + k, 8);
    h = (h ^ w) * prime;
  }
  for (; k < bytes.size(); ++k) h = (h ^ static_cast<unsigned char>(bytes[k])) * prime;
  return h;
}

namespace detail {
[[noreturn]] inline void fail_errno(const std::string& path, const std::string& what, int err) {
  throw io_error(path, 0, "", what + ": " + std::strerror(err));
}

/// Writes all of `data` to file descriptor fd.
inline void write_all(int fd, const char* data, std::size_t n, const std::string& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail_errno(path, "writing the checkpoint failed", errno);
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}
}  // namespace detail

/// Writes `payload` to `path` atomically: to `path`.tmp, flushed to the disk (fsync), renamed
/// over `path`, the folder flushed too. On any failure (disk full, unwritable folder) throws
/// io_error and removes the temporary file: an older checkpoint is never touched.
inline void write_checkpoint_file(const std::string& path, std::string_view payload) {
  const std::string tmp = path + ".tmp";
  char header[checkpoint_header_size];
  std::memcpy(header, checkpoint_magic, 8);
  const std::uint32_t version = checkpoint_version, bom = 0x01020304u;
  const std::uint64_t size = payload.size(), sum = checksum64(payload);
  std::memcpy(header + 8, &version, 4);
  std::memcpy(header + 12, &bom, 4);
  std::memcpy(header + 16, &size, 8);
  std::memcpy(header + 24, &sum, 8);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) detail::fail_errno(tmp, "cannot create the checkpoint file", errno);
  try {
    detail::write_all(fd, header, sizeof header, tmp);
    detail::write_all(fd, payload.data(), payload.size(), tmp);
    if (::fsync(fd) != 0) detail::fail_errno(tmp, "flushing the checkpoint to disk failed", errno);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    detail::fail_errno(tmp, "closing the checkpoint failed", err);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    detail::fail_errno(path, "renaming the new checkpoint into place failed", err);
  }
  // The rename is durable only once the folder is flushed.
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

/// Reads a checkpoint file and returns its payload. Throws io_error naming the file and what is
/// wrong: cannot be opened or read, not a regular file (a folder, FIFO or device: nothing is read
/// from it), not a checkpoint, another version or byte order, a size other than its header's (cut
/// short, or longer: checked before the payload is allocated), checksum mismatch.
[[nodiscard]] inline std::string read_checkpoint_file(const std::string& path) {
  // Opened without blocking and checked to be a regular file before a byte is read: a FIFO
  // named like a checkpoint would hang the read, a link to /dev/zero fill the memory, a folder
  // fail with no file named.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) detail::fail_errno(path, "cannot open the checkpoint", errno);
  std::string bytes;
  try {
    struct stat st {};
    if (::fstat(fd, &st) != 0) detail::fail_errno(path, "cannot read the checkpoint's file status", errno);
    if (!S_ISREG(st.st_mode))
      throw io_error(path, 0, "",
                     std::string("not a regular file (") +
                         (S_ISDIR(st.st_mode)    ? "a folder"
                          : S_ISFIFO(st.st_mode) ? "a FIFO"
                          : S_ISCHR(st.st_mode)  ? "a character device"
                          : S_ISBLK(st.st_mode)  ? "a block device"
                                                 : "neither a file nor a folder") +
                         "): not a checkpoint");
    // The header first: the payload is allocated only for a file whose size is what it announces
    // (a huge or sparse file named like a checkpoint would otherwise fill the memory).
    char head[checkpoint_header_size] = {};
    std::uint64_t announced = 0;
    if (static_cast<std::uint64_t>(st.st_size) >= checkpoint_header_size &&
        ::pread(fd, head, checkpoint_header_size, 0) == static_cast<ssize_t>(checkpoint_header_size) &&
        std::memcmp(head, checkpoint_magic, 8) == 0) {
      std::memcpy(&announced, head + 16, 8);
      if (announced != static_cast<std::uint64_t>(st.st_size) - checkpoint_header_size)
        throw io_error(path, 0, "",
                       "the header announces " + std::to_string(announced) +
                           " bytes of payload, the file holds " +
                           std::to_string(static_cast<std::uint64_t>(st.st_size) - checkpoint_header_size) +
                           " (cut short?)");
    } else {
      st.st_size = std::min<off_t>(st.st_size, checkpoint_header_size);  // enough to say what it is not
    }
    bytes.resize(static_cast<std::size_t>(st.st_size));
    std::size_t got = 0;
    while (got < bytes.size()) {
      const ssize_t r = ::read(fd, bytes.data() + got, bytes.size() - got);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) detail::fail_errno(path, "reading the checkpoint failed", errno);
      if (r == 0) break;  // shorter than its size said: the checks below name it
      got += static_cast<std::size_t>(r);
    }
    bytes.resize(got);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  if (bytes.size() < checkpoint_header_size || std::memcmp(bytes.data(), checkpoint_magic, 8) != 0)
    throw io_error(path, 0, "", "not a granulartriax checkpoint (no GRTXCKPT header)");
  std::uint32_t version, bom;
  std::uint64_t size, sum;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&bom, bytes.data() + 12, 4);
  std::memcpy(&size, bytes.data() + 16, 8);
  std::memcpy(&sum, bytes.data() + 24, 8);
  if (bom != 0x01020304u) throw io_error(path, 0, "", "written on a machine of the other byte order");
  if (version != checkpoint_version)
    throw io_error(path, 0, "",
                   "checkpoint version " + std::to_string(version) + ", this build reads version " +
                       std::to_string(checkpoint_version));
  if (size != bytes.size() - checkpoint_header_size)
    throw io_error(path, 0, "",
                   "the header announces " + std::to_string(size) + " bytes of payload, the file holds " +
                       std::to_string(bytes.size() - checkpoint_header_size) + " (cut short?)");
  std::string payload = bytes.substr(checkpoint_header_size);
  if (checksum64(payload) != sum) throw io_error(path, 0, "", "checksum mismatch: the checkpoint is corrupt");
  return payload;
}

/// The step in a file name of the form checkpoint_<step>.gtxc (any folder), or std::nullopt when
/// `path` is not named so.
[[nodiscard]] inline std::optional<std::uint64_t> checkpoint_name_step(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  if (name.size() < 17 || name.rfind("checkpoint_", 0) != 0 || path.extension() != ".gtxc")
    return std::nullopt;
  const std::string digits = name.substr(11, name.size() - 11 - 5);
  if (digits.empty() || digits.size() > 19 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return std::stoull(digits);
}

/// Throws io_error unless the step in the name of `path` (when it is named checkpoint_<step>.gtxc)
/// is `step`, the step its content holds: a checkpoint renamed or copied under another step's name
/// would rewind or skip progress on every resume without a word.
inline void require_named_step(const std::string& path, std::uint64_t step) {
  if (const auto named = checkpoint_name_step(path); named && *named != step)
    throw io_error(path, 0, "",
                   "the checkpoint holds step " + std::to_string(step) + ", its name says step " +
                       std::to_string(*named) + " (renamed or copied?): remove it or give it its own name");
}

/// The checkpoint files of folder `dir` named checkpoint_<step>.gtxc, newest (largest step) first.
[[nodiscard]] inline std::vector<std::filesystem::path> list_checkpoints(const std::string& dir) {
  std::vector<std::pair<std::uint64_t, std::filesystem::path>> found;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return {};
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (const auto step = checkpoint_name_step(e.path())) found.emplace_back(*step, e.path());
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::filesystem::path> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

/// The step of a checkpoint file named by checkpoint_path() (as list_checkpoints() returns them).
[[nodiscard]] inline std::uint64_t checkpoint_step(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  return std::stoull(name.substr(11, name.size() - 11 - 5));
}

/// The file name of the checkpoint at `step` in `dir`.
[[nodiscard]] inline std::string checkpoint_path(const std::string& dir, std::uint64_t step) {
  char name[48];
  std::snprintf(name, sizeof name, "checkpoint_%012llu.gtxc", static_cast<unsigned long long>(step));
  return (std::filesystem::path(dir) / name).string();
}

/// The newest checkpoint of `dir` that reads back whole, with what was wrong with each newer one.
struct good_checkpoint {
  std::string path;
  std::string payload;
  std::vector<std::string> rejected;        ///< one message per newer file that failed its checks
  std::vector<std::string> rejected_paths;  ///< those files
};

/// Finds the newest good checkpoint in `dir`; std::nullopt when there is none (`rejected` of
/// the returned value, or `why_none`, says why the others were refused). `accept`, when given,
/// is asked about each checkpoint that reads back whole: "" takes it, anything else is the
/// reason it is refused (another run's checkpoint, say), and the search goes on.
[[nodiscard]] inline std::optional<good_checkpoint> newest_good_checkpoint(
    const std::string& dir, std::vector<std::string>* why_none = nullptr,
    const std::function<std::string(const std::string& path, const std::string& payload)>& accept = {}) {
  good_checkpoint g;
  for (const auto& p : list_checkpoints(dir)) {
    try {
      g.payload = read_checkpoint_file(p.string());
      g.path = p.string();
      if (std::string why = accept ? accept(g.path, g.payload) : std::string(); !why.empty())
        throw io_error(g.path, 0, "", why);
      return g;
    } catch (const io_error& e) {
      g.rejected.push_back(e.what());
      g.rejected_paths.push_back(p.string());
    }
  }
  if (why_none) *why_none = std::move(g.rejected);
  return std::nullopt;
}

}  // namespace granulartriax::io
