// Module checkpoints: one HDF5 file per module instance and checkpoint, holding named arrays
// and text. Values round-trip bitwise (raw IEEE doubles), so a restarted run continues exactly
// where the checkpointed one was. A file is written as PATH.tmp and renamed by commit(), so a
// checkpoint is either complete or absent.
//
// Scalar state is stored as named entries, one per quantity (`w.scalar("ship_buoyancy_z_N", v)`,
// read back with `r.scalar(...)`), so that no code depends on a position in an array. floe
// before issue 14 packed such scalars into positional arrays (e.g. "ship_state"); a restore
// reads those files through CheckpointLegacy, which names the old array's values in their order.
#pragma once

#include "floe/h5.hpp"

#include <cstddef>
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
  // One named scalar: a double, an integer (stored as int64) or a flag (stored as int64 0 or 1).
  void scalar(const std::string& name, double value) { put(name, value); }
  void integer(const std::string& name, std::int64_t value) { put(name, std::span<const std::int64_t>(&value, 1)); }
  void flag(const std::string& name, bool value) { integer(name, value ? 1 : 0); }
  void putText(const std::string& name, const std::string& text);
  // Closes the file and renames PATH.tmp to PATH. Without it the temporary file is removed.
  void commit();

 private:
  h5::Id file_;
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
  // Whether `name` is stored as integers (int64, uint8) rather than doubles.
  bool holdsIntegers(const std::string& name) const;
  // Reads into `out`, which must have exactly the stored size (a mismatch names the array).
  void get(const std::string& name, std::span<double> out) const;
  void get(const std::string& name, std::span<std::int64_t> out) const;
  void get(const std::string& name, std::span<std::uint8_t> out) const;
  std::vector<double> doubles(const std::string& name) const;
  std::vector<std::int64_t> ints(const std::string& name) const;
  // One named scalar; a missing entry is an error naming the entry and the file.
  double scalar(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  bool flag(const std::string& name) const { return integer(name) != 0; }
  std::string text(const std::string& name) const;
  const std::string& path() const { return path_; }

 private:
  template <class T>
  void read(const std::string& name, T* out, std::size_t n) const;
  h5::Id file_;
  std::string path_;
};

// Named scalars with the fallback for a checkpoint of an older floe, which held them in one
// positional array: `array` holds the values named `names`, in that order (the old layout,
// written down once and never changed). A named entry is read when the file has it, else the
// array's element; a file with neither is an error naming the entry, the array and the file.
class CheckpointLegacy {
 public:
  CheckpointLegacy(const CheckpointReader& r, std::string array, std::vector<std::string> names);
  // Whether the file holds `name`, named or in the old array.
  bool has(const std::string& name) const;
  double scalar(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  bool flag(const std::string& name) const { return integer(name) != 0; }

 private:
  // The position of `name` in the old array, or -1 where the file has the named entry.
  std::ptrdiff_t legacyIndex(const std::string& name) const;
  const CheckpointReader& r_;
  std::string array_;
  std::vector<std::string> names_;
};

}  // namespace floe
