// Strict number and word parsing for text volume headers.
#include "io/header_text.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "io/file_io.h"
#include "util/error.h"

namespace clvr {

std::string trimmed(const std::string& s) {
  const char* ws = " \t\r\n";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

std::string lowered(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
  return s;
}

std::vector<std::string> splitWords(const std::string& s) {
  std::vector<std::string> words;
  std::string w;
  for (char c : s) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      if (!w.empty()) words.push_back(w), w.clear();
    } else {
      w += c;
    }
  }
  if (!w.empty()) words.push_back(w);
  return words;
}

std::string shownText(const std::string& w) {
  std::string s;
  for (char c : w.substr(0, 40)) s += (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) >= 127) ? '?' : c;
  return w.size() > 40 ? s + "..." : s;
}

static std::string shown(const std::string& w) { return shownText(w); }

int64_t parseIntField(const std::string& word, int64_t lo, int64_t hi, const std::string& what,
                      const std::string& field) {
  errno = 0;
  char* end = nullptr;
  const long long v = word.empty() ? 0 : std::strtoll(word.c_str(), &end, 10);
  if (word.empty() || errno == ERANGE || end != word.c_str() + word.size() || v < lo || v > hi)
    throw InputError(fmt(what, ": field '", field, "' is '", shown(word), "' (expected an integer in [", lo, ", ",
                         hi, "])"));
  return int64_t(v);
}

double parseNumberField(const std::string& word, const std::string& what, const std::string& field) {
  errno = 0;
  char* end = nullptr;
  const double v = word.empty() ? 0 : std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size() || !std::isfinite(v))
    throw InputError(fmt(what, ": field '", field, "' has '", shown(word), "' (expected a finite number)"));
  return v;
}

std::vector<double> parseNumberList(const std::string& value, size_t n, const std::string& what,
                                    const std::string& field) {
  std::string spaced = value;
  for (char& c : spaced)
    if (c == ',' || c == '(' || c == ')') c = ' ';
  const auto words = splitWords(spaced);
  if (words.size() != n)
    throw InputError(fmt(what, ": field '", field, "' has ", words.size(), " values '", shown(trimmed(value)),
                         "' (expected ", n, " numbers)"));
  std::vector<double> out;
  for (const auto& w : words) out.push_back(parseNumberField(w, what, field));
  return out;
}

std::string readFilePrefix(const std::string& path, uint64_t max_bytes) {
  const File f = File::openRead(path);
  std::string s(size_t(std::min<uint64_t>(max_bytes, f.size())), '\0');
  s.resize(size_t(f.readAt(0, s.data(), s.size())));
  return s;
}

std::string siblingPath(const std::string& header, const std::string& name) {
  std::filesystem::path p(name);
  if (p.is_relative()) p = std::filesystem::path(header).parent_path() / p;
  return p.lexically_normal().string();
}

glm::dvec3 parseVec3(const std::string& text, const std::string& flag) {
  std::vector<double> vals;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    size_t used = 0;
    try {
      vals.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(vals.back()))
      throw InputError(fmt(flag, " '", text, "': expected three numbers X,Y,Z"));
  }
  if (vals.size() != 3) throw InputError(fmt(flag, " '", text, "': expected three numbers X,Y,Z"));
  return {vals[0], vals[1], vals[2]};
}

}  // namespace clvr
