// SPDX-License-Identifier: MIT
// Shared pieces of the granulartriax command-line tool: subcommand registry, input, output, text.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/io/contact_csv.hpp>
#include <granulartriax/io/detail/text.hpp>
#include <granulartriax/io/liggghts_contact_dump.hpp>
#include <granulartriax/io/liggghts_dump.hpp>
#include <granulartriax/io/snapshot_csv.hpp>

#include <CLI/CLI.hpp>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace granulartriax::tool {

/// A registered subcommand: its CLI11 app, and what runs it once the command line is parsed.
/// `run` writes its report to `out` and throws (granulartriax::error or another std::exception)
/// on failure; main turns that into a message on stderr and exit status 1.
struct command {
  CLI::App* app = nullptr;
  std::function<void(std::ostream& out)> run;
};

/// A command line that parses but asks for something inconsistent (an option that does not apply
/// to the chosen format, say): reported like a CLI11 parse error, with exit status 2.
struct usage_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A run stopped on a signal after writing its checkpoints: main prints the message (how to
/// resume) and exits with `status` (128 + the signal, as a shell reports a killed command).
struct interrupted : std::runtime_error {
  interrupted(const std::string& what, int exit_status) : std::runtime_error(what), status(exit_status) {}
  int status;
};

/// Registers `granulartriax strain` (needs CGAL).
command add_strain_command(CLI::App& parent);
/// Registers `granulartriax pressure`.
command add_pressure_command(CLI::App& parent);
/// Registers `granulartriax report` (analyses and figures of finished tests).
command add_report_command(CLI::App& parent);
/// Registers `granulartriax run` (one triaxial test from a config file).
command add_run_command(CLI::App& parent);
/// Registers `granulartriax paper` (the paper's five specimens).
command add_paper_command(CLI::App& parent);
/// Registers `granulartriax study` (specimens x pressures x seeds, and their strength envelopes).
command add_study_command(CLI::App& parent);

/// printf into a std::string.
[[nodiscard]] inline std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
inline std::string format(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, copy);
  va_end(copy);
  std::string s(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(s.data(), s.size() + 1, fmt, args);
  va_end(args);
  return s;
}

/// Appends `v` with 17 significant digits, so that a reader gets the same bits back.
inline void append_real(std::string& out, real v) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.17g", v);
  out.append(buf, static_cast<std::size_t>(n));
}

/// Writes `content` to `path`, replacing the file whole or not at all (io::detail::write_file).
/// Throws io_error when it cannot.
inline void write_text_file(const std::string& path, const std::string& content) {
  io::detail::write_file(path, content);
}

/// Whether `a` and `b` name one regular file: the same device and inode when both exist (links,
/// hard links and `..` resolved), else the same path once made absolute and normal.
[[nodiscard]] inline bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ea, eb;
  if (fs::exists(a, ea) && fs::exists(b, eb)) {
    // Devices and pipes (/dev/null twice) are no file a write could clobber.
    if (!fs::is_regular_file(a, ea) || !fs::is_regular_file(b, eb)) return false;
    std::error_code ec;
    return fs::equivalent(a, b, ec) && !ec;
  }
  const auto ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
  return !ea && !eb && ca == cb;
}

/// A named file of a command: the option that gave it and its path.
struct named_file {
  std::string option, path;
};

/// Refuses, before anything is read or written, an output that is one of the inputs or another
/// output (same_file()): throws usage_error naming both options.
inline void refuse_overlapping_files(const std::vector<named_file>& inputs,
                                     const std::vector<named_file>& outputs) {
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const auto& o = outputs[k];
    if (o.path.empty()) continue;
    for (const auto& i : inputs)
      if (!i.path.empty() && same_file(o.path, i.path))
        throw usage_error(o.option + " " + o.path + " is the input " + i.option + " " + i.path +
                          ": an input is never written; choose another output");
    for (std::size_t m = 0; m < k; ++m)
      if (!outputs[m].path.empty() && same_file(o.path, outputs[m].path))
        throw usage_error(o.option + " " + o.path + " is also " + outputs[m].option +
                          ": each output needs a file of its own");
  }
}

/// Parses a whole field as a finite real; empty on failure.
[[nodiscard]] inline std::optional<real> parse_real(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  real v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// Splits at commas.
[[nodiscard]] inline std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto end = s.find(',', start);
    out.push_back(s.substr(start, end == std::string::npos ? end : end - start));
    if (end == std::string::npos) return out;
    start = end + 1;
  }
}

/// `n` comma-separated reals ("0.01,-0.02"); an error message or empty on success.
inline std::string parse_reals(const std::string& s, std::size_t n, std::vector<real>& out) {
  out.clear();
  const auto parts = split_commas(s);
  if (parts.size() != n) return "expected " + std::to_string(n) + " comma-separated numbers, got '" + s + "'";
  for (const auto& p : parts) {
    const auto v = parse_real(p);
    if (!v) return "'" + p + "' is not a finite number";
    out.push_back(*v);
  }
  return {};
}

/// A CLI11 validator for `n` comma-separated reals.
[[nodiscard]] inline CLI::Validator reals_validator(std::size_t n, const std::string& what) {
  return CLI::Validator(
      [n](std::string& s) {
        std::vector<real> v;
        return parse_reals(s, n, v);
      },
      what);
}

/// Parses "id=ID,x=X,species=" into `m` (keys id, x, y, z, radius, species; an empty species
/// means: no species column); an error message or empty on success.
inline std::string parse_columns(const std::string& s, io::column_mapping& m) {
  for (const auto& item : split_commas(s)) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) return "'" + item + "' is not KEY=COLUMN";
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    std::string* field = key == "id"        ? &m.id
                         : key == "x"       ? &m.x
                         : key == "y"       ? &m.y
                         : key == "z"       ? &m.z
                         : key == "radius"  ? &m.radius
                         : key == "species" ? &m.species
                                            : nullptr;
    if (!field) return "unknown key '" + key + "' (known: id, x, y, z, radius, species)";
    if (value.empty() && key != "species") return "key '" + key + "' needs a column name";
    *field = value;
  }
  return {};
}

/// A CLI11 validator for --columns.
[[nodiscard]] inline CLI::Validator columns_validator() {
  return CLI::Validator(
      [](std::string& s) {
        io::column_mapping m;
        return parse_columns(s, m);
      },
      "KEY=COLUMN,...");
}

/// How particle files are read.
struct particle_input {
  std::string format = "csv";  ///< "csv" (snapshot CSV, through `columns`) or "liggghts" (dump custom)
  std::string columns;         ///< --columns text, empty for the defaults
};

/// Reads the particles of `path`: a snapshot CSV, or one frame of a LIGGGHTS/LAMMPS dump, the
/// one of `*timestep` when not null, else the first (`last` false) or the last frame. Throws
/// io_error as the readers do, and when the dump has no such timestep.
[[nodiscard]] inline io::snapshot read_particles(const std::string& path, const particle_input& in, bool last,
                                                 const std::int64_t* timestep = nullptr) {
  if (in.format == "liggghts") {
    auto frames = io::read_liggghts_dump(path);
    if (frames.empty()) throw io_error(path, 0, "", "the dump holds no frame");
    if (timestep) {
      for (auto& f : frames)
        if (f.timestep == *timestep) return std::move(f.particles);
      throw io_error(path, 0, "TIMESTEP",
                     "no frame of timestep " + std::to_string(*timestep) + " (the dump has " +
                         std::to_string(frames.size()) + " frames, timesteps " +
                         std::to_string(frames.front().timestep) + " to " +
                         std::to_string(frames.back().timestep) + ")");
    }
    return std::move(last ? frames.back().particles : frames.front().particles);
  }
  io::column_mapping m;
  if (!in.columns.empty()) {
    if (const auto e = parse_columns(in.columns, m); !e.empty()) throw usage_error("--columns: " + e);
  }
  return io::read_snapshot_csv(path, m);
}

/// Adds --format and --columns to `app`.
inline void add_input_options(CLI::App& app, particle_input& in) {
  app.add_option("--format", in.format,
                 "Particle file format: csv (snapshot CSV) or liggghts (LIGGGHTS/LAMMPS dump custom)")
      ->check(CLI::IsMember({"csv", "liggghts"}))
      ->capture_default_str();
  app.add_option("--columns", in.columns,
                 "Column names of a CSV written by another tool, e.g. "
                 "id=ID,x=pos_x,y=pos_y,z=pos_z,radius=r,species=type "
                 "(species= for none; keys not given keep their default names)")
      ->check(columns_validator());
}

/// How contact files are read.
struct contact_input {
  std::string format = "csv";  ///< "csv" (contact CSV) or "liggghts" (dump local of compute pair/gran/local)
  std::string keywords =
      "pos,id,force,contactPoint";  ///< the compute's keywords, with --contact-format liggghts
  std::string compute;              ///< the compute's id; empty: from the dump's first column
  std::string columns;              ///< id_i=NAME,...: columns by name (the others: defaults or keywords)
};

/// Parses "id_i=c_1[7],cx=..." (keys id_i, id_j, cx, cy, cz, fx, fy, fz; keys not given keep
/// what `c` holds) into `c`; an error message or empty on success.
inline std::string parse_contact_columns(const std::string& s, io::contact_columns& c) {
  const char* keys[] = {"id_i", "id_j", "cx", "cy", "cz", "fx", "fy", "fz"};
  std::string* fields[] = {&c.id_i,     &c.id_j,     &c.point[0], &c.point[1],
                           &c.point[2], &c.force[0], &c.force[1], &c.force[2]};
  for (const auto& item : split_commas(s)) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) return "'" + item + "' is not KEY=COLUMN";
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    std::size_t k = 0;
    while (k < 8 && key != keys[k]) ++k;
    if (k == 8) return "unknown key '" + key + "' (known: id_i, id_j, cx, cy, cz, fx, fy, fz)";
    if (value.empty()) return "key '" + key + "' needs a column name";
    *fields[k] = value;
  }
  return {};
}

/// Reads the contacts of `path`: a contact CSV, or one frame of a LIGGGHTS dump local, the one of
/// `*timestep` when not null, else the last. Prints which columns were read to `log`.
[[nodiscard]] inline io::contact_dump read_contacts(const std::string& path, const contact_input& in,
                                                    const std::int64_t* timestep, std::ostream& log) {
  io::contact_columns cols;
  auto apply_given = [&] {
    if (in.columns.empty()) return;
    if (const auto e = parse_contact_columns(in.columns, cols); !e.empty())
      throw usage_error("--contact-columns: " + e);
  };
  if (in.format != "liggghts") {
    apply_given();
    return io::read_contact_csv(path, cols);
  }
  if (!in.columns.empty()) {
    apply_given();  // every column by name (the csv defaults would not exist in a dump local)
  } else {
    const auto keywords = split_commas(in.keywords);
    std::string compute = in.compute;
    if (compute.empty()) {
      const io::local_compute c = io::first_local_compute(path);
      compute = c.id;
      // A dump of all the compute's values shows its width: it must be what the keywords give.
      if (const std::size_t w = io::pair_gran_local_width(keywords); c.max_index > w)
        throw io_error(path, c.line, "c_" + c.id + "[" + std::to_string(c.max_index) + "]",
                       "the dump has " + std::to_string(c.max_index) + " values of compute " + c.id +
                           " per contact, but the keywords " + in.keywords + " give " + std::to_string(w) +
                           ": give the compute's keywords with --contact-keywords (or the columns with "
                           "--contact-columns)");
    }
    try {
      cols = io::pair_gran_local_columns(compute, keywords);
    } catch (const config_error& e) {
      throw usage_error(std::string("--contact-keywords: ") + e.what());
    }
  }
  log << "contact columns: id " << cols.id_i << " " << cols.id_j << ", point " << cols.point[0] << " "
      << cols.point[1] << " " << cols.point[2] << ", force on the first body " << cols.force[0] << " "
      << cols.force[1] << " " << cols.force[2] << "\n";
  auto frames = io::read_liggghts_contact_dump(path, cols);
  if (frames.empty()) throw io_error(path, 0, "", "the dump holds no frame");
  if (!timestep) return std::move(frames.back().contacts);
  for (auto& f : frames)
    if (f.timestep == *timestep) return std::move(f.contacts);
  throw io_error(path, 0, "TIMESTEP",
                 "no frame of timestep " + std::to_string(*timestep) + " (the dump has " +
                     std::to_string(frames.size()) + " frames, timesteps " +
                     std::to_string(frames.front().timestep) + " to " +
                     std::to_string(frames.back().timestep) + ")");
}

/// Adds --contact-format, --contact-keywords, --contact-compute and --contact-columns to `app`.
inline void add_contact_input_options(CLI::App& app, contact_input& in) {
  app.add_option("--contact-format", in.format,
                 "Contact file format: csv (contact CSV) or liggghts (dump local of LIGGGHTS' compute "
                 "pair/gran/local)")
      ->check(CLI::IsMember({"csv", "liggghts"}))
      ->capture_default_str();
  app.add_option(
         "--contact-keywords", in.keywords,
         "With --contact-format liggghts: the keywords of the compute pair/gran/local command, any order "
         "(id, force and contactPoint needed)")
      ->capture_default_str();
  app.add_option("--contact-compute", in.compute,
                 "With --contact-format liggghts: the compute's id (default: from the first column c_ID[1] "
                 "of ITEM: ENTRIES)");
  app.add_option(
         "--contact-columns", in.columns,
         "Columns by name, id_i=..,id_j=..,cx=..,cy=..,cz=..,fx=..,fy=..,fz=.. (force on id_i): for a "
         "contact CSV "
         "of another tool (keys not given keep their default names), or instead of --contact-keywords for a "
         "dump local (all eight)")
      ->check(CLI::Validator(
          [](std::string& s) {
            io::contact_columns c;
            return parse_contact_columns(s, c);
          },
          "KEY=COLUMN,..."));
}

}  // namespace granulartriax::tool
