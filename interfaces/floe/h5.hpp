// A small RAII layer over HDF5's C API: every identifier floe opens is an h5::Id, closed with the
// close call of its kind when it goes out of scope, so that no error path leaks a file, dataset,
// dataspace, datatype, attribute or property list; and the few read and write patterns floe's
// files use (whole arrays, scalar attributes) written once. Without <hdf5.h>, so that the headers
// of the classes holding an Id do not pull it in: HDF5's hid_t is std::int64_t since 1.10 (checked
// in h5.cpp).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace floe::h5 {

using Hid = std::int64_t;  // hid_t

class Id {
 public:
  Id() noexcept = default;
  explicit Id(Hid id) noexcept : id_(id) {}
  ~Id() { close(); }
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, -1)) {}
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      close();
      id_ = std::exchange(o.id_, -1);
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;

  operator Hid() const noexcept { return id_; }  // passed to HDF5's calls as it is
  bool valid() const noexcept { return id_ >= 0; }
  // Closes it now (H5Fclose, H5Dclose, ... by its kind). The status (< 0: failed) matters for a
  // written file, whose close writes its metadata; nothing to close gives 0.
  int close() noexcept;
  // Forgets it without closing: for a file HDF5 cannot close after a failed write.
  Hid release() noexcept { return std::exchange(id_, -1); }

 private:
  Hid id_ = -1;
};

// H5Lexists(loc, path) > 0: false also where a parent of path is missing.
bool exists(Hid loc, const std::string& path);

// Creates the missing parent groups of path ("/a/b" for "/a/b/c") one by one, with the group
// creation list gcpl (-1: HDF5's default). Returns the first group it cannot create, or "".
std::string createParentGroups(Hid loc, const std::string& path, Hid gcpl = -1);

// Property lists: a file access without HDF5's file lock; a link creation that makes the
// missing parent groups; a dataset or group creation without timestamps (files that are equal
// for equal contents).
Id unlockedFileAccess();
Id intermediateGroups();
Id untimedDatasetCreation();
Id untimedGroupCreation();

// A 1-D (columns == 1) or rows x columns dataset created at path in loc and written whole (no
// write where it is empty). dcpl and lcpl: property lists, or -1 for HDF5's defaults. Returns
// false where HDF5 cannot create or write it (the dataset is then not left open).
template <class T>
bool writeArray(Hid loc, const std::string& path, std::span<const T> values, std::size_t columns = 1, Hid dcpl = -1,
                Hid lcpl = -1);

// The number of values of a dataset (-1 where it cannot be opened), and the extent of its first
// two dimensions ({0, 0} likewise).
long long valueCount(Hid loc, const std::string& path);
std::vector<unsigned long long> extent(Hid dataset);

// A whole dataset converted to T on reading (HDF5 converts integers stored as doubles and the
// reverse), opened once. Anything but Read::Ok leaves out empty.
enum class Read { Ok, Missing, Failed };
template <class T>
Read readArray(Hid loc, const std::string& path, std::vector<T>& out);
// n values into out (n must be the dataset's size): false where it cannot be read.
template <class T>
bool readInto(Hid loc, const std::string& path, T* out, std::size_t n);
// Whether the dataset's stored type is an integer type.
bool holdsIntegers(Hid loc, const std::string& path);

// Scalar attributes of an object: a text (NUL-terminated fixed-length string) or a double.
// Writing replaces an attribute of that name; reading a missing one gives "" or 0.
void writeAttribute(Hid obj, const std::string& name, const std::string& text);
void writeAttribute(Hid obj, const std::string& name, double value);
std::string textAttribute(Hid obj, const std::string& name);
double numberAttribute(Hid obj, const std::string& name);

// The names of the links in the group at path (empty where it does not exist), in name order.
std::vector<std::string> children(Hid loc, const std::string& path);

}  // namespace floe::h5
