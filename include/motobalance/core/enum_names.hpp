// The words of an enum, written once: a table of {value, word} that both names a value (to_string)
// and reads a word back (a file's key, a command-line option), so the two can never disagree.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace motobalance {

/// One entry of an EnumNames table: an enumerator and the word that names it.
/// The word is a C string (a literal) so that a to_string returning `const char*` hands it out as is.
template <class E>
struct EnumName {
  E value;
  const char* word;
};

/// The words of enum `E`, one entry per enumerator, in the order an error message lists them.
template <class E, std::size_t N>
using EnumNames = std::array<EnumName<E>, N>;

/// The word of `value` in `table`, or "?" for a value the table does not hold (an integer cast to
/// the enum, outside its enumerators).
template <class E, std::size_t N>
constexpr const char* name_of(const EnumNames<E, N>& table, E value) noexcept {
  for (const EnumName<E>& e : table) {
    if (e.value == value) return e.word;
  }
  return "?";
}

/// The value whose word is `word` (compared exactly, case included), or nullopt for any other word.
template <class E, std::size_t N>
constexpr std::optional<E> parse_as(const EnumNames<E, N>& table, std::string_view word) noexcept {
  for (const EnumName<E>& e : table) {
    if (word == e.word) return e.value;
  }
  return std::nullopt;
}

/// The words of `table` in its order.
template <class E, std::size_t N>
std::vector<std::string> words_of(const EnumNames<E, N>& table) {
  std::vector<std::string> words;
  words.reserve(N);
  for (const EnumName<E>& e : table) words.emplace_back(e.word);
  return words;
}

/// The words joined for an error message: "a", "a or b", "a, b or c".
std::string alternatives(const std::vector<std::string>& words);

/// alternatives(words_of(table)): "it must be " + alternatives(kNames) lists the accepted words.
template <class E, std::size_t N>
std::string alternatives(const EnumNames<E, N>& table) {
  return alternatives(words_of(table));
}

/// The position of `value` in `table` (N for a value it does not hold), for code that stores a
/// choice as its index in words_of(table).
template <class E, std::size_t N>
constexpr std::size_t index_of(const EnumNames<E, N>& table, E value) noexcept {
  for (std::size_t i = 0; i < N; ++i) {
    if (table[i].value == value) return i;
  }
  return N;
}

}  // namespace motobalance
