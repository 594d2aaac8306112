#pragma once
// Shared by the fuzz targets: the readers take paths (and read the files they include), so each
// input is written to files in a directory of this process in /dev/shm (a RAM disk), split into
// files at lines "%%%" (not the first line): the first part is the main file, the next ones are the files it may refer
// to (names per target). An rg::Error of kind Input or IO is a clear error and fine; anything
// else (another exception, an Internal error, a crash, a leak, a hang) is a bug and stops the run.
#include "Error.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

namespace rg::fuzz {

/// The directory of this process's files, made once and removed at exit.
inline const std::string& dir() {
  static const std::string d = [] {
    char tmpl[] = "/dev/shm/radgather-fuzz-XXXXXX";
    if (!mkdtemp(tmpl)) {
      std::perror("mkdtemp");
      std::abort();
    }
    std::string s = tmpl;
    static std::string removeAtExit = s;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(removeAtExit, ec);
    });
    return s;
  }();
  return d;
}

/// The parts of the input between lines "%%%" (at most `most`: the last one keeps the rest).
inline std::vector<std::string_view> split(const uint8_t* data, size_t size, size_t most) {
  std::string_view s(reinterpret_cast<const char*>(data), size);
  const std::string_view sep = "\n%%%\n";
  std::vector<std::string_view> parts;
  size_t at;
  while (parts.size() + 1 < most && (at = s.find(sep)) != std::string_view::npos) {
    parts.push_back(s.substr(0, at + 1));  // the part keeps its last newline
    s.remove_prefix(at + sep.size());
  }
  parts.push_back(s);
  return parts;
}

/// Writes `names[i]` in directory d with part i (an empty file when there is no part i); returns
/// the path of names[0]. The regression tests (Testing/Core/TestFuzzRegressions.cpp) use it too.
inline std::string writeParts(const std::string& d, const uint8_t* data, size_t size,
                              const std::vector<std::string>& names) {
  const std::vector<std::string_view> parts = split(data, size, names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string p = d + "/" + names[i];
    std::FILE* f = std::fopen(p.c_str(), "wb");
    if (!f) {
      std::perror(p.c_str());
      std::abort();
    }
    if (i < parts.size() && !parts[i].empty() && std::fwrite(parts[i].data(), 1, parts[i].size(), f) != parts[i].size()) {
      std::perror(p.c_str());
      std::abort();
    }
    std::fclose(f);
  }
  return d + "/" + names[0];
}

/// Runs fn(); a clear rg::Error (Input, IO) is accepted, anything else aborts with its message.
template <class Fn>
void expectCleanResult(Fn&& fn) {
  try {
    fn();
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::Input || e.kind() == ErrorKind::IO) return;
    std::fprintf(stderr, "rg::Error of kind %s: %s\n", errorKindName(e.kind()), e.what());
    std::abort();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "exception other than rg::Error: %s\n", e.what());
    std::abort();
  }
}

}  // namespace rg::fuzz
