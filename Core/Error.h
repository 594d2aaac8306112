#pragma once
// Error type of the RadGather Core: every bad input is reported by throwing rg::Error
// with a message a user can act on (file, line, what is wrong).
#include <stdexcept>
#include <string>

namespace rg {
class Error : public std::runtime_error {
public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};
} // namespace rg
