// Helpers for tests that run `floe` as a user would (library floe_test_support, tests/CMakeLists.txt).
#pragma once

#include <string>
#include <vector>

namespace floe::test {

struct Result {
  int status = -1;       // exit status (or 128 + signal)
  std::string output;    // stdout and stderr together
  double seconds = 0;
};

// Runs a shell command line, capturing its output.
Result sh(const std::string& command);
std::string bin(const std::string& exe);      // FLOE_BIN_DIR/exe
std::string source(const std::string& path);  // FLOE_SOURCE_DIR/path
// A fresh empty directory <system temp dir>/floe-test-<tag>-<pid>: unique to this test process,
// so that two builds (or two tests) running at once never share one.
std::string tempDir(const std::string& tag);
std::string readFile(const std::string& path);
void writeFile(const std::string& path, const std::string& text);
// The number under "key", at any depth, in a JSON text (summary.json, --describe, floe lindqvist;
// parsed with nlohmann::json, also when a line of output stands around the object). Throws,
// naming the key, when the key is missing, occurs more than once, or holds no number (null).
double jsonNumber(const std::string& json, const std::string& key);
bool jsonHas(const std::string& json, const std::string& key);
// Reads a 1-D double dataset of an HDF5 file.
std::vector<double> readDataset(const std::string& file, const std::string& path);
// Number of running processes whose command line contains `needle`.
int countProcesses(const std::string& needle);

}  // namespace floe::test
