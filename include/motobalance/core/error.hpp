// The exception family of motobalance. Library code throws these and never prints or exits;
// the command line maps them to exit codes (every one of them is "bad input", exit status 2).
#pragma once

#include <stdexcept>
#include <string>

namespace motobalance {

/// Base of every error motobalance throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An argument has a value the function cannot accept (NaN, negative mass, Ts <= 0, ...).
/// The message names the argument or field and the reason.
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// A broken contract: matrix sizes that do not fit together. The message reports the sizes.
class DimensionError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

/// Models on different timebases were combined (continuous with discrete, or two sampling times).
class TimebaseError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

/// A well-formed problem that has no solution: an uncontrollable pair for placement, a Riccati
/// equation without a stabilizing solution, an impossible pole multiplicity.
class NoSolution : public Error {
 public:
  using Error::Error;
};

/// A malformed input file (TOML syntax, missing or unknown key, wrong type). The message names
/// the file and the key.
class ParseError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

}  // namespace motobalance
