#pragma once
/// Raw CDR bytes <-> idlc C samples with Cyclone's own stream functions, the way a reader
/// receives a sample (Cyclone 0.10's serdata_default_from_ser + take): a 4-byte encapsulation
/// header, dds_stream_normalize_data (bounds, string terminators, sequence lengths, byte order),
/// then dds_stream_read into a zeroed sample.

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstring>
#include <string>
#include <vector>

#include "services/dds/types.hpp"

namespace plan3d::fuzz {

/// A sample decoded from CDR; frees what dds_stream_read allocated.
template <typename T>
class CdrSample {
 public:
  CdrSample() { std::memset(&sample_, 0, sizeof(T)); }
  ~CdrSample() {
    dds_sample_free(&sample_, dds::TypeTraits<T>::descriptor(), DDS_FREE_CONTENTS);
  }
  CdrSample(const CdrSample&) = delete;
  CdrSample& operator=(const CdrSample&) = delete;

  /// False for bytes a Cyclone reader would drop (bad header, malformed or truncated CDR).
  bool decode(const uint8_t* data, size_t size) {
    if (size < 4 || size > (uint64_t(1) << 31)) return false;
    const uint16_t encoding = static_cast<uint16_t>((data[0] << 8) | data[1]);
    const uint32_t padding = data[3] & 3u;  // options: bytes of padding at the end
    uint32_t xcdr;
    bool big_endian;
    switch (encoding) {
      case 0x0000: xcdr = 1, big_endian = true; break;   // CDR_BE
      case 0x0001: xcdr = 1, big_endian = false; break;  // CDR_LE (what ROS 2 writes)
      case 0x0006: xcdr = 2, big_endian = true; break;   // CDR2_BE (final types)
      case 0x0007: xcdr = 2, big_endian = false; break;  // CDR2_LE
      default: return false;
    }
    uint32_t n = static_cast<uint32_t>(size - 4);
    if (padding > n) return false;
    n -= padding;
    // Aligned, writable copy: normalisation swaps in place and reads 8-byte words.
    buffer_.assign(n / 8 + 1, 0);  // never empty: no null buffer for an empty payload
    if (n) std::memcpy(buffer_.data(), data + 4, n);
    char* bytes = reinterpret_cast<char*>(buffer_.data());
    uint32_t end = 0;
    if (!dds_stream_normalize_data(bytes, &end, n, big_endian != nativeBigEndian(), xcdr, ops())) return false;
    dds_istream_t in;
    dds_istream_init(&in, end, bytes, xcdr);
    dds_stream_read(&in, reinterpret_cast<char*>(&sample_), ops());
    return true;
  }
  const T& get() const { return sample_; }

 private:
  static const uint32_t* ops() { return dds::TypeTraits<T>::descriptor()->m_ops; }
  static bool nativeBigEndian() {
    const uint16_t one = 1;
    uint8_t first;
    std::memcpy(&first, &one, 1);
    return first == 0;
  }
  T sample_;
  std::vector<uint64_t> buffer_;
};

/// A sample as CDR_LE XCDR1 bytes with their encapsulation header (what ROS 2 and plan3d write).
template <typename T>
std::string toCdr(const T& sample) {
  dds_ostream_t out;
  dds_ostream_init(&out, 0, 1);
  dds_stream_write(&out, reinterpret_cast<const char*>(&sample), dds::TypeTraits<T>::descriptor()->m_ops);
  std::string bytes = {0x00, 0x01, 0x00, 0x00};
  bytes.append(reinterpret_cast<const char*>(out.m_buffer), out.m_index);
  dds_ostream_fini(&out);
  return bytes;
}

}  // namespace plan3d::fuzz
