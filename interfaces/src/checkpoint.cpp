#include "floe/checkpoint.hpp"
#include "floe/write_error.hpp"

#include "floe/h5.hpp"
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

// One named array, without timestamps (equal checkpoints for equal states).
template <class T>
void writeArray(hid_t file, const std::string& path, const std::string& name, std::span<const T> values) {
  errno = 0;
  if (!h5::writeArray(file, name, values, 1, h5::untimedDatasetCreation()))
    throw std::runtime_error("checkpoint " + path + ": cannot write '" + name + "'" + ioReason());
}

}  // namespace

CheckpointWriter::CheckpointWriter(const std::string& path, const std::string& kind) : path_(path), tmp_(path + ".tmp") {
  std::error_code ec;
  auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  {
    QuietHdf5 quiet;
    errno = 0;
    file_ = h5::Id(H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  }
  if (!file_.valid()) throw std::runtime_error("cannot create checkpoint " + tmp_ + ioReason());
  putText("kind", kind);
}

CheckpointWriter::~CheckpointWriter() {
  if (file_.valid()) {
    file_.close();
    std::remove(tmp_.c_str());
  }
}

void CheckpointWriter::put(const std::string& name, std::span<const double> v) { writeArray(file_, path_, name, v); }
void CheckpointWriter::put(const std::string& name, std::span<const std::int64_t> v) {
  writeArray(file_, path_, name, v);
}
void CheckpointWriter::put(const std::string& name, std::span<const std::uint8_t> v) {
  writeArray(file_, path_, name, v);
}
void CheckpointWriter::putText(const std::string& name, const std::string& text) {
  writeArray(file_, path_, name, std::span<const char>(text));
}

void CheckpointWriter::commit() {
  if (!file_.valid()) return;
  errno = 0;
  if (file_.close() < 0) {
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
    file_ = h5::Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  }
  if (!file_.valid()) throw std::runtime_error("checkpoint " + path + " is not a readable HDF5 file");
  std::string k = has("kind") ? text("kind") : "";
  if (k != kind) {
    file_.close();
    throw std::runtime_error("checkpoint " + path + " was written by '" + k + "', not '" + kind + "'");
  }
}

CheckpointReader::~CheckpointReader() = default;

bool CheckpointReader::has(const std::string& name) const { return h5::exists(file_, name); }

std::size_t CheckpointReader::size(const std::string& name) const {
  const long long n = has(name) ? h5::valueCount(file_, name) : -1;
  if (n < 0) throw std::runtime_error("checkpoint " + path_ + " has no entry '" + name + "'");
  return static_cast<std::size_t>(n);
}

bool CheckpointReader::holdsIntegers(const std::string& name) const {
  if (!has(name)) throw std::runtime_error("checkpoint " + path_ + " has no entry '" + name + "'");
  return h5::holdsIntegers(file_, name);
}

template <class T>
void CheckpointReader::read(const std::string& name, T* out, std::size_t n) const {
  std::size_t stored = size(name);
  if (stored != n)
    throw std::runtime_error("checkpoint " + path_ + ": '" + name + "' has " + std::to_string(stored) +
                             " values, this run has " + std::to_string(n) + " (another scene or resolution?)");
  if (!h5::readInto(file_, name, out, n)) throw std::runtime_error("checkpoint " + path_ + ": cannot read '" + name + "'");
}

void CheckpointReader::get(const std::string& name, std::span<double> out) const {
  read(name, out.data(), out.size());
}
void CheckpointReader::get(const std::string& name, std::span<std::int64_t> out) const {
  read(name, out.data(), out.size());
}
void CheckpointReader::get(const std::string& name, std::span<std::uint8_t> out) const {
  read(name, out.data(), out.size());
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
  read(name, s.data(), s.size());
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
