#pragma once
/// @file
/// SHA-256 (FIPS 180-4) of a byte string, for recording which data file a fit was made from.

#include <string>
#include <string_view>

namespace garrt::io {

/// Lower-case hexadecimal SHA-256 digest of `data`.
std::string sha256_hex(std::string_view data);

}  // namespace garrt::io
