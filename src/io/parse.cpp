#include "stsp/io/parse.hpp"

#include <charconv>
#include <cmath>
#include <fmt/format.h>

#include "stsp/core/error.hpp"

namespace stsp {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

double parse_double(const std::string& text, const std::string& what) {
  double v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && *b == ' ') ++b;
  while (e > b && e[-1] == ' ') --e;
  if (b < e && *b == '+') ++b;
  const auto [ptr, ec] = std::from_chars(b, e, v);
  if (b == e || ec != std::errc() || ptr != e || !std::isfinite(v))
    throw InputError(fmt::format("{} = '{}' is not a finite number", what, text));
  return v;
}

std::vector<double> parse_double_list(const std::string& text, const std::string& what) {
  std::vector<double> out;
  const auto parts = split(text, ',');
  for (std::size_t i = 0; i < parts.size(); ++i)
    out.push_back(parse_double(parts[i], fmt::format("{}[{}]", what, i)));
  return out;
}

std::vector<std::pair<std::string, double>> parse_assignments(const std::vector<std::string>& items,
                                                              const std::string& what) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& kv : items) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(fmt::format("{} '{}' must have the form name=value", what, kv));
    const std::string name = kv.substr(0, eq);
    out.emplace_back(name, parse_double(kv.substr(eq + 1), what + " " + name));
  }
  return out;
}

}  // namespace stsp
