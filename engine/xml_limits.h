// Checks on XML text before TinyXML 2.6 (the parser under urdfdom) sees it. TinyXML recurses
// once per nested element with no limit, so a deeply nested file overflows the stack; and it
// says "Error document empty." for anything that does not start with '<'. These checks run
// first and fail with one line naming the file.
#pragma once

#include <string>
#include <string_view>

namespace gos {

// Deepest element nesting accepted. A URDF nests 5 levels (robot > link > visual > geometry >
// mesh); vendor extensions (<gazebo> plugins) add a few more.
inline constexpr int kMaxXmlDepth = 100;

// Throws InputError("<source_name>: <problem>") when `text` is empty, is not text (holds a NUL
// byte or is not UTF-8), does not start with '<' after white space and a byte-order mark
// ("not XML"), or nests elements deeper than `max_depth`.
void CheckXmlText(std::string_view text, const std::string& source_name,
                  int max_depth = kMaxXmlDepth);

// The deepest element nesting of `text` as TinyXML 2.6 reads it: its grammar (start, end and
// empty tags, attributes with quoted or bare values, comments, CDATA, declarations, unknown
// "<!...>" nodes), iteratively. Where TinyXML would stop with an error the count stops too, so
// the result is never below the recursion depth TinyXML reaches. Expects UTF-8 text without
// NUL bytes (CheckXmlText refuses the rest: TinyXML skips a UTF-8 sequence by its lead byte).
int XmlElementDepth(std::string_view text);

}  // namespace gos
