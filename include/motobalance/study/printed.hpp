// Values as the thesis printed them, and the comparison of computed values against them.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "motobalance/core/types.hpp"

namespace motobalance::study {

/// A printed number: its text, its value and half a unit of its last printed digit (the largest
/// difference that rounding explains).
struct PrintedValue {
  std::string text;
  double value;
  double half_unit;
  int decimals;  ///< digits after the decimal point, counting the exponent (4.46e-4: 6)
};
/// Parses "96.52", "-1.0235", "4.46e-4", "130000"; throws ParseError otherwise. An integer printed
/// without a decimal point is exact to its last nonzero digit: its trailing zeros are placeholders
/// ("168990": 16899 x 10, half unit 5; "130000": half unit 5000; "0" and "549": half unit 0.5).
PrintedValue parse_printed(const std::string& text);

/// A printed table or vector: rows of printed values (a scalar is 1x1, a vector is n x 1).
using PrintedMatrix = std::vector<std::vector<PrintedValue>>;

/// One computed value beside its printed counterpart.
struct Comparison {
  std::string quantity;  ///< e.g. "A(2,1)"
  PrintedValue printed;
  double computed;
  double deviation;      ///< computed - printed
  bool within_rounding;  ///< |deviation| <= half a unit of the last printed digit (+ 1e-12 relative)
  bool truncated;        ///< not within rounding, but the computed value cut off after the printed
                         ///< digits gives the printed text (the thesis truncates in places); never
                         ///< at an integer's placeholder zeros (160 is not 169 cut off)
};
Comparison compare(const std::string& quantity, const PrintedValue& printed, double computed);
/// Element-wise comparison of a matrix; names entries `name(i,j)` (1-based) or `name(i)` for vectors.
std::vector<Comparison> compare(const std::string& name, const PrintedMatrix& printed,
                                const Matrix& computed);
/// Complex values against printed ones: each printed row (one real value, or [re, im]) is matched
/// with the nearest computed value (each used once). A printed real value must have a computed
/// imaginary part that rounds to zero; a printed pair gives two comparisons, (re) and (im).
std::vector<Comparison> compare_roots(const std::string& name, const PrintedMatrix& printed,
                                      const CVector& computed);

/// The printed values of a study: `[printed."<id>"]` tables of the study file, each key a string,
/// an array of strings or an array of arrays of strings. Looked up as `id.key`.
class PrintedValues {
 public:
  /// Throws ParseError for malformed entries; `origin` names the file.
  static PrintedValues parse(const std::string& toml_text, const std::string& origin);
  /// Throws InvalidArgument naming `key` when it is absent.
  const PrintedMatrix& at(const std::string& key) const;
  bool contains(const std::string& key) const { return values_.count(key) != 0; }

 private:
  std::map<std::string, PrintedMatrix> values_;
};

}  // namespace motobalance::study
