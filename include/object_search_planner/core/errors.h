// Typed exceptions of the core library. Messages name the file, field or parameter at fault so
// that CLIs can print them as one line and the node can return them as `message`.
#pragma once

#include <stdexcept>
#include <string>

namespace osp {

/// Malformed or out-of-range input: files, fields, numbers, budgets.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The problem is well formed but too large for the chosen method (e.g. DP state space).
class ProblemTooLarge : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A solver failed in a way that is a bug or a solver-library failure, never a user error.
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace osp
