// results.h5 (orchestrator/src/results.hpp): its bytes depend on the rows appended, not on
// when the file was flushed, so that floe may flush it for readers on the wall clock and a
// restarted run still ends bitwise; the first row is readable in results.h5 at once.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "results.hpp"

using namespace floe::test;
using floe::orch::ResultsFile;

namespace {

// 5000 rows of `columns` scalars; flush_rows: the rows after which flush() is called.
std::string write(const std::string& path, int columns, const std::vector<std::uint64_t>& flush_rows) {
  ResultsFile f;
  f.create(path, "test", 1e-3);
  std::vector<std::string> names;
  for (int i = 0; i < columns; ++i) names.push_back("pd/scalar_" + std::to_string(i));
  f.columns(names);
  std::vector<double> values(columns);
  std::size_t next = 0;
  for (std::uint64_t r = 0; r < 5000; ++r) {
    for (int i = 0; i < columns; ++i) values[i] = 0.5 * static_cast<double>(r) + i;
    f.append(r, 1e-3 * static_cast<double>(r), values);
    while (next < flush_rows.size() && flush_rows[next] == r + 1) {
      f.flush();
      ++next;
    }
  }
  f.close();
  return readFile(path);
}

}  // namespace

TEST_CASE("results.h5: the same rows give the same bytes whatever the flushes", "[results]") {
  const std::string dir = tempDir("results");
  for (int columns : {1, 40, 300}) {
    INFO(columns << " columns");
    const std::string plain = write(dir + "/plain.h5", columns, {});
    REQUIRE(plain.size() > 5000u * 8 * static_cast<std::size_t>(columns));
    // Flushes in the middle of chunks, after the first rows, and many in a row.
    CHECK(write(dir + "/field_outputs.h5", columns, {1, 2, 3, 700, 1500, 2047, 4999}) == plain);
    std::vector<std::uint64_t> every_7;
    for (std::uint64_t r = 7; r < 5000; r += 7) every_7.push_back(r);
    CHECK(write(dir + "/every_7.h5", columns, every_7) == plain);
  }
}

TEST_CASE("results.h5: the first row is in results.h5 while the run goes, and the .part becomes it", "[results]") {
  const std::string dir = tempDir("results_live");
  ResultsFile f;
  f.create(dir + "/results.h5", "test", 1e-3);
  f.columns({"left/x"});
  f.append(0, 0.0, {1.5});
  CHECK(readDataset(dir + "/results.h5", "/left/x") == std::vector<double>{1.5});
  for (std::uint64_t r = 1; r < 10; ++r) f.append(r, 1e-3 * static_cast<double>(r), {1.5});
  f.close();
  CHECK(readDataset(dir + "/results.h5", "/left/x").size() == 10);
  CHECK_FALSE(std::filesystem::exists(dir + "/results.h5.part"));
}
