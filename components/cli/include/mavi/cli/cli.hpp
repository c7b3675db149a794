#pragma once
// The command line of every MAVI executable, on CLI11 (Debian's libcli11-dev).
//
// What the tools share, so that each one behaves the same (issue 17, point 7):
// - `--help` prints the usage on stdout and the tool exits 0;
// - a bad argument (an unknown option, a missing value, a value of the wrong type or out of its
//   range) prints ONE line on stderr naming the argument and what it allows, and the tool exits 2
//   (kUsageError) before anything starts;
// - the DDS domain: `--domain N`, else MAVI_DOMAIN_ID, else ROS_DOMAIN_ID, else the tool's own
//   fallback; a bad value in a variable is a usage error naming the variable.
//
// A main builds a CLI::App, adds its options (numbers through add_number, so that they are parsed
// strictly and checked against their range), and then:
//   if (auto code = mavi::cli::parse(app, argc, argv)) return *code;
//
// CLI11's header is large: include this header only in mains, never in a library's header.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace mavi::cli {

// The exit code of a bad command line: nothing was started.
inline constexpr int kUsageError = 2;

// The highest DDS domain id: with Fast DDS's default port mapping (RTPS: 7400 + 250 · domain +
// offsets) higher ids give ports above 65535.
inline constexpr int kMaxDomain = 232;

// Runs CLI11 on the command line. Returns nothing when the program goes on; otherwise the code
// main is to return: 0 after --help (the usage is on `out`), kUsageError after a bad argument (one
// line on `err`: "<tool>: <what is wrong>; see <tool> --help").
std::optional<int> parse(CLI::App& app, int argc, const char* const* argv,
                         std::ostream& out = std::cout, std::ostream& err = std::cerr);

// A bad command line found after parsing (two arguments that do not go together, say): writes
// `message` as parse writes its errors, on one line, and returns kUsageError.
int usage_error(const CLI::App& app, const std::string& message, std::ostream& err = std::cerr);

// `message` on one line: line breaks (and the blanks around them) become "; ", trailing blanks go.
std::string one_line(const std::string& message);

// The values a number may take: an interval with open or closed ends, or any finite number.
class Interval {
 public:
  // Every finite number.
  static Interval any() { return Interval(); }
  // [lo, hi], (lo, hi), (lo, hi], [lo, hi).
  static Interval closed(double lo, double hi) { return Interval(lo, hi, false, false); }
  static Interval open(double lo, double hi) { return Interval(lo, hi, true, true); }
  static Interval left_open(double lo, double hi) { return Interval(lo, hi, true, false); }
  static Interval right_open(double lo, double hi) { return Interval(lo, hi, false, true); }
  // >= lo, > lo.
  static Interval at_least(double lo) { return Interval(lo, kInf, false, true); }
  static Interval above(double lo) { return Interval(lo, kInf, true, true); }

  bool contains(double v) const;
  // "[0, 232]", "(0, 3600]", ">= 0", "> 0"; empty for any().
  std::string str() const;

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  Interval() : Interval(-kInf, kInf, true, true) {}
  Interval(double lo, double hi, bool lo_open, bool hi_open)
      : lo_(lo), hi_(hi), lo_open_(lo_open), hi_open_(hi_open) {}
  double lo_, hi_;
  bool lo_open_, hi_open_;
};

namespace detail {
// "a number in (0, 3600]", "an integer in [0, 232]", "a non-negative integer", "a number".
std::string allowed_text(const Interval& allowed, bool integer, bool non_negative);
// The shortest text that reads back as `v` ("0.5", "120", "1000000").
std::string format_double(double v);
}  // namespace detail

// The whole of `text` as a number of type T, in decimal: an optional sign ('-' only where T has
// one), no blanks, no hexadecimal or octal (std::stoi's "010" is 10 here, not CLI11's 8), finite.
// Nothing when it is not one or does not fit in T.
template <class T>
std::optional<T> parse_number(std::string_view text) {
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>);
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text.front() == '-') return std::nullopt;  // "+-1"
  }
  T value{};
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || stop != end) return std::nullopt;
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value)) return std::nullopt;
  }
  return value;
}

// A CLI11 check of one value: a number of type T within `allowed`, else "'<text>' is not <an
// integer in [0, 232]>" (CLI11 puts the option's name before it).
template <class T>
CLI::Validator number_check(const Interval& allowed) {
  const std::string what =
      detail::allowed_text(allowed, std::is_integral_v<T>, std::is_unsigned_v<T>);
  return CLI::Validator(
      [allowed, what](std::string& text) -> std::string {
        const std::optional<T> v = parse_number<T>(text);
        if (v && allowed.contains(static_cast<double>(*v))) return {};
        return "'" + text + "' is not " + what;
      },
      allowed.str());
}

namespace detail {
template <class T>
const char* type_name() {
  return std::is_floating_point_v<T> ? "FLOAT" : std::is_unsigned_v<T> ? "UINT" : "INT";
}
template <class T>
std::string format_number(T v) {
  if constexpr (std::is_integral_v<T>) {
    return std::to_string(v);
  } else {
    return format_double(static_cast<double>(v));
  }
}
}  // namespace detail

// Adds an option ("--seconds") or a positional argument ("seconds") taking one number in
// `allowed`. `value` keeps what it holds when the argument is not given, shown as the default.
template <class T>
CLI::Option* add_number(CLI::App& app, const std::string& name, T& value, const Interval& allowed,
                        const std::string& description) {
  CLI::Option* option = app.add_option(
      name,
      [&value](const CLI::results_t& results) {
        value = *parse_number<T>(results.back());  // checked before: number_check
        return true;
      },
      description);
  option->type_name(detail::type_name<T>())
      ->check(number_check<T>(allowed))
      ->default_str(detail::format_number(value));
  return option;
}

// The same for a number that has no default: empty until given.
template <class T>
CLI::Option* add_number(CLI::App& app, const std::string& name, std::optional<T>& value,
                        const Interval& allowed, const std::string& description) {
  CLI::Option* option = app.add_option(
      name,
      [&value](const CLI::results_t& results) {
        value = *parse_number<T>(results.back());
        return true;
      },
      description);
  option->type_name(detail::type_name<T>())->check(number_check<T>(allowed));
  return option;
}

// Adds an option that may be repeated (`--remove 3 --remove 5`, or `--remove 3 5`), each value a
// number in `allowed`, appended to `values` in order.
template <class T>
CLI::Option* add_numbers(CLI::App& app, const std::string& name, std::vector<T>& values,
                         const Interval& allowed, const std::string& description) {
  CLI::Option* option = app.add_option(
      name,
      [&values](const CLI::results_t& results) {
        values.clear();
        for (const std::string& text : results) values.push_back(*parse_number<T>(text));
        return true;
      },
      description);
  option->type_name(detail::type_name<T>())
      ->type_size(1)
      ->expected(1, CLI::detail::expected_max_vector_size)
      ->allow_extra_args()
      ->check(number_check<T>(allowed));
  return option;
}

// --- The DDS domain ---

// Reads an environment variable: nullptr when it is not set (std::getenv's contract).
using Environment = std::function<const char*(const char* name)>;
const char* process_environment(const char* name);

// The domain the environment names: MAVI_DOMAIN_ID, else ROS_DOMAIN_ID (a variable that is unset or
// empty names none); nothing when neither does. Only the variable in force is read. Throws
// CLI::ValidationError naming the variable when its value is not an integer in [0, max_domain].
std::optional<int> domain_from_environment(const Environment& environment = process_environment,
                                           int max_domain = kMaxDomain);

// Adds `--domain N` (an integer in [0, max_domain]) and, once the command line is parsed, settles
// `domain`: the option, else MAVI_DOMAIN_ID, else ROS_DOMAIN_ID, else what `domain` holds (the
// tool's default). A bad variable is a usage error of parse. Takes the app's final_callback.
CLI::Option* add_domain_option(CLI::App& app, int& domain, int max_domain = kMaxDomain,
                               Environment environment = process_environment);

// The same where the fallback is known only later (mavi_bringup: the launch file's domain):
// `domain` stays empty when neither the option nor a variable names one. `fallback` describes the
// fallback in the help.
CLI::Option* add_domain_option(CLI::App& app, std::optional<int>& domain,
                               const std::string& fallback, int max_domain = kMaxDomain,
                               Environment environment = process_environment);

}  // namespace mavi::cli
