// Reads typed values from a fuzzer's byte string, front to back; past the end every read is 0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace isokd::fuzz
{

class FuzzInput
{
public:
  FuzzInput(const std::uint8_t* data, std::size_t size)
    : data_(data)
    , size_(size)
  {
  }
  template<class T>
  T take()
  {
    T value{};
    const std::size_t n = sizeof(T) < size_ - offset_ ? sizeof(T) : size_ - offset_;
    std::memcpy(&value, data_ + offset_, n);
    offset_ += n;
    return value;
  }
  std::size_t left() const { return size_ - offset_; }

private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

} // namespace isokd::fuzz
