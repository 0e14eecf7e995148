/// \file
/// Little-endian field readers and writers over caller-owned byte buffers. A read or write past
/// the end sets `ok` to false and yields zeros instead, so a decoder checks once at the end
/// rather than after every field, and a short payload can never read out of bounds.
/// Real time: nothing here allocates or throws, and every call is bounded.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

namespace arcsym::firmware::protocol {

/// Little-endian writer into a caller's buffer: never writes past cap; ok() turns false instead. No
/// allocation.
class Writer {
 public:
  /// A writer of at most cap bytes at buf.
  Writer(std::uint8_t* buf, std::size_t cap) : buf_(buf), cap_(cap) {}
  /// Appends one byte.
  void u8(std::uint8_t v) { put(v, 1); }
  /// Appends a u16, little-endian.
  void u16(std::uint16_t v) { put(v, 2); }
  /// Appends a u32, little-endian.
  void u32(std::uint32_t v) { put(v, 4); }
  /// Appends a u64, little-endian.
  void u64(std::uint64_t v) { put(v, 8); }
  /// Appends a double as its IEEE-754 bit pattern (u64).
  void f64(double v) { put(std::bit_cast<std::uint64_t>(v), 8); }
  /// Appends n raw bytes.
  void bytes(const void* p, std::size_t n) {
    if (!ok_ || cap_ - pos_ < n) {
      ok_ = false;
      return;
    }
    const auto* b = static_cast<const std::uint8_t*>(p);
    for (std::size_t i = 0; i < n; ++i) buf_[pos_ + i] = b[i];
    pos_ += n;
  }
  /// Bytes written so far.
  std::size_t size() const { return pos_; }
  /// False once a write did not fit (nothing more is written).
  bool ok() const { return ok_; }

 private:
  void put(std::uint64_t v, std::size_t n) {
    if (!ok_ || cap_ - pos_ < n) {
      ok_ = false;
      return;
    }
    for (std::size_t i = 0; i < n; ++i) buf_[pos_++] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  std::uint8_t* buf_;
  std::size_t cap_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

/// Little-endian reader of a payload: never reads past n; reads beyond give 0 and turn ok() false.
class Reader {
 public:
  /// A reader of the n bytes at buf.
  Reader(const std::uint8_t* buf, std::size_t n) : buf_(buf), n_(n) {}
  /// Reads one byte.
  std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
  /// Reads a u16.
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  /// Reads a u32.
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  /// Reads a u64.
  std::uint64_t u64() { return get(8); }
  /// Reads a double from its IEEE-754 bit pattern.
  double f64() { return std::bit_cast<double>(get(8)); }
  /// Reads n raw bytes into p (zeros when they are not there).
  void bytes(void* p, std::size_t n) {
    auto* b = static_cast<std::uint8_t*>(p);
    if (!ok_ || n_ - pos_ < n) {
      ok_ = false;
      for (std::size_t i = 0; i < n; ++i) b[i] = 0;
      return;
    }
    for (std::size_t i = 0; i < n; ++i) b[i] = buf_[pos_ + i];
    pos_ += n;
  }
  /// Bytes not read yet.
  std::size_t remaining() const { return n_ - pos_; }
  /// False once a read ran past the end.
  bool ok() const { return ok_; }
  /// True when every byte was read and nothing ran past the end: a payload of the exact size.
  bool done() const { return ok_ && pos_ == n_; }

 private:
  std::uint64_t get(std::size_t n) {
    if (!ok_ || n_ - pos_ < n) {
      ok_ = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(buf_[pos_++]) << (8 * i);
    return v;
  }
  const std::uint8_t* buf_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace arcsym::firmware::protocol
