#pragma once
// The files the station serves: a request target resolved to a regular file inside the web root,
// or nothing (PROTOCOL.md, "HTTP": 404 for a path that leaves the root or names nothing).
//
// What can lead out of a root, and what stops each:
//  - `..` segments, spelt out or percent-encoded (%2e%2e, %2E.): the target is percent-decoded
//    first, then any `..` segment refuses it (no normalisation that could be fooled);
//  - an encoded slash or NUL (%2f hides a segment boundary, %00 cuts a C path short): a decoded
//    NUL, a backslash or a malformed escape refuse it;
//  - a symlink inside the root that points out of it: the candidate is made canonical (every
//    symlink resolved) and must still lie under the canonical root, compared path element by
//    element (so /srv/web2 is not under /srv/web).
// Pure file-system logic, no server: tested on a temporary directory with symlinks.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace mavi::station {

class WebRoot {
 public:
  // `root` need not exist yet (valid() says whether it does); it is made canonical here.
  explicit WebRoot(const std::filesystem::path& root);

  bool valid() const { return valid_; }  // the root exists and is a directory
  const std::filesystem::path& root() const { return root_; }

  // The file a request target names (`/`, `/js/app.js?x=1`): its canonical path under the root;
  // `/` and a directory give its index.html. nullopt: outside the root, malformed, or no such file.
  std::optional<std::filesystem::path> resolve(std::string_view target) const;

 private:
  std::filesystem::path root_;
  bool valid_ = false;
};

// Percent-decoding of a URL path or query value (`+` is not a space in a path: left as it is).
// nullopt for a malformed escape (`%`, `%4`, `%zz`).
std::optional<std::string> percent_decode(std::string_view text);

// The value of `key` in a query string (`a=1&token=abc`), percent-decoded; nullopt when absent or
// malformed.
std::optional<std::string> query_value(std::string_view query, std::string_view key);

// The Content-Type for a file, by extension (.html .js .mjs .css .png .svg .json .ico; others
// application/octet-stream).
std::string_view content_type(const std::filesystem::path& file);

}  // namespace mavi::station
