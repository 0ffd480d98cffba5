// Shared by the command-line tools: parses the arguments and runs the tool's body, turning parse
// errors and exceptions into one line on stderr and the documented exit codes (0 done, 2 bad
// input or a problem too large for the chosen method, 1 internal error).
#pragma once

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <new>
#include <sstream>
#include <string>

#include "object_search_planner/core/errors.h"

namespace osp {

// Validators for the CLIs' flags (`app.add_option(...)->check(osp::finiteIn(0, 1))`). A failing
// check is a CLI::ValidationError, printed as "TOOL: --flag: what was expected, got 'text'".

/// A finite number in [lo, hi] (`open_lo` / `open_hi`: that end excluded); NaN, inf, hex and
/// trailing garbage are refused (CLI::Range lets NaN through).
inline CLI::Validator finiteIn(double lo, double hi, bool open_lo = false, bool open_hi = false) {
  std::ostringstream range;
  range << (open_lo ? "(" : "[") << lo << ", " << hi << (open_hi ? ")" : "]");
  const std::string what = "a finite number in " + range.str();
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(begin, &end);
        const bool parsed = end != begin && *end == '\0' && errno != ERANGE &&
                            text.find_first_of("xXpP") == std::string::npos;  // no hex floats
        const bool inside = parsed && std::isfinite(v) && (open_lo ? v > lo : v >= lo) && (open_hi ? v < hi : v <= hi);
        return inside ? std::string() : "expected " + what + ", got '" + text + "'";
      },
      what.substr(2), "FINITE_IN");
}

/// An integer in [lo, hi] (decimal; "-1" for an unsigned flag is refused here, not wrapped).
inline CLI::Validator integerIn(long long lo, long long hi) {
  const std::string what = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(begin, &end, 10);
        const bool inside = end != begin && *end == '\0' && errno != ERANGE && v >= lo && v <= hi;
        return inside ? std::string() : "expected " + what + ", got '" + text + "'";
      },
      what.substr(3), "INTEGER_IN");
}

/// An input file: not a directory (a missing file is left to the reader, which says "cannot open").
inline CLI::Validator inputFile() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        std::error_code ec;
        return std::filesystem::is_directory(path, ec) ? path + ": is a directory" : std::string();
      },
      "FILE", "INPUT_FILE");
}

template <typename Body>
int runCli(const std::string& name, CLI::App& app, int argc, char** argv, Body body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  }
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const ProblemTooLarge& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << name << ": out of memory: the problem is too large for this method\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace osp
