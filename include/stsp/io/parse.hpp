#pragma once
#include <string>
#include <utility>
#include <vector>

namespace stsp {

std::vector<std::string> split(const std::string& s, char sep);
// Parses a finite double; throws InputError "<what> = '<text>' is not a finite number".
double parse_double(const std::string& text, const std::string& what);
// Comma-separated list of finite doubles.
std::vector<double> parse_double_list(const std::string& text, const std::string& what);
// "name=value" items into (name, value) pairs in the order given (names are
// not checked); throws InputError naming the item and `what` (e.g. "--set").
std::vector<std::pair<std::string, double>> parse_assignments(const std::vector<std::string>& items,
                                                              const std::string& what);

}  // namespace stsp
