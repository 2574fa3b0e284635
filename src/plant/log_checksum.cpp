// SHA-256 of a log through libcrypto's one-shot EVP digest.
#include "motobalance/plant/log_checksum.hpp"

#include <fmt/format.h>
#include <openssl/evp.h>

#include <fstream>
#include <iterator>

#include "motobalance/core/error.hpp"

namespace motobalance::plant {

std::string sha256_hex(std::string_view bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  // EVP_Digest fails only when the library cannot allocate its context: a broken contract here.
  if (EVP_Digest(bytes.data(), bytes.size(), md, &n, EVP_sha256(), nullptr) != 1 || n != 32) {
    throw Error("sha256: libcrypto's EVP_Digest failed");
  }
  std::string hex;
  hex.reserve(64);
  for (unsigned int i = 0; i < n; ++i) hex += fmt::format("{:02x}", md[i]);
  return hex;
}

std::string file_sha256(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(fmt::format("{}: cannot read the log", path.string()));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ParseError(fmt::format("{}: reading the log failed", path.string()));
  return sha256_hex(bytes);
}

}  // namespace motobalance::plant
