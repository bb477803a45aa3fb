#pragma once
// Runs the `stsp` binary (STSP_CLI_PATH) as a user would: stdout, stderr and
// exit status, for the end-to-end tests of every subcommand.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace stsp_test {

struct CliRun {
  int status = -1;
  std::string out, err;
};

inline CliRun run_cli(const std::string& args) {
  namespace fs = std::filesystem;
  const fs::path err_file = fs::temp_directory_path() / ("stsp_cli_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string(STSP_CLI_PATH) + " " + args + " 2>" + err_file.string();
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(err_file);
  std::stringstream ss;
  ss << e.rdbuf();
  r.err = ss.str();
  fs::remove(err_file);
  return r;
}

}  // namespace stsp_test
