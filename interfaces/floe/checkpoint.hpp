// Module checkpoints: one HDF5 file per module instance and checkpoint, holding named arrays
// and text. Values round-trip bitwise (raw IEEE doubles), so a restarted run continues exactly
// where the checkpointed one was. A file is written as PATH.tmp and renamed by commit(), so a
// checkpoint is either complete or absent.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace floe {

class CheckpointWriter {
 public:
  // `kind` (e.g. "floe-pd") is stored and checked by the reader.
  CheckpointWriter(const std::string& path, const std::string& kind);
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  void put(const std::string& name, std::span<const double> values);
  void put(const std::string& name, std::span<const std::int64_t> values);
  void put(const std::string& name, std::span<const std::uint8_t> values);
  void put(const std::string& name, double value) { put(name, std::span<const double>(&value, 1)); }
  void putText(const std::string& name, const std::string& text);
  // Closes the file and renames PATH.tmp to PATH. Without it the temporary file is removed.
  void commit();

 private:
  long long file_ = -1;
  std::string path_, tmp_;
};

class CheckpointReader {
 public:
  CheckpointReader(const std::string& path, const std::string& kind);
  ~CheckpointReader();
  CheckpointReader(const CheckpointReader&) = delete;
  CheckpointReader& operator=(const CheckpointReader&) = delete;

  bool has(const std::string& name) const;
  std::size_t size(const std::string& name) const;
  // Reads into `out`, which must have exactly the stored size (a mismatch names the array).
  void get(const std::string& name, std::span<double> out) const;
  void get(const std::string& name, std::span<std::int64_t> out) const;
  void get(const std::string& name, std::span<std::uint8_t> out) const;
  std::vector<double> doubles(const std::string& name) const;
  std::vector<std::int64_t> ints(const std::string& name) const;
  double scalar(const std::string& name) const;
  std::string text(const std::string& name) const;

 private:
  void read(const std::string& name, void* out, std::size_t n, long long type) const;
  long long file_ = -1;
  std::string path_;
};

}  // namespace floe
