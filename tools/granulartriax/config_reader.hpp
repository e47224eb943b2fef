// SPDX-License-Identifier: MIT
// The reader of `granulartriax run`'s config files and --set overrides: TOML into a run_config,
// naming the file, line and key of anything wrong, and where each key given was set.
#pragma once

#include "run_config.hpp"
#include "tool_support.hpp"

#include <granulartriax/core/error.hpp>

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace granulartriax::tool {

namespace detail {

inline std::string where(const std::string& file, const toml::node& n) {
  return file + ":" + std::to_string(n.source().begin.line);
}

inline void read_layers(const std::string& file, const toml::node& n, run_config& c) {
  const toml::array* a = n.as_array();
  if (!a || !a->is_array_of_tables())
    throw config_error(where(file, n) + ": specimen.layers must be an array of tables ([[specimen.layers]])");
  std::vector<triaxial::specimen_layer> layers;
  for (const auto& e : *a) {
    triaxial::specimen_layer l;
    l.share = a->size() == 1 ? 1 : 0;
    bool has_share = a->size() == 1, has_diameter = false;
    for (const auto& [key, value] : *e.as_table()) {
      const std::string k(key.str());
      real* target = k == "diameter"       ? &l.diameter
                     : k == "diameter_max" ? &l.diameter_max
                     : k == "share"        ? &l.share
                                           : nullptr;
      if (!target)
        throw config_error(where(file, value) + ": unknown key 'specimen.layers." + k +
                           "' (diameter, diameter_max, share)");
      if (std::string m =
              real_from(value, *target, k == "diameter_max" ? check::non_negative : check::positive);
          !m.empty())
        throw config_error(where(file, value) + ": specimen.layers." + k + " " + m);
      has_share |= k == "share";
      has_diameter |= k == "diameter";
    }
    if (!has_diameter) throw config_error(where(file, e) + ": a [[specimen.layers]] entry needs a diameter");
    if (!has_share) throw config_error(where(file, e) + ": with several layers, each needs a share");
    layers.push_back(l);
  }
  if (layers.empty()) throw config_error(where(file, n) + ": specimen.layers is empty");
  c.test.specimen.layers = layers;
  c.origin["specimen.layers"] = where(file, n);
}

inline void read_table(const std::string& file, const toml::table& t, const std::string& prefix,
                       run_config& c, const std::map<std::string, const config_key*>& by_name) {
  for (const auto& [key, value] : t) {
    const std::string name = prefix + std::string(key.str());
    if (name == "specimen.layers") {
      read_layers(file, value, c);
      continue;
    }
    if (const toml::table* sub = value.as_table()) {
      if (prefix.empty() &&
          (name == "specimen" || name == "material" || name == "time" || name == "consolidate" ||
           name == "membrane" || name == "confine" || name == "shear" || name == "checks")) {
        read_table(file, *sub, name + ".", c, by_name);
        continue;
      }
      throw config_error(where(file, value) + ": unknown section '" + name + "'");
    }
    const auto it = by_name.find(name);
    if (it == by_name.end())
      throw config_error(where(file, value) + ": unknown key '" + name + "' (see granulartriax run --help)");
    if (std::string m = it->second->set(c, value); !m.empty())
      throw config_error(where(file, value) + ": " + name + " " + m);
    c.origin[name] = where(file, value);
  }
}

/// The first place in `text` where toml++ 3.3 (Debian 12) would break, as "LINE:COLUMN: what",
/// or "" when there is none. Two defects of that version's parser, both found by
/// fuzz/fuzz_run_config.cpp, are kept from it this way:
///  - a table header whose key does not start with a key character ("[=", "[[[1]]]", "[" at the
///    end of a line) enters its key parser in violation of the parser's precondition: an
///    assertion failure without NDEBUG, __builtin_assume(false) under clang (fixed upstream in
///    toml++ pull request 301);
///  - a non-ASCII character where the parser asks whether it is whitespace (after a value, in a
///    bare value such as `x = 9.ƚ`, after a line-ending backslash in a multi-line string) reaches
///    a TOML_UNREACHABLE (__builtin_unreachable) in is_non_ascii_horizontal_whitespace for most
///    code points from U+00A1: undefined behaviour in every build.
/// TOML allows non-ASCII characters only in strings and comments, so rejecting them elsewhere
/// turns away no valid file. Strings, comments and the brackets of array values are skipped, so
/// that a '[' inside them is not taken for a header.
inline std::string toml_precheck(std::string_view text) {
  enum class in { none, basic, literal, ml_basic, ml_literal, comment } state = in::none;
  std::size_t depth = 0;   // open '[' and '{' of values
  bool line_start = true;  // only blanks so far on this line
  auto at = [&](std::size_t j, const std::string& what) {
    std::size_t line = 1, start = 0;
    for (std::size_t k = 0; k < j; ++k)
      if (text[k] == '\n') ++line, start = k + 1;
    return std::to_string(line) + ":" + std::to_string(j - start + 1) + ": " + what;
  };
  auto is_key_start = [](char k) {
    return (k >= 'A' && k <= 'Z') || (k >= 'a' && k <= 'z') || (k >= '0' && k <= '9') || k == '_' ||
           k == '-' || k == '"' || k == '\'' || k == ']';
  };
  auto is_blank = [](char k) { return k == ' ' || k == '\t' || k == '\r'; };
  auto non_ascii = [](char k) { return static_cast<unsigned char>(k) >= 0x80; };
  const std::size_t n = text.size();
  for (std::size_t i = text.starts_with("\xEF\xBB\xBF") ? 3 : 0; i < n; ++i) {
    const char ch = text[i];
    const std::string_view rest = text.substr(i);
    if (ch == '\n') {
      line_start = true;
      if (state == in::comment || state == in::basic || state == in::literal) state = in::none;
      continue;
    }
    switch (state) {
    case in::comment:
      continue;
    case in::basic:
      if (ch == '\\')
        ++i;
      else if (ch == '"')
        state = in::none;
      continue;
    case in::literal:
      if (ch == '\'') state = in::none;
      continue;
    case in::ml_basic:
      if (ch == '\\') {  // a line-ending backslash: toml++ skips the whitespace that follows
        std::size_t j = i + 1;
        while (j < n && is_blank(text[j])) ++j;
        if (j < n && text[j] == '\n') {
          while (j < n && (is_blank(text[j]) || text[j] == '\n')) ++j;
          if (j < n && non_ascii(text[j]))
            return at(
                j, "a non-ASCII character after a line-ending backslash (toml++ 3.3 cannot read it there)");
        }
        ++i;
      } else if (rest.starts_with("\"\"\"")) {
        state = in::none, i += 2;
      }
      continue;
    case in::ml_literal:
      if (rest.starts_with("\'\'\'")) state = in::none, i += 2;
      continue;
    case in::none:
      break;
    }
    if (is_blank(ch)) continue;
    if (non_ascii(ch)) return at(i, "a non-ASCII character outside a string or a comment");
    const bool header = line_start && depth == 0 && ch == '[';
    line_start = false;
    if (header) {
      std::size_t j = i + 1;
      if (j < n && text[j] == '[') ++j;
      while (j < n && (text[j] == ' ' || text[j] == '\t')) ++j;
      if (j < n && !is_key_start(text[j]))
        return at(j, "a table header needs a key: [section] or [[section.array]]");
      i = j - 1;  // the key, with its quotes, is read by the loop
      continue;
    }
    if (rest.starts_with("\"\"\""))
      state = in::ml_basic, i += 2;
    else if (rest.starts_with("\'\'\'"))
      state = in::ml_literal, i += 2;
    else if (ch == '"')
      state = in::basic;
    else if (ch == '\'')
      state = in::literal;
    else if (ch == '#')
      state = in::comment;
    else if (ch == '[' || ch == '{')
      ++depth;
    else if ((ch == ']' || ch == '}') && depth > 0)
      --depth;
  }
  return "";
}

}  // namespace detail

/// The TOML text `text` (named `file` in messages) parsed, after the checks toml++ leaves out
/// (detail::toml_precheck). Throws config_error naming the file, line and column of a syntax error.
[[nodiscard]] inline toml::table parse_toml_text(const std::string& text, const std::string& file) {
  if (const std::string at = detail::toml_precheck(text); !at.empty()) throw config_error(file + ":" + at);
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw config_error(file + ":" + std::to_string(e.source().begin.line) + ":" +
                       std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
}

/// Applies the TOML text `text` (named `file` in messages) to `c`. Throws config_error naming
/// the file, line and key of a syntax error, an unknown key, a wrong type or an impossible value.
inline void apply_config(const std::string& text, const std::string& file, run_config& c) {
  const toml::table t = parse_toml_text(text, file);
  std::map<std::string, const config_key*> by_name;
  for (const auto& k : config_keys()) by_name[k.name] = &k;
  detail::read_table(file, t, "", c, by_name);
}

/// Applies each `KEY=VALUE` of `overrides` (the command line's --set, in order) to `c`, as if it
/// were a line `KEY = VALUE` of a config file named "--set KEY=VALUE". Throws config_error for a
/// missing '=', a newline, or whatever apply_config refuses.
inline void apply_overrides(const std::vector<std::string>& overrides, run_config& c) {
  for (const auto& o : overrides) {
    const std::string where = "--set " + o;
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw config_error(where + ": expected KEY=VALUE, e.g. confine.pressure=50e3");
    if (o.find_first_of("\r\n") != std::string::npos)
      throw config_error(where + ": a value on one line only");
    apply_config(o.substr(0, eq) + " = " + o.substr(eq + 1) + "\n", where, c);
  }
}

/// Where the keys a message names were set, "FILE:LINE: key" joined by ", ", or "" when it names
/// none that a file or --set gave: how the protocol's checks across keys ("stroke 0.09 m would
/// crush the specimen of height 0.08 m") point at the lines to change. A key is named in a
/// message by its whole name, its last part ("stroke") or its section and last part joined by
/// '_' ("membrane_particle_radius"), as a whole word; the layers also as "layer", the snapshot
/// strokes as "snapshot stroke".
inline std::string locate_keys(const run_config& c, std::string_view message) {
  const auto word_char = [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_';
  };
  const auto names_word = [&](std::string_view w) {
    for (std::size_t at = message.find(w); at != std::string_view::npos; at = message.find(w, at + 1)) {
      const std::size_t end = at + w.size();
      if ((at == 0 || !word_char(message[at - 1])) && (end == message.size() || !word_char(message[end])))
        return true;
    }
    return false;
  };
  std::string out;
  for (const auto& [key, place] : c.origin) {
    std::vector<std::string> words{key};
    const auto dot = key.rfind('.');
    if (dot != std::string::npos) {
      words.push_back(key.substr(dot + 1));
      words.push_back(key.substr(0, dot) + "_" + key.substr(dot + 1));
    }
    if (key == "specimen.layers") words.emplace_back("layer");
    if (key == "shear.snapshot_strokes") words.emplace_back("snapshot stroke");
    for (const auto& w : words)
      if (names_word(w)) {
        out += (out.empty() ? "" : ", ") + place + ": " + key;
        break;
      }
  }
  return out;
}

/// The largest config file read [bytes]: the paper's configs are under 2 kB; a bigger file is not
/// a config (and a checkpoint keeps the config's text in its note).
inline constexpr std::uintmax_t max_config_bytes = std::uintmax_t(1) << 20;

/// The text of `path` (a file, a pipe, /dev/stdin), `what` it is in messages ("config"). Throws
/// io_error when it cannot be read, is a folder or holds more than `max_bytes` (read up to one
/// byte past them, so that a huge or endless file is never read whole).
inline std::string read_bounded_text(const std::string& path, std::uintmax_t max_bytes,
                                     const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw io_error(path, 0, "", "the " + what + " is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io_error(path, 0, "", "cannot open the " + what + " file");
  std::string text(static_cast<std::size_t>(max_bytes) + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw io_error(path, 0, "", "read error");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > max_bytes)
    throw io_error(path, 0, "",
                   "the " + what + " holds more than the " + std::to_string(max_bytes) + " bytes a " + what +
                       " file may have");
  return text;
}

/// The text of the config file `path` (read_bounded_text, at most max_config_bytes).
inline std::string read_config_text(const std::string& path) {
  return read_bounded_text(path, max_config_bytes, "config");
}

/// Applies the config file `path` to `c` (what `granulartriax run CONFIG` does). Throws io_error
/// when the file cannot be read (read_config_text), config_error as apply_config.
inline void apply_config_file(const std::string& path, run_config& c) {
  apply_config(read_config_text(path), path, c);
}

}  // namespace granulartriax::tool
