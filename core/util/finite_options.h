#pragma once
// Command-line numbers are finite. CLI11's range checks compare, and every comparison with
// NaN is false, so `--tint nan` or `--error-target nan` passed them; "1e999" reads as
// infinity. This check runs on every option of both programs.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace brt {

// A value that reads entirely as a number must be a finite one (file names and words pass).
inline std::string check_finite_value(const std::string& value) {
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(value.c_str(), &end);
  const bool number = !value.empty() && end == value.c_str() + value.size();
  if (number && (!std::isfinite(x) || (errno == ERANGE && std::abs(x) > 1)))
    return "expected a finite number, got '" + value + "'";
  return "";
}

// Whole numbers without a sign (seeds, ranks): "-1" would otherwise wrap to 2^64 - 1.
inline const CLI::Validator kWholeNumber(
    [](const std::string& value) -> std::string {
      if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos)
        return "expected a whole number >= 0, got '" + value + "'";
      return "";
    },
    "N>=0", "whole number");

inline const CLI::Validator kPositive(
    [](const std::string& value) -> std::string {
      char* end = nullptr;
      const double x = std::strtod(value.c_str(), &end);
      if (value.empty() || end != value.c_str() + value.size() || !(x > 0) || !std::isfinite(x))
        return "expected a positive finite number, got '" + value + "'";
      return "";
    },
    "X>0", "positive");

// Adds the check to every option of `app` and of its subcommands, recursively.
inline void refuse_non_finite_numbers(CLI::App& app) {
  for (CLI::Option* option : app.get_options())
    if (option->get_expected_min() > 0) option->check(CLI::Validator(check_finite_value, "FINITE", "finite"));
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) refuse_non_finite_numbers(*sub);
}

}  // namespace brt
