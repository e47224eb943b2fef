// SPDX-License-Identifier: MIT
// The tool's side of checkpoints: SIGINT/SIGTERM ask the runs to stop at the end of a step
// (a second signal exits at once), and the note a checkpoint carries to rebuild the run's config.
#pragma once

#include "config_reader.hpp"
#include "output_folder.hpp"
#include "tool_support.hpp"

#include <granulartriax/io/checkpoint_file.hpp>
#include <granulartriax/triaxial/checkpoint_fields.hpp>

#include <signal.h>

#include <atomic>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>

namespace granulartriax::tool {

namespace detail {
inline std::atomic<int> stop_signal{0};

inline void on_stop_signal(int sig) {
  if (stop_signal.exchange(sig) != 0) {
    // The second signal: no more waiting for the end of a step.
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}
}  // namespace detail

/// From now on SIGINT and SIGTERM set the stop flag instead of killing the process; SIGXFSZ is
/// ignored so that a file-size limit shows as a write error, not a silent death.
inline void install_stop_handlers() {
  static_assert(std::atomic<int>::is_always_lock_free,
                "the stop flag must be lock-free to be set in a signal handler");
  struct sigaction a {};
  a.sa_handler = detail::on_stop_signal;
  sigemptyset(&a.sa_mask);
  a.sa_flags = SA_RESTART;  // a write interrupted by the signal goes on
  sigaction(SIGINT, &a, nullptr);
  sigaction(SIGTERM, &a, nullptr);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGXFSZ, &ignore, nullptr);
}

/// The signal that asked to stop, 0 while none did.
[[nodiscard]] inline int stop_signal() { return detail::stop_signal.load(std::memory_order_relaxed); }

/// What `run` needs to rebuild a run's config from its checkpoint.
struct run_invocation {
  std::string specimen = "mono3", size = "paper";
  std::string config_path;             ///< as given (for messages)
  std::string config_text;             ///< the file's content at the start of the run
  int threads = 0;                     ///< as run (the paper command runs one thread per specimen)
  std::vector<std::string> overrides;  ///< --set KEY=VALUE, applied after the config, in order
};

inline std::string encode(const run_invocation& r) {
  return "granulartriax run 1\nspecimen=" + r.specimen + "\nsize=" + r.size + "\nconfig=" + r.config_path +
         "\nthreads=" + std::to_string(r.threads) + "\n" +
         [&r] {
           std::string sets;
           for (const auto& o : r.overrides)
             sets += "set=" + o + "\n";  // one line each: --set refuses newlines
           return sets;
         }() +
         "---\n" + r.config_text;
}

/// Throws error when `note` was not written by encode().
inline run_invocation decode_invocation(const std::string& note, const std::string& source) {
  std::istringstream in(note);
  std::string line;
  if (!std::getline(in, line) || line != "granulartriax run 1")
    throw error(source + ": the checkpoint was not written by `granulartriax run` or `paper`");
  run_invocation r;
  while (std::getline(in, line) && line != "---") {
    const auto eq = line.find('=');
    const std::string key = line.substr(0, eq), value = eq == std::string::npos ? "" : line.substr(eq + 1);
    if (key == "specimen")
      r.specimen = value;
    else if (key == "size")
      r.size = value;
    else if (key == "config")
      r.config_path = value;
    else if (key == "set")
      r.overrides.push_back(value);
    else if (key == "threads") {
      try {
        r.threads = std::stoi(value);
      } catch (const std::exception&) {
        r.threads = -1;
      }
      if (r.threads < 0 || r.threads > max_threads)
        throw error(source + ": the checkpoint's run note has threads = '" + printable_excerpt(value) +
                    "', not a count in [0, " + std::to_string(max_threads) + "]");
    }
  }
  const std::size_t at = note.find("\n---\n");
  if (at == std::string::npos) throw error(source + ": the checkpoint's run note is incomplete");
  r.config_text = note.substr(at + 5);
  return r;
}

/// The largest invocation a folder records [bytes]: the config and its --set options.
inline constexpr std::uintmax_t max_invocation_bytes = max_config_bytes + (std::uintmax_t(1) << 16);

/// Writes `r` as the invocation of the run of `dir` (output_folder.hpp, invocation_file_name): a
/// checkpoint whose note differs is another run's, and is never resumed there.
inline void write_folder_invocation(const std::string& dir, const run_invocation& r) {
  write_text_file((std::filesystem::path(dir) / invocation_file_name).string(), encode(r));
}

/// Throws usage_error when `r` cannot be recorded whole: a config path with a line break (the note
/// is one line per field) or options beyond max_invocation_bytes. Call before a folder is claimed.
inline void require_recordable(const run_invocation& r) {
  for (const char ch : r.config_path)
    if (static_cast<unsigned char>(ch) < 0x20)
      throw usage_error("the config file's path '" + printable_excerpt(r.config_path) +
                        "' holds a control character; rename the file");
  if (encode(r).size() > max_invocation_bytes)
    throw usage_error("the config and --set options hold more than " + std::to_string(max_invocation_bytes) +
                      " bytes, more than a checkpoint records");
}

/// The `accept` of io::newest_good_checkpoint for a run whose invocation is `want` (encode(), read
/// from `source`): refuses a checkpoint whose note holds another, saying what differs "from"
/// `whose` ("this `paper` command's").
inline std::function<std::string(const std::string&, const std::string&)>
same_run_as(const std::string& want, const std::string& source, const std::string& whose) {
  const run_invocation is = decode_invocation(want, source);  // throws for a file no run wrote
  return [want, is, whose](const std::string& checkpoint, const std::string& payload) -> std::string {
    std::string note;
    try {
      note = triaxial::checkpoint_note(payload, checkpoint);
    } catch (const std::exception& e) {
      return e.what();
    }
    if (note == want) return "";
    std::string what;
    try {
      const run_invocation was = decode_invocation(note, checkpoint);
      what = was.specimen != is.specimen         ? "specimen " + was.specimen + ", not " + is.specimen
             : was.size != is.size               ? "size " + was.size + ", not " + is.size
             : was.config_path != is.config_path ? "its config file is another"
             : was.config_text != is.config_text ? "its config differs"
                                                 : "its --set options or threads differ";
    } catch (const std::exception&) {
      return "a checkpoint not written by `granulartriax run` or `paper`";
    }
    return "a checkpoint of another run: " + what + " from " + whose;
  };
}

/// same_run_as() for the folder `dir`, from its invocation file. A folder without the file (made
/// by a tool from before it) accepts any checkpoint.
inline std::function<std::string(const std::string&, const std::string&)>
same_run_as_folder(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / invocation_file_name).string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return {};
  if (!std::filesystem::is_regular_file(path, ec))
    throw error(path + " is not the invocation file a run writes: remove it, or choose another folder");
  return same_run_as(read_bounded_text(path, max_invocation_bytes, "invocation"), path,
                     "the one this folder was started with (" + path + ")");
}

/// The config of an invocation, as `run` builds it.
inline run_config config_of(const run_invocation& r) {
  run_config c = preset(r.specimen, r.size);
  if (!r.config_path.empty()) apply_config(r.config_text, r.config_path, c);
  apply_overrides(r.overrides, c);
  if (r.threads != 0) c.test.threads = r.threads;
  return c;
}

}  // namespace granulartriax::tool
