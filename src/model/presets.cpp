#include "stsp/model/presets.hpp"

#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "stsp/core/data.hpp"
#include "stsp/core/error.hpp"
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
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot read preset table '{}'", path.string()));
  std::vector<Preset> out;
  std::string line;
  int lineno = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    const auto fields = split(line, ',');
    if (!header_seen) {
      header_seen = true;
      if (fields.size() < 4 || fields[0] != "name")
        throw InputError(fmt::format("{}:{}: expected the header 'name,umax,w0,z0,...'",
                                     path.string(), lineno));
      continue;
    }
    if (fields.size() < 4)
      throw InputError(fmt::format("{}:{}: expected at least 4 comma-separated fields, got {}",
                                   path.string(), lineno, fields.size()));
    Preset p;
    p.name = fields[0];
    const auto where = fmt::format("{}:{}", path.string(), lineno);
    p.umax = parse_double(fields[1], where + ": umax");
    p.w0 = parse_double(fields[2], where + ": w0");
    p.z0 = parse_double(fields[3], where + ": z0");
    if (fields.size() > 4) p.ground_mode = fields[4];
    if (fields.size() > 5) {
      // The description may itself contain commas.
      std::string d = fields[5];
      for (std::size_t i = 6; i < fields.size(); ++i) d += "," + fields[i];
      p.description = d;
    }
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
  if (out.empty()) throw InputError(fmt::format("preset table '{}' is empty", path.string()));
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
