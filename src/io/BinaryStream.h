#pragma once
// Little helpers to write and read trivially copyable values, vectors and strings to a byte
// buffer, for checkpoints. Reading past the end throws, so a truncated file is refused.
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace dembreak {

class BinaryWriter {
 public:
  std::string buffer;

  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    buffer.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    if (!v.empty()) buffer.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    buffer.append(s);
  }
  template <class T>
  void put_optional(const std::optional<T>& v) {
    put<std::uint8_t>(v ? 1 : 0);
    if (v) put(*v);
  }
};

/// Thrown when the bytes do not describe a valid state (truncated or foreign data).
class BinaryFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class BinaryReader {
 public:
  explicit BinaryReader(std::string_view data) : data_(data) {}

  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if constexpr (std::is_same_v<T, bool>) {
      // A byte other than 0 or 1 is no bool (reading it as one is undefined behaviour).
      const auto byte = get<std::uint8_t>();
      if (byte > 1) throw BinaryFormatError("a boolean neither 0 nor 1");
      return byte == 1;
    } else {
      T v;
      std::memcpy(&v, take(sizeof(T)), sizeof(T));
      return v;
    }
  }
  template <class T>
  void get(T& v) {
    v = get<T>();
  }
  template <class T>
  void get_vector(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto n = get<std::uint64_t>();
    if (n > remaining() / std::max<std::size_t>(sizeof(T), 1)) throw BinaryFormatError("vector length past the end");
    v.resize(n);
    if (n) std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (n > remaining()) throw BinaryFormatError("string length past the end");
    return std::string(take(n), n);
  }
  template <class T>
  void get_optional(std::optional<T>& v) {
    if (get<std::uint8_t>())
      v = get<T>();
    else
      v.reset();
  }
  std::size_t remaining() const { return data_.size() - pos_; }

 private:
  const char* take(std::size_t n) {
    if (n > remaining()) throw BinaryFormatError("unexpected end of data");
    const char* p = data_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::string_view data_;
  std::size_t pos_ = 0;
};

}  // namespace dembreak
