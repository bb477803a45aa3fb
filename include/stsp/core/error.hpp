#pragma once
#include <stdexcept>
#include <string>

namespace stsp {

// Every failure the toolkit reports to a user is an Error: its message is one
// line that names the offending value, so front ends can print it verbatim.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad user input (parameters, files, options): front ends exit with status 2.
class InputError : public Error {
 public:
  using Error::Error;
};

// A numerical method that did not deliver (integrator flag, no convergence).
class NumericalError : public Error {
 public:
  using Error::Error;
};

}  // namespace stsp
