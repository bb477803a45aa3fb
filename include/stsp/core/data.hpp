#pragma once
// Where the toolkit's data files (the preset table, the maze map) are found.
#include <filesystem>
#include <string>

namespace stsp {

// $STSP_DATA_DIR when it is set and not empty; else, for an installed
// library, the share/stsp folder of the installation it was loaded from
// (found relative to the library file, so a moved installation still finds
// its data); else, for the library in its build tree, the source tree's data/.
std::filesystem::path data_directory();

// data_directory() / name.
std::filesystem::path data_file(const std::string& name);

}  // namespace stsp
