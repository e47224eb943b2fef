// SPDX-License-Identifier: MIT
// Inputs that the fuzz targets (fuzz/, docs/fuzzing.md) found to crash a reader, each fed back to
// the reader here: the reader must throw a clean io_error naming the file, the line and the
// column. One TEST_CASE per finding; the raw input as the fuzzer wrote it, then reduced variants.
#include <granulartriax/io/liggghts_contact_dump.hpp>

#include "io_test_support.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace granulartriax;
using granulartriax::test::require_io_error;
using granulartriax::test::temp_file;
using granulartriax::test::write_text;

namespace {

/// Writes `text`, reads it with `read(path)`, requires an io_error at `line`, `column` whose
/// message contains `what`.
template <class Read>
void require_clean_error(const std::string& text, Read&& read, std::size_t line, const std::string& column,
                         const std::string& what) {
  temp_file f("fuzz-finding.txt");
  write_text(f.path(), text);
  const io_error e = require_io_error([&] { read(f.path()); });
  const std::string message = e.what();
  INFO(message);
  CHECK(e.file() == f.path());
  CHECK(e.line() == line);
  CHECK(e.column() == column);
  CHECK(message.find(what) != std::string::npos);
}

io::contact_columns pos_id_force_point() {
  return io::pair_gran_local_columns("cpgl", {"pos", "id", "force", "contactPoint"});
}

// fuzz_liggghts_contact_dump, crash-266736b94e0d5772f2653479dd3590ab77c750af (UBSan: float-cast-overflow):
// "11e300" as NUMBER OF ENTRIES went through as_integer's fallback for ids written as reals,
// which converted the double to int64 before checking its range.
const std::string float_cast_overflow_raw =
    "ITEM: TIMESTEP\n"
    "0\n"
    "ITEM: NUMBER OF ENTRIES\n"
    "11e300\n"
    "ITEM: BOX BOENTRIES\n"
    "1\n"
    "ITEM: BOX BOUNDS ff ff ff\n"
    "0 1\n"
    "0 1\n"
    "0 1\n"
    "ITEM: ENTRIES c_pg[]_ c0pg[2] c_pg[3] c_pg[4] c_pg[5] c_pg[6] c_pg[7] c_pg[8] c_pg[9] c_pg[102] "
    "c_cpgl[13] c_cpgl[14] c_cpgl[15] c_cpgl[16] c_cpgl[17] c_cpgl[18] c_cpgl[19] c_cpgl[20] c_cpgl[21] "
    "c_cpgl[22] c_cpgl[23] c_cpgl[24] c_cpgl[25] c_cpgl[26] c_cpgl[27] c_cpgl[28] c] c_pg[11] c_pg[12] "
    "c_pg[13] c_pITEMUNDS ff ff ff\n"
    "0 1\n"
    "0 1\n"
    "0 1\n"
    "ITEM: ENTRIES c_pg[]_ c0pg[2] c_pg[3] c_pg[4] c_pg[5] c_pg[6] c_pg[7] c_pg[8] c_pg[9] c_pg[102] "
    "c_cpgl[13] c_cpgl[14] c_cpgl[15] c_cpgl[16] c_cpgl[17] c_cpgl[18] c_cpgl[19] c_cpgl[20] c_cpgl[21] "
    "c_cpgl[22] c_cpgl[23] c_cpgl[24] c_cpgl[25] "
    "c_cpgl["
    "26\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde"
    "\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde\xde] c_cpgl[27] c_cpgl[28] c] c_pg[11] c_pg[12] "
    "c_pg[13] c_pITEM: BOX BOUNDSg[14] cITEM: NUMBER OF ENTRIES_pg[15]\n"
    "0 0 0 1 1 1 5 6 1 2 3 0.5 0.5 0.5 0\n";

std::string one_contact(const std::string& timestep, const std::string& count, const std::string& id) {
  return "ITEM: TIMESTEP\n" + timestep + "\nITEM: NUMBER OF ENTRIES\n" + count +
         "\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\nITEM: ENTRIES c_cpgl[1] c_cpgl[2] c_cpgl[3] c_cpgl[4] "
         "c_cpgl[5] c_cpgl[6] c_cpgl[7] c_cpgl[8] c_cpgl[9] c_cpgl[10] c_cpgl[11] c_cpgl[12] c_cpgl[13] "
         "c_cpgl[14] "
         "c_cpgl[15]\n0 0 0 1 1 1 " +
         id + " 6 1 2 3 0.5 0.5 0.5 0\n";
}

}  // namespace

TEST_CASE("fuzz finding: a LIGGGHTS contact dump with an integer too large for int64 written as a real",
          "[io][fuzz]") {
  auto read = [](const std::string& path) {
    (void)io::read_liggghts_contact_dump(path, pos_id_force_point());
  };
  require_clean_error(float_cast_overflow_raw, read, 4, "NUMBER OF ENTRIES", "out of range");
  require_clean_error(one_contact("0", "1e300", "5"), read, 4, "NUMBER OF ENTRIES", "out of range");
  require_clean_error(one_contact("-1e300", "1", "5"), read, 2, "TIMESTEP", "out of range");
  require_clean_error(one_contact("0", "1", "9.3e18"), read, 10, "c_cpgl[7]", "out of range");
  require_clean_error(one_contact("0", "1", "-9223372036854775808.5"), read, 10, "c_cpgl[7]", "out of range");
  require_clean_error(one_contact("0", "1", "1e16"), read, 10, "c_cpgl[7]", "out of range");
  // still read: ids written as reals up to 2^53
  temp_file f("fuzz-finding-ok.txt");
  write_text(f.path(), one_contact("0", "1", "9007199254740992.0"));
  const auto frames = io::read_liggghts_contact_dump(f.path(), pos_id_force_point());
  REQUIRE(frames.size() == 1);
  CHECK(frames[0].contacts.id_i[0] == 9007199254740992);
}
