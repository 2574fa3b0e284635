// Findings as data: the kinds' ids.
#include "motobalance/study/finding.hpp"

#include <utility>

namespace motobalance::study {

namespace finding {

std::string to_string(UnitCircle c) {
  switch (c) {
    case UnitCircle::kOn:
      return "on";
    case UnitCircle::kInside:
      return "inside";
    case UnitCircle::kOutside:
      return "outside";
  }
  return "unknown";
}

}  // namespace finding

std::string_view Finding::kind() const {
  return std::visit([](const auto& x) { return std::decay_t<decltype(x)>::kId; }, data);
}

namespace {

template <std::size_t... I>
std::vector<std::string_view> kinds_of(std::index_sequence<I...>) {
  return {std::variant_alternative_t<I, FindingData>::kId...};
}

}  // namespace

std::vector<std::string_view> finding_kinds() {
  return kinds_of(std::make_index_sequence<std::variant_size_v<FindingData>>());
}

}  // namespace motobalance::study
