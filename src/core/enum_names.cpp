// The accepted words of an enum, joined for an error message.
#include "motobalance/core/enum_names.hpp"

namespace motobalance {

std::string alternatives(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += i + 1 == words.size() ? " or " : ", ";
    out += words[i];
  }
  return out;
}

}  // namespace motobalance
