// Findings as data: the kinds' ids.
#include "motobalance/study/finding.hpp"

#include <utility>

#include "motobalance/core/enum_names.hpp"

namespace motobalance::study {

namespace finding {

std::string to_string(UnitCircle c) {
  static constexpr EnumNames<UnitCircle, 3> kNames{
      {{UnitCircle::kOn, "on"}, {UnitCircle::kInside, "inside"}, {UnitCircle::kOutside, "outside"}}};
  return name_of(kNames, c);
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
