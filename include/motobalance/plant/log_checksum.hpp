// The checksum an identified robot file records for each log it came from: SHA-256 (FIPS 180-4)
// of the log's bytes, from libcrypto (Debian's libssl-dev), so that a reader can tell that a log
// is the very one the file was fitted to.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace motobalance::plant {

/// The SHA-256 of `bytes` as 64 lowercase hexadecimal digits (FIPS 180-4; the value `sha256sum`
/// prints).
std::string sha256_hex(std::string_view bytes);

/// sha256_hex of a file's bytes, as they are on disk (no newline conversion). Throws ParseError
/// naming the file when it cannot be read.
std::string file_sha256(const std::filesystem::path& path);

}  // namespace motobalance::plant
