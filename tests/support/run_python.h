#pragma once
// Runs a Python script with Debian's python3 (which sees python3-can and
// python3-canmatrix) and returns its exit status and standard output, for
// tests that check our files with readers no one here wrote.

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace copilot::testing {

struct PythonResult {
  int status{-1};      // pclose() status; 0 on success
  std::string output;  // stdout (and stderr when merge_stderr)
};

inline PythonResult run_python(const std::string& name, const std::string& script, const std::string& args,
                               bool merge_stderr) {
  const std::string path = ::testing::TempDir() + "/" + name + ".py";
  std::ofstream(path) << script;
  const std::string cmd =
      std::string(COPILOT_PYTHON) + " " + path + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  PythonResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[512];
  while (fgets(buf, sizeof buf, pipe)) r.output += buf;
  r.status = pclose(pipe);
  return r;
}

}  // namespace copilot::testing
