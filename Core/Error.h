#pragma once
// Error type of the RadGather Core: every failure is reported by throwing rg::Error with a
// message a user can act on (file, line, what is wrong) and a kind, which tells a front end how
// to report it: the CLI's exit status (exitStatus), a warning rather than an error in VTK for
// an abort.
#include <stdexcept>
#include <string>

namespace rg {

enum class ErrorKind {
  Input,     ///< bad scene or options: the message names the file and line where there is one
  IO,        ///< the system refused: a file could not be read or written, or memory ran out
  Aborted,   ///< the caller asked to stop (a progress callback returned false)
  Internal   ///< a broken invariant: a bug in RadGather
};

class Error : public std::runtime_error {
public:
  explicit Error(const std::string& what, ErrorKind kind = ErrorKind::Input)
      : std::runtime_error(what), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

private:
  ErrorKind kind_;
};

/// "input", "I/O", "aborted", "internal".
inline const char* errorKindName(ErrorKind k) {
  switch (k) {
    case ErrorKind::Input: return "input";
    case ErrorKind::IO: return "I/O";
    case ErrorKind::Aborted: return "aborted";
    case ErrorKind::Internal: return "internal";
  }
  return "?";
}

/// The command line's exit status for an error of kind k: 1 input, 2 I/O, 3 internal, 130
/// aborted (the shell's status for SIGINT).
inline int exitStatus(ErrorKind k) {
  switch (k) {
    case ErrorKind::Input: return 1;
    case ErrorKind::IO: return 2;
    case ErrorKind::Internal: return 3;
    case ErrorKind::Aborted: return 130;
  }
  return 3;
}

} // namespace rg
