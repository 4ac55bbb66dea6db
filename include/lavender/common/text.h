// Small helpers for the words of messages, tables and reports.
#pragma once

#include <string>
#include <string_view>

namespace lavender {

// "1 run", "2 runs", "0 runs": a count and its noun, plural by an "s".
std::string count_of(long long n, std::string_view noun);

}  // namespace lavender
