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

/// Runs `f` and returns its result; an Error it throws is thrown again as the same type with
/// "`context`: " before its message, so that a message says where (file, design, option) and what.
template <class F>
auto in_context(const std::string& context, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const ParseError& e) {
    throw ParseError(context + ": " + e.what());
  } catch (const DimensionError& e) {
    throw DimensionError(context + ": " + e.what());
  } catch (const TimebaseError& e) {
    throw TimebaseError(context + ": " + e.what());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(context + ": " + e.what());
  } catch (const NoSolution& e) {
    throw NoSolution(context + ": " + e.what());
  } catch (const Error& e) {
    throw Error(context + ": " + e.what());
  }
}

}  // namespace motobalance
