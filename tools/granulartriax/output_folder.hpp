// SPDX-License-Identifier: MIT
// An output folder belongs to one run. Its lock file, DIR/.granulartriax-run, is held with
// flock() for as long as the run's process lives (the kernel lets go of it on any exit, SIGKILL
// included) and holds that process's pid, so a second run into the folder is refused at once,
// naming the first. A new run refuses a folder holding anything: an earlier run's outputs
// (`--overwrite` clears them first) or files no run wrote (never cleared; the lock file marks a
// folder a run made).
#pragma once

#include <granulartriax/core/error.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace granulartriax::tool {

/// The name of the lock file in an output folder.
inline constexpr const char* output_lock_name = ".granulartriax-run";

/// The names in `dir` besides the lock file, sorted (none when it does not exist).
[[nodiscard]] inline std::vector<std::string> folder_entries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().filename() != output_lock_name) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// Up to three of `names`, for a message.
[[nodiscard]] inline std::string some_of(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t k = 0; k < names.size() && k < 3; ++k) text += (k ? ", " : "") + names[k];
  if (names.size() > 3) text += ", … (" + std::to_string(names.size()) + " in all)";
  return text;
}

/// Whether the names of a folder's entries look like a run's outputs (so --overwrite may clear
/// them even without a lock file: folders of runs before the lock existed).
[[nodiscard]] inline bool looks_like_run_outputs(const std::vector<std::string>& names) {
  for (const char* mark : {"run_summary.toml", "record.csv", "consolidated.csv", "checkpoints"})
    if (std::find(names.begin(), names.end(), mark) != names.end()) return true;
  return false;
}

/// The lock of one output folder, held while this object lives.
class output_folder_lock {
public:
  /// Creates `dir` if need be and locks it. Throws error when another process (or another lock
  /// of this one) holds it, naming the holder's pid.
  explicit output_folder_lock(const std::string& dir) : m_dir(dir) {
    namespace fs = std::filesystem;
    const fs::path lock = fs::path(dir) / output_lock_name;
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
      throw error(dir + " is not a folder: choose another output folder");
    m_made_by_a_run = fs::exists(lock, ec);
    fs::create_directories(dir, ec);
    if (ec) throw error("cannot create the output folder " + dir + ": " + ec.message());
    m_fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (m_fd < 0) throw error("cannot open the lock file " + lock.string() + ": " + std::strerror(errno));
    if (::flock(m_fd, LOCK_EX | LOCK_NB) != 0) {
      const int why = errno;
      char buf[32] = {};
      const ssize_t n = ::pread(m_fd, buf, sizeof buf - 1, 0);
      ::close(m_fd);
      m_fd = -1;
      if (why != EWOULDBLOCK) throw error("cannot lock " + lock.string() + ": " + std::strerror(why));
      std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("?");
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      throw error(dir + " is in use by another granulartriax run (pid " + holder +
                  "): wait for it to end, or choose another output folder");
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(m_fd, 0) != 0 ||
        ::pwrite(m_fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size()))
      throw error("cannot write the lock file " + lock.string() + ": " + std::strerror(errno));
  }
  output_folder_lock(output_folder_lock&& o) noexcept
      : m_dir(std::move(o.m_dir)), m_fd(std::exchange(o.m_fd, -1)), m_made_by_a_run(o.m_made_by_a_run) {}
  output_folder_lock& operator=(output_folder_lock&&) = delete;
  output_folder_lock(const output_folder_lock&) = delete;
  output_folder_lock& operator=(const output_folder_lock&) = delete;
  ~output_folder_lock() {
    if (m_fd >= 0) ::close(m_fd);  // releases the lock
  }

  [[nodiscard]] const std::string& dir() const noexcept { return m_dir; }

  /// For a new run: refuses a folder holding anything, or with `overwrite` empties one that a
  /// run made (the lock file stays). Throws error naming some of what it holds and how to go on;
  /// files no run wrote are never removed.
  void require_empty(bool overwrite) const {
    namespace fs = std::filesystem;
    const auto names = folder_entries(m_dir);
    if (names.empty()) return;
    if (overwrite) {
      if (!m_made_by_a_run && !looks_like_run_outputs(names))
        throw error("--overwrite: " + m_dir + " holds files no granulartriax run wrote (" + some_of(names) +
                    "); they are left as they are: choose another output folder");
      for (const auto& name : names) {
        std::error_code ec;
        fs::remove_all(fs::path(m_dir) / name, ec);
        if (ec)
          throw error("--overwrite: cannot remove " + (fs::path(m_dir) / name).string() + ": " +
                      ec.message());
      }
      return;
    }
    const fs::path checkpoints = fs::path(m_dir) / "checkpoints";
    std::error_code ec;
    if (fs::is_directory(checkpoints, ec)) {
      const auto found = folder_entries(checkpoints);
      if (!found.empty())
        throw error(checkpoints.string() + " holds checkpoints of an earlier run (" + found.front() +
                    "): resume it with `granulartriax run --resume " + m_dir +
                    "`, or start anew with --overwrite");
    }
    throw error(m_dir + " holds the outputs of an earlier run or other files (" + some_of(names) +
                "): --overwrite clears a run's outputs first, or choose another output folder");
  }

private:
  std::string m_dir;
  int m_fd = -1;
  bool m_made_by_a_run = false;  ///< the lock file was there before this lock
};

}  // namespace granulartriax::tool
