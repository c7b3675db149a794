#include "mavi/cli/cli.hpp"

#include <cstdlib>

namespace mavi::cli {

std::optional<int> parse(CLI::App& app, int argc, const char* const* argv, std::ostream& out,
                         std::ostream& err) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::Success& e) {  // --help: CLI11 prints the usage
    return app.exit(e, out, err);
  } catch (const CLI::ParseError& e) {
    // Not app.exit(): it adds a second line ("Run with --help ..."), and its codes are CLI11's
    // own (105, 109, ...), where every MAVI tool has answered a bad command line with 2.
    // CLI11 checks what is required before it looks for arguments it did not expect, so that
    // `mavi_goal --no-such-option` would say "x is required". The unknown argument is the likelier
    // mistake (a misspelt option that was to give the required value): it is named first.
    const std::vector<std::string> unexpected = app.remaining(true);
    if (!app.get_allow_extras() && !unexpected.empty() &&
        dynamic_cast<const CLI::ExtrasError*>(&e) == nullptr)
      return usage_error(app, CLI::ExtrasError(unexpected).what(), err);
    return usage_error(app, e.what(), err);
  }
}

int usage_error(const CLI::App& app, const std::string& message, std::ostream& err) {
  err << app.get_name() << ": " << one_line(message) << "; see " << app.get_name() << " --help"
      << std::endl;
  return kUsageError;
}

std::string one_line(const std::string& message) {
  std::string line;
  bool pending_break = false;
  for (const char c : message) {
    if (c == '\n' || c == '\r') {
      pending_break = true;
      continue;
    }
    if (pending_break) {
      if (c == ' ' || c == '\t') continue;
      while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.pop_back();
      if (!line.empty()) line += "; ";
      pending_break = false;
    }
    line += c;
  }
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.pop_back();
  return line;
}

bool Interval::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above_lo = lo_open_ ? v > lo_ : v >= lo_;
  const bool below_hi = hi_open_ ? v < hi_ : v <= hi_;
  return above_lo && below_hi;
}

std::string Interval::str() const {
  const bool lo_bounded = std::isfinite(lo_), hi_bounded = std::isfinite(hi_);
  if (!lo_bounded && !hi_bounded) return "";
  if (!hi_bounded) return (lo_open_ ? "> " : ">= ") + detail::format_double(lo_);
  if (!lo_bounded) return (hi_open_ ? "< " : "<= ") + detail::format_double(hi_);
  return (lo_open_ ? "(" : "[") + detail::format_double(lo_) + ", " + detail::format_double(hi_) +
         (hi_open_ ? ")" : "]");
}

namespace detail {

std::string allowed_text(const Interval& allowed, bool integer, bool non_negative) {
  const std::string range = allowed.str();
  const std::string kind = integer ? "an integer" : "a number";
  if (range.empty()) return non_negative ? "a non-negative integer" : kind;
  if (range.front() == '[' || range.front() == '(') return kind + " in " + range;
  return kind + " " + range;
}

std::string format_double(double v) {
  // Whole numbers in full ("1000000", where to_chars' shortest form is "1e+06").
  if (std::abs(v) < 1e15 && v == std::floor(v)) return std::to_string(static_cast<long long>(v));
  char text[32];
  const auto [end, error] = std::to_chars(text, text + sizeof text, v);
  return error == std::errc() ? std::string(text, end) : std::to_string(v);
}

}  // namespace detail

const char* process_environment(const char* name) { return std::getenv(name); }

std::optional<int> domain_from_environment(const Environment& environment, int max_domain) {
  for (const char* variable : {"MAVI_DOMAIN_ID", "ROS_DOMAIN_ID"}) {
    const char* text = environment(variable);
    if (text == nullptr || *text == '\0') continue;
    const std::optional<int> domain = parse_number<int>(text);
    if (!domain || *domain < 0 || *domain > max_domain) {
      throw CLI::ValidationError(std::string(variable) + " = '" + text +
                                 "' is not a DDS domain id (an integer in [0, " +
                                 std::to_string(max_domain) + "])");
    }
    return domain;
  }
  return std::nullopt;
}

namespace {

std::string domain_help(const std::string& fallback) {
  return "DDS domain id (else $MAVI_DOMAIN_ID, else $ROS_DOMAIN_ID, else " + fallback + ")";
}

}  // namespace

CLI::Option* add_domain_option(CLI::App& app, int& domain, int max_domain,
                               Environment environment) {
  CLI::Option* option = add_number(app, "--domain", domain, Interval::closed(0, max_domain),
                                   domain_help(std::to_string(domain)));
  app.final_callback([option, &domain, max_domain, environment = std::move(environment)] {
    if (option->count() > 0) return;
    if (const std::optional<int> named = domain_from_environment(environment, max_domain))
      domain = *named;
  });
  return option;
}

CLI::Option* add_domain_option(CLI::App& app, std::optional<int>& domain,
                               const std::string& fallback, int max_domain,
                               Environment environment) {
  CLI::Option* option =
      add_number(app, "--domain", domain, Interval::closed(0, max_domain), domain_help(fallback));
  app.final_callback([option, &domain, max_domain, environment = std::move(environment)] {
    if (option->count() > 0) return;
    domain = domain_from_environment(environment, max_domain);
  });
  return option;
}

}  // namespace mavi::cli
