// SPDX-License-Identifier: MIT
// Binary serialisation for checkpoints: a writer that appends typed values to a byte string and a
// reader that takes them back, naming the field when the bytes run out or do not make sense.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <bit>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace granulartriax {

// Values are stored in the machine's byte order; a checkpoint is for resuming on the same kind
// of machine (docs/checkpoints.md), and the file header refuses any other order.
static_assert(std::endian::native == std::endian::little,
              "granulartriax checkpoints assume a little-endian machine");

/// Appends values to a byte string. Every value is raw bytes of a trivially copyable type;
/// strings and arrays carry their length first (u64).
class binary_writer {
public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>, "binary_writer::put: T must be trivially copyable");
    m_bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    m_bytes.append(s.data(), s.size());
  }
  /// An array: its element count, then the elements.
  template <class Container>
  void put_array(const Container& c) {
    using T = typename Container::value_type;
    static_assert(std::is_trivially_copyable_v<T>,
                  "binary_writer::put_array: elements must be trivially copyable");
    put<std::uint64_t>(c.size());
    if (!c.empty()) m_bytes.append(reinterpret_cast<const char*>(c.data()), c.size() * sizeof(T));
  }
  /// A 3-vector as three reals (Eigen's types are not trivially copyable).
  void put_vec3(const vec3& v) {
    put(v.x());
    put(v.y());
    put(v.z());
  }
  /// A four-character section tag: a reader that lost its way stops at the next tag, naming it.
  void tag(const char (&t)[5]) { m_bytes.append(t, 4); }

  [[nodiscard]] const std::string& bytes() const noexcept { return m_bytes; }
  [[nodiscard]] std::string take() noexcept { return std::move(m_bytes); }

private:
  std::string m_bytes;
};

/// Reads back what a binary_writer wrote. Every read names the field it is for: on a short or
/// inconsistent stream it throws io_error naming the source and the field.
class binary_reader {
public:
  binary_reader(std::string_view bytes, std::string source) : m_bytes(bytes), m_source(std::move(source)) {}
  /// The reader views the bytes it is given: a temporary string would be gone before the reading.
  /// (A template, so that a string literal still takes the string_view constructor.)
  template <class S>
  requires std::same_as<S, std::string> binary_reader(S&& bytes, std::string source)
  = delete;

  template <class T>
  [[nodiscard]] T get(const char* field) {
    static_assert(std::is_trivially_copyable_v<T>, "binary_reader::get: T must be trivially copyable");
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, m_bytes.data() + m_pos, sizeof(T));
    m_pos += sizeof(T);
    return v;
  }
  [[nodiscard]] vec3 get_vec3(const char* field) {
    const real x = get<real>(field), y = get<real>(field), z = get<real>(field);
    return {x, y, z};
  }
  [[nodiscard]] std::string get_string(const char* field, std::size_t max_size = 1u << 24) {
    const auto n = get<std::uint64_t>(field);
    if (n > max_size) fail(field, "a string of " + std::to_string(n) + " bytes is implausible");
    need(n, field);
    std::string s(m_bytes.substr(m_pos, n));
    m_pos += n;
    return s;
  }
  /// An array written by put_array into `out` (resized); `expected` when not npos is the element
  /// count it must have.
  template <class Container>
  void get_array(Container& out, const char* field, std::size_t expected = npos) {
    using T = typename Container::value_type;
    const auto n = get<std::uint64_t>(field);
    if (expected != npos && n != expected)
      fail(field,
           "holds " + std::to_string(n) + " values where " + std::to_string(expected) + " were expected");
    if (n > (m_bytes.size() - m_pos) / sizeof(T))
      fail(field, "claims " + std::to_string(n) + " values, more than the checkpoint holds");
    out.resize(static_cast<std::size_t>(n));
    if (n > 0) std::memcpy(out.data(), m_bytes.data() + m_pos, static_cast<std::size_t>(n) * sizeof(T));
    m_pos += static_cast<std::size_t>(n) * sizeof(T);
  }
  /// Checks the next section tag.
  void expect_tag(const char (&t)[5]) {
    need(4, t);
    if (m_bytes.substr(m_pos, 4) != std::string_view(t, 4)) fail(t, "section missing or out of place");
    m_pos += 4;
  }
  /// Throws unless every byte was read (a checkpoint of another layout).
  void expect_end() const {
    if (m_pos != m_bytes.size())
      fail("end", std::to_string(m_bytes.size() - m_pos) + " bytes are left over after the last section");
  }

  /// Throws io_error "SOURCE: field 'FIELD': WHAT (offset N)".
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw io_error(m_source, 0, "",
                   "field '" + field + "': " + what + " (offset " + std::to_string(m_pos) + ")");
  }
  [[nodiscard]] const std::string& source() const noexcept { return m_source; }

  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

private:
  void need(std::size_t n, const char* field) const {
    if (m_bytes.size() - m_pos < n) fail(field, "the checkpoint ends early");
  }

  std::string_view m_bytes;
  std::string m_source;
  std::size_t m_pos = 0;
};

}  // namespace granulartriax
