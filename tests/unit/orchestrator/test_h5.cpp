// The RAII layer over HDF5 (interfaces/floe/h5.hpp, issue 14): every identifier is closed when
// its h5::Id goes out of scope or is moved over, close() reports the status, release() leaves it
// open; arrays and attributes round-trip exactly; a missing dataset is reported, not read.
#include "floe/h5.hpp"

#include "helpers.hpp"

#include <catch2/catch.hpp>
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace h5 = floe::h5;

namespace {

// The number of identifiers of this kind HDF5 holds open in the whole library.
long long openCount(unsigned types) { return static_cast<long long>(H5Fget_obj_count(H5F_OBJ_ALL, types)); }

}  // namespace

TEST_CASE("h5::Id closes every kind of identifier it owns", "[h5]") {
  const std::string dir = floe::test::tempDir("h5_ids");
  const std::string path = dir + "/a.h5";
  const long long files = openCount(H5F_OBJ_FILE), sets = openCount(H5F_OBJ_DATASET);
  hid_t raw_file = -1, raw_set = -1, raw_space = -1, raw_list = -1;
  {
    h5::Id f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    REQUIRE(f.valid());
    raw_file = f;
    const std::vector<double> v = {1.0, -0.0, std::numeric_limits<double>::denorm_min()};
    REQUIRE(h5::writeArray(f, "/x", std::span<const double>(v)));
    h5::Id set(H5Dopen2(f, "/x", H5P_DEFAULT));
    raw_set = set;
    h5::Id space(H5Dget_space(set));
    raw_space = space;
    h5::Id list = h5::untimedDatasetCreation();
    raw_list = list;
    CHECK(openCount(H5F_OBJ_FILE) == files + 1);
    CHECK(openCount(H5F_OBJ_DATASET) == sets + 1);
    CHECK(H5Iis_valid(raw_space) > 0);
    CHECK(H5Iis_valid(raw_list) > 0);
  }
  CHECK(H5Iis_valid(raw_file) <= 0);
  CHECK(H5Iis_valid(raw_set) <= 0);
  CHECK(H5Iis_valid(raw_space) <= 0);
  CHECK(H5Iis_valid(raw_list) <= 0);
  CHECK(openCount(H5F_OBJ_FILE) == files);
  CHECK(openCount(H5F_OBJ_DATASET) == sets);

  SECTION("moved, closed on assignment, released") {
    h5::Id a(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    REQUIRE(a.valid());
    const hid_t first = a;
    h5::Id b = std::move(a);
    CHECK(!a.valid());  // NOLINT(bugprone-use-after-move): a moved-from Id is empty
    CHECK(static_cast<hid_t>(b) == first);
    b = h5::Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    CHECK(H5Iis_valid(first) <= 0);  // the one it held is closed
    CHECK(b.close() >= 0);
    CHECK(!b.valid());
    CHECK(b.close() == 0);  // nothing left to close
    h5::Id c(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    const hid_t kept = c.release();
    CHECK(!c.valid());
    CHECK(H5Iis_valid(kept) > 0);  // released: still open
    CHECK(H5Fclose(kept) >= 0);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("h5 arrays and attributes round-trip exactly; a missing one is reported", "[h5]") {
  const std::string dir = floe::test::tempDir("h5_data");
  const std::string path = dir + "/b.h5";
  const std::vector<double> d = {0.1, 1e308, -3.5, 2.0 / 3.0, 7, 8};
  const std::vector<std::int64_t> n = {-1, 0, std::numeric_limits<std::int64_t>::max()};
  {
    const h5::Id f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    REQUIRE(h5::writeArray(f, "/g/rows", std::span<const double>(d), 3, -1, h5::intermediateGroups()));
    REQUIRE(h5::writeArray(f, "/g/ints", std::span<const std::int64_t>(n)));
    REQUIRE(h5::writeArray(f, "/empty", std::span<const double>()));
    CHECK(h5::createParentGroups(f, "/p/q/r").empty());  // makes /p and /p/q, not r
    CHECK(h5::exists(f, "/p/q"));
    CHECK(!h5::exists(f, "/p/q/r"));
    CHECK(!h5::writeArray(f, "/g/ints", std::span<const std::int64_t>(n)));  // exists already
    h5::writeAttribute(f, "label", std::string("first"));
    h5::writeAttribute(f, "label", std::string("second, longer"));  // replaced
    h5::writeAttribute(f, "dt", 3.5e-5);
  }
  const h5::Id f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  REQUIRE(f.valid());
  std::vector<double> rows;
  REQUIRE(h5::readArray(f, "/g/rows", rows) == h5::Read::Ok);
  CHECK(rows == d);
  const h5::Id set(H5Dopen2(f, "/g/rows", H5P_DEFAULT));
  CHECK(h5::extent(set) == std::vector<unsigned long long>{2, 3});
  std::vector<std::int64_t> ints;
  REQUIRE(h5::readArray(f, "/g/ints", ints) == h5::Read::Ok);
  CHECK(ints == n);
  CHECK(h5::holdsIntegers(f, "/g/ints"));
  CHECK(!h5::holdsIntegers(f, "/g/rows"));
  std::vector<double> as_doubles;  // converted on reading
  REQUIRE(h5::readArray(f, "/g/ints", as_doubles) == h5::Read::Ok);
  CHECK(as_doubles[0] == -1.0);
  std::vector<double> empty = {1};
  REQUIRE(h5::readArray(f, "/empty", empty) == h5::Read::Ok);
  CHECK(empty.empty());
  CHECK(h5::valueCount(f, "/g/rows") == 6);
  CHECK(h5::children(f, "/g") == std::vector<std::string>{"ints", "rows"});
  CHECK(h5::textAttribute(f, "label") == "second, longer");
  CHECK(h5::numberAttribute(f, "dt") == 3.5e-5);
  CHECK(h5::textAttribute(f, "none").empty());
  CHECK(h5::numberAttribute(f, "none") == 0);
  CHECK(h5::exists(f, "/g/rows"));
  std::vector<double> none = {1, 2};
  {
    const long long before = openCount(H5F_OBJ_ALL);
    H5E_auto2_t func = nullptr;
    void* data = nullptr;
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    CHECK(h5::readArray(f, "/g/none", none) == h5::Read::Missing);
    CHECK(h5::valueCount(f, "/g/none") == -1);
    CHECK(!h5::exists(f, "/missing/rows"));  // a missing parent is "no", not an error
    CHECK(h5::children(f, "/missing").empty());
    H5Eset_auto2(H5E_DEFAULT, func, data);
    CHECK(openCount(H5F_OBJ_ALL) == before);  // nothing left open by the failed reads
  }
  CHECK(none.empty());
  std::filesystem::remove_all(dir);
}
