// SPDX-License-Identifier: MIT
// An output folder belongs to one run. The folder is held with flock() for as long as the run's
// process lives (the kernel lets go of it on any exit, SIGKILL included), and DIR/.granulartriax-run
// holds that process's pid, so a second run into the folder is refused at once, naming the first;
// DIR/.granulartriax-invocation records what the run was started with (checkpointing.hpp).
// A new run refuses a folder holding anything but those two files: an earlier run's outputs
// (`--overwrite` removes them first) or files no run wrote (never removed, --overwrite or not).
#pragma once

#include "tool_support.hpp"

#include <granulartriax/core/error.hpp>
#include <granulartriax/io/checkpoint_file.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace granulartriax::tool {

/// The name of the lock file in an output folder.
inline constexpr const char* output_lock_name = ".granulartriax-run";

/// The name of the file that records the invocation a folder's run was started with
/// (checkpointing.hpp, write_folder_invocation()).
inline constexpr const char* invocation_file_name = ".granulartriax-invocation";

/// The names in `dir` besides the lock and invocation files, sorted (none when it does not
/// exist). (A new run rewrites the invocation file; alone, it is no earlier run's output.)
[[nodiscard]] inline std::vector<std::string> folder_entries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().filename() != output_lock_name && e.path().filename() != invocation_file_name)
      names.push_back(e.path().filename().string());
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

/// Whether `name` is a file a run or `report` writes into a test's folder (so --overwrite may
/// remove it): the record, the summaries, the snapshots and contacts, the checkpoints, the
/// analyses and figures of `report`, and the temporaries of an interrupted write.
[[nodiscard]] inline bool written_by_a_run(const std::string& name) {
  const auto starts = [&](const char* p) { return name.rfind(p, 0) == 0; };
  const auto ends = [&](const char* p) {
    const std::string s(p);
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  for (const char* exact :
       {"record.csv", "consolidated.csv", "run_summary.toml", "membrane_balance.csv", "checkpoints",
        "pressure_evolution.csv", "strain.csv", "table2.csv", "results.md", "report.log", "summary.csv"})
    if (name == exact) return true;
  if (starts("particles_stroke_") || starts("membrane_contacts_stroke_") || starts("pressure_stroke_") ||
      starts("strain_"))
    return true;
  return ends(".tmp") || ends(".png");
}

/// The lock of one output folder, held while this object lives: flock() on the folder itself,
/// so that nothing is written into a folder before it is accepted; the holder's pid goes into
/// DIR/.granulartriax-run once it is (claim()).
class output_folder_lock {
public:
  /// Creates `dir` if need be and locks it. Throws error when another process (or another lock
  /// of this one) holds it, naming the holder's pid.
  explicit output_folder_lock(const std::string& dir) : m_dir(dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
      throw error(dir + " is not a folder: choose another output folder");
    fs::create_directories(dir, ec);
    if (ec) throw error("cannot create the output folder " + dir + ": " + ec.message());
    m_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (m_fd < 0) throw error("cannot open the output folder " + dir + ": " + std::strerror(errno));
    if (::flock(m_fd, LOCK_EX | LOCK_NB) != 0) {
      const int why = errno;
      ::close(m_fd);
      m_fd = -1;
      if (why != EWOULDBLOCK) throw error("cannot lock the output folder " + dir + ": " + std::strerror(why));
      std::ifstream in(fs::path(dir) / output_lock_name);
      std::string holder;
      std::getline(in, holder);
      throw error(dir + " is in use by another granulartriax run (pid " + (holder.empty() ? "?" : holder) +
                  "): wait for it to end, or choose another output folder");
    }
  }
  output_folder_lock(output_folder_lock&& o) noexcept
      : m_dir(std::move(o.m_dir)), m_fd(std::exchange(o.m_fd, -1)) {}
  output_folder_lock& operator=(output_folder_lock&&) = delete;
  output_folder_lock(const output_folder_lock&) = delete;
  output_folder_lock& operator=(const output_folder_lock&) = delete;
  ~output_folder_lock() {
    if (m_fd >= 0) ::close(m_fd);  // releases the lock
  }

  [[nodiscard]] const std::string& dir() const noexcept { return m_dir; }

  /// Marks the folder as this run's: its pid into DIR/.granulartriax-run, for the message a
  /// second run gets. Call it once the folder is accepted.
  void claim() const {
    write_text_file((std::filesystem::path(m_dir) / output_lock_name).string(),
                    std::to_string(::getpid()) + "\n");
  }

  /// For a new run: refuses a folder holding anything (naming some of it and how to go on), or
  /// with `overwrite` a folder holding anything a run did not write; with `overwrite` and only a
  /// run's files, checks them (clear() removes them). Nothing is removed here.
  void require_empty(bool overwrite) const {
    namespace fs = std::filesystem;
    const auto names = folder_entries(m_dir);
    if (names.empty()) return;
    std::vector<std::string> foreign;
    for (const auto& name : names)
      if (!written_by_a_run(name)) foreign.push_back(name);
    if (!foreign.empty())
      throw error(m_dir + " holds files no granulartriax run wrote (" + some_of(foreign) +
                  "); they are never removed: choose another output folder");
    if (overwrite) return;
    const auto found = io::list_checkpoints((fs::path(m_dir) / "checkpoints").string());
    if (!found.empty())
      throw error((fs::path(m_dir) / "checkpoints").string() + " holds checkpoints of an earlier run (" +
                  found.front().filename().string() + "): resume it with `granulartriax run --resume " +
                  m_dir + "`, or start anew with --overwrite");
    throw error(m_dir + " holds the outputs of an earlier run (" + some_of(names) +
                "): --overwrite removes them first, or choose another output folder");
  }

  /// Removes a run's files from the folder (require_empty(true) checked that nothing else is
  /// there). Throws error naming a file it cannot remove.
  void clear() const {
    namespace fs = std::filesystem;
    for (const auto& name : folder_entries(m_dir)) {
      if (!written_by_a_run(name)) continue;
      std::error_code ec;
      fs::remove_all(fs::path(m_dir) / name, ec);
      if (ec)
        throw error("--overwrite: cannot remove " + (fs::path(m_dir) / name).string() + ": " + ec.message());
    }
  }

private:
  std::string m_dir;
  int m_fd = -1;
};

}  // namespace granulartriax::tool
