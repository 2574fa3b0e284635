// The logs' checksum: SHA-256 against the test vectors of FIPS 180-4 (NIST's examples) and a file.
#include "motobalance/plant/log_checksum.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "motobalance/core/error.hpp"

namespace motobalance::plant {
namespace {

TEST(LogChecksum, Sha256TestVectors) {
  // NIST's examples for FIPS 180-4 (SHA256.pdf): "abc", the 448-bit message, and the empty string.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(LogChecksum, FileBytesAsOnDisk) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("motobalance_checksum_" + std::to_string(::getpid()) + ".log");
  {
    std::ofstream out(p, std::ios::binary);
    out << "a\r\nb\n";
  }
  EXPECT_EQ(file_sha256(p), sha256_hex("a\r\nb\n"));
  EXPECT_NE(file_sha256(p), sha256_hex("a\nb\n"));
  std::filesystem::remove(p);
  EXPECT_THROW(file_sha256(p), ParseError);
}

}  // namespace
}  // namespace motobalance::plant
