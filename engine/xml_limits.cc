#include "engine/xml_limits.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "base/error.h"

namespace gos {

namespace {

constexpr size_t kStop = std::string_view::npos;

// TinyXML's character classes: bytes >= 127 count as letters (it cannot classify Unicode).
bool IsWhiteSpace(char c) {
  return std::isspace(static_cast<unsigned char>(c)) || c == '\n' || c == '\r';
}
bool IsNameStart(char c) {
  const unsigned char u = static_cast<unsigned char>(c);
  return u >= 127 || std::isalpha(u) || c == '_';
}
bool IsNameChar(char c) {
  const unsigned char u = static_cast<unsigned char>(c);
  return u >= 127 || std::isalnum(u) || c == '_' || c == '-' || c == '.' || c == ':';
}

bool StartsWith(std::string_view text, size_t at, std::string_view prefix, bool ignore_case) {
  if (text.size() - at < prefix.size()) return false;
  for (size_t k = 0; k < prefix.size(); ++k) {
    char a = text[at + k], b = prefix[k];
    if (ignore_case) {
      a = static_cast<char>(std::tolower(static_cast<unsigned char>(a)));
      b = static_cast<char>(std::tolower(static_cast<unsigned char>(b)));
    }
    if (a != b) return false;
  }
  return true;
}

// TinyXML skips white space and, in UTF-8 documents, the byte-order mark and the two
// non-characters U+FFFE and U+FFFF (EF BB BF, EF BF BE, EF BF BF).
size_t SkipWhiteSpace(std::string_view text, size_t at) {
  while (at < text.size()) {
    if (StartsWith(text, at, "\xef\xbb\xbf", false) ||
        StartsWith(text, at, "\xef\xbf\xbe", false) ||
        StartsWith(text, at, "\xef\xbf\xbf", false)) {
      at += 3;
    } else if (IsWhiteSpace(text[at])) {
      at += 1;
    } else {
      break;
    }
  }
  return at;
}

// Past `terminator` at or after `at`; kStop when it never comes.
size_t PastTerminator(std::string_view text, size_t at, std::string_view terminator) {
  const size_t found = text.find(terminator, at);
  return found == kStop ? kStop : found + terminator.size();
}

// An entity at `at` ('&') in text or a quoted value (TiXmlBase::GetEntity). A character
// reference "&#x...;" or "&#...;" runs to the first ';' however far, if everything between
// the last 'x' (or '#') and the ';' is a digit: that span may hide tags and quotes. Returns the
// position after it, kStop where TinyXML fails.
size_t SkipEntity(std::string_view text, size_t at) {
  if (at + 2 >= text.size() || text[at + 1] != '#') return at + 1;  // named or a bare '&'
  const bool hex = text[at + 2] == 'x';
  if (hex && at + 3 >= text.size()) return kStop;
  const size_t semicolon = text.find(';', at + (hex ? 3 : 2));
  if (semicolon == kStop) return kStop;
  for (size_t k = semicolon - 1; text[k] != (hex ? 'x' : '#'); --k) {
    const unsigned char c = static_cast<unsigned char>(text[k]);
    if (!(hex ? std::isxdigit(c) : std::isdigit(c))) return kStop;
  }
  return semicolon + 1;
}

// Text up to `terminator` (TiXmlBase::ReadText), entities included; the position after the
// terminator, kStop when it never comes or an entity fails.
size_t SkipText(std::string_view text, size_t at, char terminator) {
  while (at < text.size()) {
    if (text[at] == terminator) return at + 1;
    at = text[at] == '&' ? SkipEntity(text, at) : at + 1;
    if (at == kStop) return kStop;
  }
  return kStop;
}

// One attribute at `at` (TiXmlAttribute::Parse): a name, '=', then a quoted value or a bare
// one up to white space, '/' or '>'. Returns the position after it, kStop on a syntax error.
size_t SkipAttribute(std::string_view text, size_t at) {
  if (at >= text.size() || !IsNameStart(text[at])) return kStop;
  while (at < text.size() && IsNameChar(text[at])) ++at;
  at = SkipWhiteSpace(text, at);
  if (at >= text.size() || text[at] != '=') return kStop;
  at = SkipWhiteSpace(text, at + 1);
  if (at >= text.size()) return kStop;
  if (text[at] == '\'' || text[at] == '"') return SkipText(text, at + 1, text[at]);
  while (at < text.size() && !IsWhiteSpace(text[at]) && text[at] != '/' && text[at] != '>') {
    if (text[at] == '\'' || text[at] == '"') return kStop;
    ++at;
  }
  return at < text.size() ? at : kStop;
}

// "<?xml ...>" from just after "<?xml" (TiXmlDeclaration::Parse).
size_t SkipDeclaration(std::string_view text, size_t at) {
  while (at < text.size()) {
    if (text[at] == '>') return at + 1;
    at = SkipWhiteSpace(text, at);
    if (at >= text.size()) return kStop;
    if (StartsWith(text, at, "version", true) || StartsWith(text, at, "encoding", true) ||
        StartsWith(text, at, "standalone", true)) {
      at = SkipAttribute(text, at);
      if (at == kStop) return kStop;
    } else {
      while (at < text.size() && text[at] != '>' && !IsWhiteSpace(text[at])) ++at;
    }
  }
  return kStop;
}

// Length of the valid UTF-8 sequence at `at`, 0 when it is not one.
size_t Utf8SequenceLength(std::string_view text, size_t at) {
  const unsigned char lead = static_cast<unsigned char>(text[at]);
  if (lead < 0x80) return 1;
  size_t length = 0;
  unsigned char min_second = 0x80, max_second = 0xbf;
  if (lead >= 0xc2 && lead <= 0xdf) {
    length = 2;
  } else if (lead >= 0xe0 && lead <= 0xef) {
    length = 3;
    if (lead == 0xe0) min_second = 0xa0;  // overlong
    if (lead == 0xed) max_second = 0x9f;  // surrogates
  } else if (lead >= 0xf0 && lead <= 0xf4) {
    length = 4;
    if (lead == 0xf0) min_second = 0x90;  // overlong
    if (lead == 0xf4) max_second = 0x8f;  // beyond U+10FFFF
  } else {
    return 0;
  }
  if (text.size() - at < length) return 0;
  for (size_t k = 1; k < length; ++k) {
    const unsigned char c = static_cast<unsigned char>(text[at + k]);
    const unsigned char lo = k == 1 ? min_second : 0x80, hi = k == 1 ? max_second : 0xbf;
    if (c < lo || c > hi) return 0;
  }
  return length;
}

}  // namespace

int XmlElementDepth(std::string_view text) {
  int depth = 0, deepest = 0;
  size_t at = 0;
  while (at < text.size()) {
    if (text[at] != '<') {  // text between tags
      at = text[at] == '&' ? SkipEntity(text, at) : at + 1;
      if (at == kStop) break;
      continue;
    }
    if (StartsWith(text, at, "</", false)) {  // an end tag closes the innermost element
      if (depth > 0) --depth;
      at = PastTerminator(text, at, ">");
    } else if (StartsWith(text, at, "<?xml", true)) {
      at = SkipDeclaration(text, at + 5);
    } else if (StartsWith(text, at, "<!--", false)) {
      at = PastTerminator(text, at + 4, "-->");
    } else if (StartsWith(text, at, "<![CDATA[", false)) {
      at = PastTerminator(text, at + 9, "]]>");
    } else if (StartsWith(text, at, "<!", false) || at + 1 >= text.size() ||
               !IsNameStart(text[at + 1])) {
      at = PastTerminator(text, at, ">");  // TiXmlUnknown: up to the first '>'
    } else {
      // A start tag: TinyXML is one call deeper from here (and keeps the element in the tree
      // if its attributes fail). Then the name and attributes up to '>' (an element whose
      // content follows) or "/>" (empty).
      deepest = std::max(deepest, depth + 1);
      at += 1;
      while (at < text.size() && IsNameChar(text[at])) ++at;
      for (;;) {
        at = SkipWhiteSpace(text, at);
        if (at >= text.size()) return deepest;
        if (text[at] == '/') {  // an empty element
          at = at + 1 < text.size() && text[at + 1] == '>' ? at + 2 : kStop;
          break;
        }
        if (text[at] == '>') {
          depth += 1;
          at += 1;
          break;
        }
        at = SkipAttribute(text, at);
        if (at == kStop) break;
      }
    }
    if (at == kStop) break;  // where TinyXML stops with an error
  }
  return deepest;
}

void CheckXmlText(std::string_view text, const std::string& source_name, int max_depth) {
  const auto fail = [&](const std::string& problem) {
    throw InputError(source_name + ": " + problem);
  };
  const size_t first = SkipWhiteSpace(text, 0);  // and a byte-order mark
  if (first >= text.size()) fail("file is empty (expected XML)");
  for (size_t at = 0; at < text.size();) {
    if (text[at] == '\0') fail("not a text file (NUL byte at offset " + std::to_string(at) + ")");
    const size_t length = Utf8SequenceLength(text, at);
    if (length == 0) {
      fail("not UTF-8 text (bad byte at offset " + std::to_string(at) + "); not an XML file?");
    }
    at += length;
  }
  if (text[first] != '<') {
    char shown[8];
    const unsigned char c = static_cast<unsigned char>(text[first]);
    if (c >= 0x20 && c < 0x7f) {
      std::snprintf(shown, sizeof(shown), "'%c'", c);
    } else {
      std::snprintf(shown, sizeof(shown), "0x%02x", c);
    }
    fail(std::string("not an XML file (it starts with ") + shown + ", not '<')");
  }
  if (XmlElementDepth(text) > max_depth) {
    fail("XML nested deeper than " + std::to_string(max_depth) + " levels");
  }
}

}  // namespace gos
