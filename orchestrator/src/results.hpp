// DIR/results.h5: time histories of every per-step scalar, appended as the run goes. Layout:
// /time, /step, /<instance>/<scalar> (1-D, extendible, chunks of 1024 rows).
// Readable while the run goes: the file is written as DIR/results.h5.part (held open, locked by
// HDF5); after a flush the flushed file is copied to results.h5.tmp and renamed to results.h5,
// so results.h5 is always a complete, closed HDF5 file of the rows up to a flush that any
// reader opens (no lock, no SWMR flag, no environment variable), and a run that dies leaves
// it so. At the end the closed .part becomes results.h5.
// Flushes: every kFlushRows rows and at every field output (recorded for checkpoints), and for
// readers once the last copy is older than max(1 s, 20 x the time a copy takes): the first row
// is in results.h5 at once, and copies take at most 1/20 of the wall time.
// The file's bytes depend only on the sequence of appends (no timestamps), not on when it was
// flushed (HDF5 1.10 writes every chunk and header at the address it was first given:
// tests/unit/orchestrator/test_results.cpp): a restarted run that replays the rows of its
// checkpoint writes a file bitwise identical to that of an uninterrupted run.
#pragma once

#include "floe/h5.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace floe::orch {

class ResultsFile {
 public:
  ResultsFile() = default;
  ~ResultsFile();
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;

  void create(const std::string& path, const std::string& scene, double dt);
  // Declares the columns (instance/scalar); call once before the first append.
  void columns(const std::vector<std::string>& names);
  void append(std::uint64_t step, double time, const std::vector<double>& values);
  void flush();  // a recorded flush (kept in flushes(), for checkpoints)
  // Closes the file and makes it DIR/results.h5. After a failed write the last copy stays
  // results.h5 and the .part is removed.
  void close();
  const std::string& path() const { return path_; }

  static constexpr std::uint64_t kFlushRows = 1024;
  // Checkpoints: the rows appended so far ([time, step, values...] each) and the row counts
  // after which flush() was called; replay() appends and flushes them again in that order.
  void keepHistory() { keep_history_ = true; }
  const std::vector<double>& history() const { return history_; }
  const std::vector<double>& flushes() const { return flushes_; }
  std::uint64_t rows() const { return rows_; }
  void replay(std::span<const double> history, std::span<const double> flushes);

 private:
  h5::Id create1d(const std::string& path);
  void extend(h5::Hid set, const double* v);
  // H5Fflush, kept in flushes() where `record`, then a copy for readers when one is due.
  void flushFile(bool record);
  void publish(bool force);  // the flushed .part -> results.h5 (tmp + rename)
  static double wallSeconds();
  bool publishDue(double now) const { return now - last_publish_ >= std::max(1.0, 20 * publish_cost_); }
  [[noreturn]] void failed(const std::string& what);
  std::string path_, part_;
  bool replaying_ = false, broken_ = false, copy_warned_ = false;
  double last_publish_ = -1e300, publish_cost_ = 0;
  h5::Id file_;
  std::vector<h5::Id> sets_;  // time, step, then one per column
  std::uint64_t rows_ = 0;
  bool keep_history_ = false;
  std::vector<double> history_, flushes_;
};

}  // namespace floe::orch
