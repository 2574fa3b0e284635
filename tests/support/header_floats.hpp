// Reading back the float literals of a firmware gains header (robot::firmware_header), to compare
// them bit for bit with the parameters they were printed from.
#pragma once

#include <cstring>
#include <regex>
#include <string>
#include <vector>

namespace motobalance::testing {

/// Every "p.NAME[..] = VALUE;" of the header, in order.
inline std::vector<float> printed_floats(const std::string& header) {
  std::vector<float> out;
  const std::regex line(R"(  p\.\w+(\[\d+\])* = ([-+0-9.eE]+)f;)");
  for (std::sregex_iterator it(header.begin(), header.end(), line), end; it != end; ++it)
    out.push_back(std::stof((*it)[2].str()));
  return out;
}

/// Whether `a` and `b` have the same bits (so -0.0f differs from 0.0f, and a NaN equals itself).
inline bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace motobalance::testing
