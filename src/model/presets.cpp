#include "stsp/model/presets.hpp"

#include <fmt/format.h>

#include "stsp/core/data.hpp"
#include "stsp/core/error.hpp"
#include "stsp/io/csv.hpp"
#include "stsp/io/parse.hpp"

namespace stsp {

StspParameters Preset::apply(StspParameters base) const {
  base.umax = umax;
  base.w0 = w0;
  base.z0 = z0;
  base.validate();
  return base;
}

std::filesystem::path default_presets_path() { return data_file("presets.csv"); }

std::vector<Preset> load_presets(const std::filesystem::path& path) {
  return parse_presets(read_text_file(path, "preset table"), path.string());
}

std::vector<Preset> parse_presets(const std::string& text, const std::string& source) {
  const CsvTable table = CsvTable::parse(text, source);
  for (const char* required : {"name", "umax", "w0", "z0"}) (void)table.column(required);
  const bool has_mode = table.has_column("ground_mode");
  const bool has_description = table.has_column("description");
  std::vector<Preset> out;
  for (const CsvRow& row : table.rows()) {
    Preset p;
    p.name = row.text("name");
    p.umax = row.number("umax");
    p.w0 = row.number("w0");
    p.z0 = row.number("z0");
    if (has_mode) p.ground_mode = row.text("ground_mode");
    if (has_description) p.description = row.text("description");
    const auto where = fmt::format("{}:{}", source, row.line());
    if (p.name.empty()) throw InputError(fmt::format("{}: the preset has no name", where));
    try {
      (void)p.apply();
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: preset {}: {}", where, p.name, e.what()));
    }
    for (const auto& q : out)
      if (q.name == p.name)
        throw InputError(fmt::format("{}: preset {} is defined twice", where, p.name));
    out.push_back(std::move(p));
  }
  if (out.empty()) throw InputError(fmt::format("preset table '{}' is empty", source));
  return out;
}

std::vector<Preset> select_presets(const std::vector<Preset>& all, const std::string& selection) {
  if (selection == "all") return all;
  std::vector<Preset> out;
  for (const auto& name : split(selection, ',')) {
    bool found = false;
    for (const auto& p : all)
      if (p.name == name) {
        out.push_back(p);
        found = true;
      }
    if (!found) {
      std::vector<std::string> names;
      for (const auto& p : all) names.push_back(p.name);
      throw InputError(fmt::format("unknown preset '{}' (known: {}, all)", name,
                                   fmt::join(names, ", ")));
    }
  }
  return out;
}

}  // namespace stsp
