// Helpers of the checkpoint tests (FEM and hull): bitwise comparison of the field output
// (every dataset of DIR/<name>_fields.h5 and the XDMF text) and of recorded values.
#pragma once

#include "floe/h5.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace cptest {

// Every dataset of an HDF5 file, path -> raw bytes in the file's stored type.
inline std::map<std::string, std::vector<unsigned char>> datasets(const std::string& file) {
  std::map<std::string, std::vector<unsigned char>> out;
  const floe::h5::Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) return out;
  struct Ctx { hid_t f; std::map<std::string, std::vector<unsigned char>>* out; } ctx{f, &out};
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE,
           [](hid_t loc, const char* name, const H5O_info_t* info, void* data) -> herr_t {
             if (info->type != H5O_TYPE_DATASET) return 0;
             auto* c = static_cast<Ctx*>(data);
             const floe::h5::Id d(H5Dopen2(loc, name, H5P_DEFAULT));
             const floe::h5::Id t(H5Dget_type(d));
             const floe::h5::Id s(H5Dget_space(d));
             const std::size_t n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)) * H5Tget_size(t);
             std::vector<unsigned char> bytes(n);
             if (n) H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
             (*c->out)[name] = std::move(bytes);
             return 0;
           },
           &ctx
#if H5_VERSION_GE(1, 12, 0)
           , H5O_INFO_BASIC
#endif
  );
  return out;
}

inline std::string text(const std::string& file) {
  std::ifstream f(file);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline bool bitwiseEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

inline std::string freshDir(const std::string& tag) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / ("floe-cp-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

}  // namespace cptest
