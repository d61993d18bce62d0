#pragma once
// The bench tools' whole-number options (fracviz_packing_run, fracviz_record_layout): the value of
// `key` as a number >= 0, or a message naming the program, the option and the text, and exit 2.
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace fracviz::bench {

inline long wholeNumber(const char* program, std::string_view key, const char* text) {
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value < 0) {
    std::fprintf(stderr, "%s: %.*s: expected a whole number >= 0, got \"%s\"\n", program, static_cast<int>(key.size()),
                 key.data(), text);
    std::exit(2);
  }
  return value;
}

}  // namespace fracviz::bench
