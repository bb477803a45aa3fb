#pragma once
#include <string>
#include <vector>

namespace stsp {

std::vector<std::string> split(const std::string& s, char sep);
// Parses a finite double; throws InputError "<what> = '<text>' is not a finite number".
double parse_double(const std::string& text, const std::string& what);
// Comma-separated list of finite doubles.
std::vector<double> parse_double_list(const std::string& text, const std::string& what);

}  // namespace stsp
