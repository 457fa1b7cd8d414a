#include "results.hpp"
#include "floe/write_error.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace floe::orch {

ResultsFile::~ResultsFile() {
  try {
    close();
  } catch (...) {
  }
}

void ResultsFile::failed(const std::string& what) {
  broken_ = true;
  throw std::runtime_error("cannot write " + part_ + ": " + what + floe::writeErrorReason(errno) + "; " + path_ +
                           " holds the rows up to an earlier flush");
}

void ResultsFile::create(const std::string& path, const std::string& scene, double dt) {
  rows_ = 0;
  history_.clear();
  flushes_.clear();
  path_ = path;
  part_ = path + ".part";
  broken_ = copy_warned_ = false;
  errno = 0;
  file_ = h5::Id(H5Fcreate(part_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!file_.valid()) failed("cannot create it");
  h5::writeAttribute(file_, "scene", scene);
  h5::writeAttribute(file_, "dt", dt);
}

h5::Id ResultsFile::create1d(const std::string& path) {
  hsize_t dims[1] = {0}, maxdims[1] = {H5S_UNLIMITED}, chunk[1] = {1024};
  const h5::Id space(H5Screate_simple(1, dims, maxdims));
  // Parent groups without timestamps (intermediate groups would carry the creation time).
  if (const std::string g = h5::createParentGroups(file_, path, h5::untimedGroupCreation()); !g.empty())
    throw std::runtime_error("results.h5: cannot create group " + g);
  const h5::Id dcpl = h5::untimedDatasetCreation();
  H5Pset_chunk(dcpl, 1, chunk);
  h5::Id set(H5Dcreate2(file_, path.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT));
  if (!set.valid()) throw std::runtime_error("results.h5: cannot create dataset " + path);
  return set;
}

void ResultsFile::columns(const std::vector<std::string>& names) {
  sets_.push_back(create1d("/time"));
  sets_.push_back(create1d("/step"));
  for (const auto& n : names) {
    std::string path = "/" + n;
    // HDF5 path components: a "sum:x" scalar keeps its name (':' is allowed).
    sets_.push_back(create1d(path));
  }
}

void ResultsFile::extend(h5::Hid set, const double* v) {
  hsize_t dims[1] = {rows_ + 1};
  errno = 0;
  if (H5Dset_extent(set, dims) < 0) failed("HDF5 cannot extend a dataset to " + std::to_string(rows_ + 1) + " rows");
  const h5::Id fs(H5Dget_space(set));
  hsize_t start[1] = {rows_}, count[1] = {1};
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const h5::Id ms(H5Screate_simple(1, count, nullptr));
  if (H5Dwrite(set, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, v) < 0) failed("HDF5 cannot write row " + std::to_string(rows_));
}

void ResultsFile::append(std::uint64_t step, double time, const std::vector<double>& values) {
  if (!file_.valid()) return;
  double s = static_cast<double>(step);
  extend(sets_[0], &time);
  extend(sets_[1], &s);
  for (std::size_t i = 0; i < values.size() && i + 2 < sets_.size(); ++i) extend(sets_[i + 2], &values[i]);
  ++rows_;
  if (keep_history_) {
    history_.push_back(time);
    history_.push_back(s);
    history_.insert(history_.end(), values.begin(), values.end());
  }
  if (rows_ % kFlushRows == 0) flush();
  else if (!replaying_ && publishDue(wallSeconds())) flushFile(false);  // for readers: not recorded
}

double ResultsFile::wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void ResultsFile::flush() { flushFile(true); }

void ResultsFile::flushFile(bool record) {
  if (!file_.valid()) return;
  errno = 0;
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) failed("HDF5 cannot flush it");
  if (record && keep_history_) flushes_.push_back(static_cast<double>(rows_));
  if (!replaying_) publish(false);
}

void ResultsFile::publish(bool force) {
  namespace fs = std::filesystem;
  const double now = wallSeconds();
  if (!force && !publishDue(now)) return;
  fs::path tmp = path_ + ".tmp";
  std::error_code ec;
  fs::copy_file(part_, tmp, fs::copy_options::overwrite_existing, ec);
  if (!ec) fs::rename(tmp, path_, ec);
  if (ec) {
    // (No space for the copy: the run goes on; the .part has every row, results.h5 the last copy.)
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    if (!copy_warned_)
      std::fprintf(stderr, "floe: warning: cannot copy %s to %s (%s): results.h5 stays the last copy\n",
                   part_.c_str(), path_.c_str(), why.c_str());
    copy_warned_ = true;
  }
  const double end = wallSeconds();
  publish_cost_ = end - now;
  last_publish_ = end;
}

void ResultsFile::replay(std::span<const double> history, std::span<const double> flushes) {
  std::size_t width = sets_.size();
  if (width < 2 || history.size() % width != 0)
    throw std::runtime_error("results.h5: the checkpointed rows have " + std::to_string(history.size()) +
                             " values, not a multiple of the " + std::to_string(width) + " columns of this run");
  std::size_t next_flush = 0;
  replaying_ = true;  // one copy to results.h5 at the end, not one per replayed flush
  std::vector<double> values(width - 2);
  for (std::size_t r = 0; r * width < history.size(); ++r) {
    const double* row = history.data() + r * width;
    values.assign(row + 2, row + width);
    append(static_cast<std::uint64_t>(row[1]), row[0], values);  // flushes every kFlushRows itself
    // The recorded flushes after this row; append() already made the one every kFlushRows.
    bool automatic = rows_ % kFlushRows == 0;
    while (next_flush < flushes.size() && flushes[next_flush] <= static_cast<double>(rows_)) {
      if (flushes[next_flush] == static_cast<double>(rows_)) {
        if (automatic) automatic = false;
        else flush();
      }
      ++next_flush;
    }
  }
  replaying_ = false;
  if (!flushes.empty()) publish(true);
}

void ResultsFile::close() {
  if (!file_.valid()) return;
  std::error_code ec;
  if (broken_) {
    // After a failed write HDF5 cannot close the file (it would flush again, and 1.10 crashes
    // at exit on a file whose close failed: floe calls H5dont_atexit): it is left open, unused.
    file_.release();
    for (h5::Id& s : sets_) s.release();
    sets_.clear();
    std::filesystem::remove(part_, ec);
    return;
  }
  sets_.clear();
  errno = 0;
  if (file_.close() < 0) {
    // Never rename a file whose writes failed into the name of a complete one.
    std::filesystem::remove(part_, ec);
    failed("HDF5 cannot close it");
  }
  std::filesystem::rename(part_, path_, ec);
  if (ec) throw std::runtime_error("cannot rename " + part_ + " to " + path_ + ": " + ec.message());
}

}  // namespace floe::orch
