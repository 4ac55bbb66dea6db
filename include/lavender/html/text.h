// Text into HTML: escaping, base64 for data URIs, and links to files.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace lavender::html {

// Text for an HTML element's content or an attribute value (quoted with
// either quote): & < > " ' become entities; control characters other than
// tab, line feed and carriage return (which HTML does not allow) and bytes
// that are not valid UTF-8 become U+FFFD, so that any file's text can be
// shown as it is without changing the page around it.
std::string escape(std::string_view text);

// RFC 4648 base64 (the standard alphabet, '=' padding, no line breaks).
std::string base64(std::string_view bytes);

// "data:<mime>;base64,<bytes>".
std::string data_uri(std::string_view mime, std::string_view bytes);

// A relative path as a URL for href or src: each byte outside RFC 3986's
// unreserved characters (A-Z a-z 0-9 - . _ ~) percent-encoded, '/' between
// the path's parts. "run 1/run.mp4" -> "run%201/run.mp4". A path with a
// scheme ("javascript:...") thus stays a relative path. Escape it as any
// attribute value.
std::string path_url(const std::filesystem::path& relative);

}  // namespace lavender::html
