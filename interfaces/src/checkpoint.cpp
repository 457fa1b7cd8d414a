#include "floe/checkpoint.hpp"
#include "floe/write_error.hpp"

#include "floe/hdf5_quiet.hpp"

#include <hdf5.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace floe {

namespace {

// Why a write failed, from errno (floe/write_error.hpp).
std::string ioReason() { return writeErrorReason(errno); }

void writeArray(hid_t file, const std::string& path, const std::string& name, const void* data, std::size_t n,
                hid_t type) {
  errno = 0;
  hsize_t dims[1] = {n};
  hid_t space = H5Screate_simple(1, dims, nullptr);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(dcpl, 0);
  hid_t set = H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  herr_t st = set < 0 ? -1 : (n ? H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0);
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (st < 0) throw std::runtime_error("checkpoint " + path + ": cannot write '" + name + "'" + ioReason());
}

}  // namespace

CheckpointWriter::CheckpointWriter(const std::string& path, const std::string& kind) : path_(path), tmp_(path + ".tmp") {
  std::error_code ec;
  auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  {
    QuietHdf5 quiet;
    errno = 0;
    file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  }
  if (file_ < 0) throw std::runtime_error("cannot create checkpoint " + tmp_ + ioReason());
  putText("kind", kind);
}

CheckpointWriter::~CheckpointWriter() {
  if (file_ >= 0) {
    H5Fclose(static_cast<hid_t>(file_));
    std::remove(tmp_.c_str());
  }
}

void CheckpointWriter::put(const std::string& name, std::span<const double> v) {
  writeArray(static_cast<hid_t>(file_), path_, name, v.data(), v.size(), H5T_NATIVE_DOUBLE);
}
void CheckpointWriter::put(const std::string& name, std::span<const std::int64_t> v) {
  writeArray(static_cast<hid_t>(file_), path_, name, v.data(), v.size(), H5T_NATIVE_INT64);
}
void CheckpointWriter::put(const std::string& name, std::span<const std::uint8_t> v) {
  writeArray(static_cast<hid_t>(file_), path_, name, v.data(), v.size(), H5T_NATIVE_UINT8);
}
void CheckpointWriter::putText(const std::string& name, const std::string& text) {
  writeArray(static_cast<hid_t>(file_), path_, name, text.data(), text.size(), H5T_NATIVE_CHAR);
}

void CheckpointWriter::commit() {
  if (file_ < 0) return;
  errno = 0;
  herr_t st = H5Fclose(static_cast<hid_t>(file_));
  file_ = -1;
  if (st < 0) {
    std::string why = ioReason();
    std::remove(tmp_.c_str());
    throw std::runtime_error("cannot close checkpoint " + tmp_ + why);
  }
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error("cannot rename checkpoint " + tmp_ + ": " + ec.message());
}

CheckpointReader::CheckpointReader(const std::string& path, const std::string& kind) : path_(path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("checkpoint " + path + " does not exist");
  {
    QuietHdf5 quiet;
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  if (file_ < 0) throw std::runtime_error("checkpoint " + path + " is not a readable HDF5 file");
  std::string k = has("kind") ? text("kind") : "";
  if (k != kind) {
    H5Fclose(static_cast<hid_t>(file_));
    file_ = -1;
    throw std::runtime_error("checkpoint " + path + " was written by '" + k + "', not '" + kind + "'");
  }
}

CheckpointReader::~CheckpointReader() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
}

bool CheckpointReader::has(const std::string& name) const {
  return H5Lexists(static_cast<hid_t>(file_), name.c_str(), H5P_DEFAULT) > 0;
}

std::size_t CheckpointReader::size(const std::string& name) const {
  if (!has(name)) throw std::runtime_error("checkpoint " + path_ + " has no entry '" + name + "'");
  hid_t set = H5Dopen2(static_cast<hid_t>(file_), name.c_str(), H5P_DEFAULT);
  hid_t space = H5Dget_space(set);
  hssize_t n = H5Sget_simple_extent_npoints(space);
  H5Sclose(space);
  H5Dclose(set);
  return static_cast<std::size_t>(n);
}

bool CheckpointReader::holdsIntegers(const std::string& name) const {
  if (!has(name)) throw std::runtime_error("checkpoint " + path_ + " has no entry '" + name + "'");
  hid_t set = H5Dopen2(static_cast<hid_t>(file_), name.c_str(), H5P_DEFAULT);
  hid_t type = H5Dget_type(set);
  const bool integers = H5Tget_class(type) == H5T_INTEGER;
  H5Tclose(type);
  H5Dclose(set);
  return integers;
}

void CheckpointReader::read(const std::string& name, void* out, std::size_t n, long long type) const {
  std::size_t stored = size(name);
  if (stored != n)
    throw std::runtime_error("checkpoint " + path_ + ": '" + name + "' has " + std::to_string(stored) +
                             " values, this run has " + std::to_string(n) + " (another scene or resolution?)");
  hid_t set = H5Dopen2(static_cast<hid_t>(file_), name.c_str(), H5P_DEFAULT);
  herr_t st = n ? H5Dread(set, static_cast<hid_t>(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, out) : 0;
  H5Dclose(set);
  if (st < 0) throw std::runtime_error("checkpoint " + path_ + ": cannot read '" + name + "'");
}

void CheckpointReader::get(const std::string& name, std::span<double> out) const {
  read(name, out.data(), out.size(), H5T_NATIVE_DOUBLE);
}
void CheckpointReader::get(const std::string& name, std::span<std::int64_t> out) const {
  read(name, out.data(), out.size(), H5T_NATIVE_INT64);
}
void CheckpointReader::get(const std::string& name, std::span<std::uint8_t> out) const {
  read(name, out.data(), out.size(), H5T_NATIVE_UINT8);
}
std::vector<double> CheckpointReader::doubles(const std::string& name) const {
  std::vector<double> v(size(name));
  get(name, v);
  return v;
}
std::vector<std::int64_t> CheckpointReader::ints(const std::string& name) const {
  std::vector<std::int64_t> v(size(name));
  get(name, v);
  return v;
}
double CheckpointReader::scalar(const std::string& name) const {
  double v = 0;
  get(name, std::span<double>(&v, 1));
  return v;
}
std::int64_t CheckpointReader::integer(const std::string& name) const {
  std::int64_t v = 0;
  get(name, std::span<std::int64_t>(&v, 1));
  return v;
}
std::string CheckpointReader::text(const std::string& name) const {
  std::string s(size(name), '\0');
  read(name, s.data(), s.size(), H5T_NATIVE_CHAR);
  return s;
}

// ---------------------------------------------------------------- older checkpoints
CheckpointLegacy::CheckpointLegacy(const CheckpointReader& r, std::string array, std::vector<std::string> names)
    : r_(r), array_(std::move(array)), names_(std::move(names)) {}

std::ptrdiff_t CheckpointLegacy::legacyIndex(const std::string& name) const {
  if (r_.has(name)) return -1;
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end() || !r_.has(array_))
    throw std::runtime_error("checkpoint " + r_.path() + " has no entry '" + name + "'" +
                             (it == names_.end() ? std::string() : " (nor the array '" + array_ + "' of an older floe)"));
  if (r_.size(array_) != names_.size())
    throw std::runtime_error("checkpoint " + r_.path() + ": the array '" + array_ + "' of an older floe has " +
                             std::to_string(r_.size(array_)) + " values, not " + std::to_string(names_.size()) +
                             ": it cannot be read");
  return it - names_.begin();
}

bool CheckpointLegacy::has(const std::string& name) const {
  if (r_.has(name)) return true;
  return r_.has(array_) && std::find(names_.begin(), names_.end(), name) != names_.end();
}

// The old arrays' integers were int64 arrays or doubles cast to int64: read each in its own type
// and convert as the older floe did, so the restored values are the ones it would have restored.
double CheckpointLegacy::scalar(const std::string& name) const {
  const std::ptrdiff_t i = legacyIndex(name);
  if (i < 0) return r_.scalar(name);
  if (r_.holdsIntegers(array_)) return static_cast<double>(r_.ints(array_)[i]);
  return r_.doubles(array_)[i];
}

std::int64_t CheckpointLegacy::integer(const std::string& name) const {
  const std::ptrdiff_t i = legacyIndex(name);
  if (i < 0) return r_.integer(name);
  if (r_.holdsIntegers(array_)) return r_.ints(array_)[i];
  return static_cast<std::int64_t>(r_.doubles(array_)[i]);
}

}  // namespace floe
