// SPDX-License-Identifier: MIT
// The figure scripts of `report` and `study` (Python with matplotlib): where they are, and
// running one as a child process.
#pragma once

#include "tool_support.hpp"

#include <granulartriax/core/error.hpp>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace granulartriax::tool {

/// The Python the figures are drawn with unless --python says otherwise: the one CMake found
/// (Debian's /usr/bin/python3 first), else python3 on the PATH.
[[nodiscard]] inline std::string default_python() {
#ifdef GRANULARTRIAX_PYTHON
  return GRANULARTRIAX_PYTHON;
#else
  return "python3";
#endif
}

/// The folder of the figure scripts `names`: --scripts (`given`), $GRANULARTRIAX_SCRIPTS, the
/// installed share/granulartriax/scripts beside the executable's bin/, then the source tree it
/// was built from. Throws usage_error for a `given` folder without them, config_error when none has them.
[[nodiscard]] inline std::filesystem::path scripts_folder(const std::string& given,
                                                          const std::vector<std::string>& names) {
  namespace fs = std::filesystem;
  std::string listed;
  for (const auto& n : names) listed += (listed.empty() ? "" : " and ") + n;
  auto has = [&](const fs::path& p) {
    std::error_code ec;
    for (const auto& n : names)
      if (!fs::is_regular_file(p / n, ec)) return false;
    return true;
  };
  std::vector<fs::path> tried;
  if (!given.empty()) {
    if (!has(given)) throw usage_error("--scripts " + given + ": no " + listed + " there");
    return given;
  }
  if (const char* env = std::getenv("GRANULARTRIAX_SCRIPTS"); env && *env) tried.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) tried.push_back(exe.parent_path().parent_path() / "share" / "granulartriax" / "scripts");
#ifdef GRANULARTRIAX_SOURCE_SCRIPTS
  tried.emplace_back(GRANULARTRIAX_SOURCE_SCRIPTS);
#endif
  for (const auto& p : tried)
    if (has(p)) return p;
  std::string list;
  for (const auto& p : tried) list += (list.empty() ? "" : ", ") + p.string();
  throw config_error("the figure scripts (" + listed + ") are not found (looked in: " + list +
                     "); give --scripts DIR, or --no-figures");
}

/// Runs `argv` (no shell), its output going to ours; returns its exit status (or 128 + signal).
inline int run_program(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 127;
}

/// Throws config_error when `python` cannot import matplotlib; `written` says what is there without the
/// figures.
inline void require_matplotlib(const std::string& python, const std::string& written) {
  if (run_program({python, "-c", "import matplotlib"}) != 0)
    throw config_error(
        python +
        " cannot import matplotlib (Debian: apt-get install python3-matplotlib; or give --python "
        "PATH, or --no-figures). " +
        written + "; only the figures are missing");
}

}  // namespace granulartriax::tool
