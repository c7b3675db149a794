#include "mavi/runtime/port.hpp"

namespace mavi {
namespace {

// [begin, end) of the placeholder "<...>" in a declared name; npos if none.
std::pair<std::size_t, std::size_t> placeholder(const std::string& declared) {
  const std::size_t open = declared.find('<');
  if (open == std::string::npos) return {std::string::npos, std::string::npos};
  const std::size_t close = declared.find('>', open);
  if (close == std::string::npos) {
    throw std::logic_error("topic '" + declared + "': a '<' without its '>'");
  }
  return {open, close + 1};
}

}  // namespace

std::string fill_topic(const std::string& declared, const std::string& fill) {
  const auto [begin, end] = placeholder(declared);
  if (begin == std::string::npos) {
    if (!fill.empty()) {
      throw std::logic_error("topic '" + declared + "' has no placeholder to fill with '" + fill +
                             "'");
    }
    return declared;
  }
  if (fill.empty()) {
    throw std::logic_error("topic '" + declared + "': its placeholder needs a value");
  }
  return declared.substr(0, begin) + fill + declared.substr(end);
}

bool topic_matches(const std::string& declared, const std::string& topic) {
  const auto [begin, end] = placeholder(declared);
  if (begin == std::string::npos) return declared == topic;
  const std::string head = declared.substr(0, begin), tail = declared.substr(end);
  return topic.size() > head.size() + tail.size() && topic.compare(0, head.size(), head) == 0 &&
         topic.compare(topic.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace mavi
