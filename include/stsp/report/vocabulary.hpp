#pragma once
// The column vocabulary: every column any command writes, with its unit and
// meaning, in one table (docs/columns.md is generated from it by
// `stsp columns --format md`, and a test keeps the two equal). A name may be
// a template: "{k}" stands for an index 1, 2, ...; "{state}", "{observable}"
// and "{parameter}" for a model's state variable, observable or parameter
// name (x1, u2, phi3, y1, xt1, w0, z0, mu, ...).
#include <string>
#include <string_view>
#include <vector>

namespace stsp::report {

struct ColumnInfo {
  std::string name;     // the column name or template
  std::string unit;     // SI unit, "1" for pure numbers, "" for text
  std::string meaning;  // one sentence
  std::string commands; // the subcommands that write it
};

const std::vector<ColumnInfo>& vocabulary();
// The entry of a name or template; nullptr when the vocabulary lacks it.
const ColumnInfo* find_column(std::string_view name_or_template);

}  // namespace stsp::report
