// Strict parsing of the text headers of NRRD and MetaImage files: numbers
// that must be whole and in range, lists of them, and reading a header's
// bytes without reading the data after it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace clvr {

/// `s` without leading and trailing spaces, tabs, CR and LF.
std::string trimmed(const std::string& s);
/// `s` in lower case (ASCII).
std::string lowered(std::string s);
/// The whitespace-separated words of `s`.
std::vector<std::string> splitWords(const std::string& s);

/// `text` cut to 40 characters with control and non-ASCII bytes shown as
/// '?', so a header's garbage cannot break a one-line message.
std::string shownText(const std::string& text);

/// `word` as an integer in [lo, hi]; throws InputError "`what`: field '`field`'
/// is '`word`' (expected an integer in [lo, hi])".
int64_t parseIntField(const std::string& word, int64_t lo, int64_t hi, const std::string& what,
                      const std::string& field);
/// `word` as a finite number; throws InputError naming `what` and `field`.
double parseNumberField(const std::string& word, const std::string& what, const std::string& field);
/// Exactly `n` finite numbers from `value` (separators: spaces, commas,
/// parentheses); throws InputError naming `what` and `field` otherwise.
std::vector<double> parseNumberList(const std::string& value, size_t n, const std::string& what,
                                    const std::string& field);

/// Parses "X,Y,Z" (a command-line flag's value) into three finite numbers;
/// throws InputError "`flag` 'text': expected three numbers X,Y,Z".
glm::dvec3 parseVec3(const std::string& text, const std::string& flag);

/// Up to `max_bytes` bytes from the start of `path`; throws InputError if it cannot be read.
std::string readFilePrefix(const std::string& path, uint64_t max_bytes);

/// `name` resolved against the folder of `header` unless absolute.
std::string siblingPath(const std::string& header, const std::string& name);

}  // namespace clvr
