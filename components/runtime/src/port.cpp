#include "mavi/runtime/port.hpp"

#include <regex>

namespace mavi {
namespace {

// The declared name cut at its placeholders: literal, placeholder, literal, ... (literals may be
// empty); an error on a '<' without its '>'.
std::vector<std::string> pieces(const std::string& declared) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (true) {
    const std::size_t open = declared.find('<', at);
    if (open == std::string::npos) break;
    const std::size_t close = declared.find('>', open);
    if (close == std::string::npos) {
      throw std::logic_error("topic '" + declared + "': a '<' without its '>'");
    }
    out.push_back(declared.substr(at, open - at));
    out.push_back(declared.substr(open, close + 1 - open));
    at = close + 1;
  }
  out.push_back(declared.substr(at));
  return out;
}

std::string escaped(const std::string& literal) {
  static const std::regex special(R"([.^$|()\[\]{}*+?\\])");
  return std::regex_replace(literal, special, R"(\$&)");
}

}  // namespace

std::string fill_topic(const std::string& declared, const TopicFill& fill) {
  const std::vector<std::string> p = pieces(declared);
  const std::size_t wanted = p.size() / 2;
  if (fill.values().size() != wanted) {
    throw std::logic_error("topic '" + declared + "' has " + std::to_string(wanted) +
                           " placeholder(s), given " + std::to_string(fill.values().size()) +
                           " value(s)");
  }
  std::string out = p[0];
  for (std::size_t i = 0; i < wanted; ++i) {
    if (fill.values()[i].empty()) {
      throw std::logic_error("topic '" + declared + "': " + p[2 * i + 1] + " filled with nothing");
    }
    out += fill.values()[i] + p[2 * i + 2];
  }
  return out;
}

bool topic_matches(const std::string& declared, const std::string& topic) {
  const std::vector<std::string> p = pieces(declared);
  if (p.size() == 1) return declared == topic;
  std::string pattern = escaped(p[0]);
  for (std::size_t i = 1; i < p.size(); i += 2) pattern += ".+" + escaped(p[i + 1]);
  return std::regex_match(topic, std::regex(pattern));
}

}  // namespace mavi
