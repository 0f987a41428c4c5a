#include "base/message_text.h"

#include <algorithm>

namespace gos {

std::string ShortenForMessage(const std::string& message, size_t max_word) {
  constexpr size_t kHead = 60, kTail = 20;
  max_word = std::max(max_word, kHead + kTail);
  std::string out;
  size_t i = 0;
  while (i < message.size()) {
    if (message[i] == ' ' || message[i] == '\n') {
      out += ' ';
      ++i;
      continue;
    }
    size_t end = i;
    while (end < message.size() && message[end] != ' ' && message[end] != '\n') ++end;
    const size_t length = end - i;
    if (length <= max_word) {
      out.append(message, i, length);
    } else {
      out.append(message, i, kHead);
      out += "...[" + std::to_string(length - kHead - kTail) + " bytes]...";
      out.append(message, end - kTail, kTail);
    }
    i = end;
  }
  return out;
}

}  // namespace gos
