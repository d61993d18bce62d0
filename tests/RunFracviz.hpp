#pragma once
// Running the fracviz binary from a test as a user would: shell-quoted arguments, a working
// directory, and its exit code, standard output and standard error.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fracviz_test {

namespace fs = std::filesystem;

inline std::string quoted(const std::string& s) {
  std::string q(1, '\'');
  for (char ch : s) {
    if (ch == '\'')
      q.append("'\\''");
    else
      q.push_back(ch);
  }
  q.push_back('\'');
  return q;
}

inline std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The comma-separated cells of one CSV row (fracviz's CSV files quote nothing).
inline std::vector<std::string> csvFields(const std::string& row) {
  std::vector<std::string> fields;
  std::istringstream cells(row);
  for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
  return fields;
}

struct Outcome {
  int exitCode = -1;
  std::string out, err;
};

// Runs fracviz with `args` (each one shell-quoted) in the directory `cwd`.
inline Outcome fracviz(const std::vector<std::string>& args, const fs::path& cwd) {
  const fs::path out = cwd / "stdout.txt", err = cwd / "stderr.txt";
  std::ostringstream command;
  command << "cd " << quoted(cwd.string()) << " && " << quoted(FRACVIZ_EXE);
  for (const std::string& a : args) command << ' ' << quoted(a);
  command << " >" << quoted(out.string()) << " 2>" << quoted(err.string()) << " </dev/null";
  const int status = std::system(command.str().c_str());
  Outcome o;
  o.exitCode = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = slurp(out);
  o.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return o;
}

}  // namespace fracviz_test
