#include "floe/h5.hpp"

#include <hdf5.h>

#include <type_traits>

namespace floe::h5 {

static_assert(std::is_same_v<hid_t, Hid>, "floe::h5::Hid must be HDF5's hid_t (HDF5 >= 1.10)");

namespace {

template <class T>
hid_t nativeType() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_NATIVE_UINT8;
  else if constexpr (std::is_same_v<T, char>) return H5T_NATIVE_CHAR;
  else static_assert(sizeof(T) == 0, "no HDF5 type for T");
}

Id propertyList(hid_t cls) { return Id(H5Pcreate(cls)); }

}  // namespace

int Id::close() noexcept {
  if (id_ < 0) return 0;
  const hid_t id = std::exchange(id_, -1);
  switch (H5Iget_type(id)) {
    case H5I_FILE: return H5Fclose(id);
    case H5I_GROUP: return H5Gclose(id);
    case H5I_DATASET: return H5Dclose(id);
    case H5I_DATASPACE: return H5Sclose(id);
    case H5I_DATATYPE: return H5Tclose(id);
    case H5I_ATTR: return H5Aclose(id);
    case H5I_GENPROP_LST: return H5Pclose(id);
    default: return H5Idec_ref(id) < 0 ? -1 : 0;
  }
}

bool exists(Hid loc, const std::string& path) { return H5Lexists(loc, path.c_str(), H5P_DEFAULT) > 0; }

std::string createParentGroups(Hid loc, const std::string& path, Hid gcpl) {
  for (std::size_t pos = path.find('/', 1); pos != std::string::npos; pos = path.find('/', pos + 1)) {
    const std::string g = path.substr(0, pos);
    if (!exists(loc, g) &&
        !Id(H5Gcreate2(loc, g.c_str(), H5P_DEFAULT, gcpl < 0 ? H5P_DEFAULT : gcpl, H5P_DEFAULT)).valid())
      return g;
  }
  return "";
}

Id unlockedFileAccess() {
  Id fapl = propertyList(H5P_FILE_ACCESS);
  H5Pset_file_locking(fapl, 0, 1);
  return fapl;
}

Id intermediateGroups() {
  Id lcpl = propertyList(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

Id untimedDatasetCreation() {
  Id dcpl = propertyList(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(dcpl, 0);
  return dcpl;
}

Id untimedGroupCreation() {
  Id gcpl = propertyList(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(gcpl, 0);
  return gcpl;
}

template <class T>
bool writeArray(Hid loc, const std::string& path, std::span<const T> values, std::size_t columns, Hid dcpl,
                Hid lcpl) {
  const hid_t type = nativeType<T>();
  const hsize_t dims[2] = {values.size() / columns, static_cast<hsize_t>(columns)};
  Id space(H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr));
  Id set(H5Dcreate2(loc, path.c_str(), type, space, lcpl < 0 ? H5P_DEFAULT : lcpl, dcpl < 0 ? H5P_DEFAULT : dcpl,
                    H5P_DEFAULT));
  if (!set.valid()) return false;
  return values.empty() || H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0;
}

namespace {
// The number of values of an open dataset; -1 where its dataspace cannot be read.
long long pointCount(Hid set) {
  const Id space(H5Dget_space(set));
  return space.valid() ? static_cast<long long>(H5Sget_simple_extent_npoints(space)) : -1;
}

// The whole of an open dataset into out (n values), converted to T.
template <class T>
bool readWhole(Hid set, T* out, std::size_t n) {
  return n == 0 || H5Dread(set, nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out) >= 0;
}
}  // namespace

long long valueCount(Hid loc, const std::string& path) {
  const Id set(H5Dopen2(loc, path.c_str(), H5P_DEFAULT));
  return set.valid() ? pointCount(set) : -1;
}

std::vector<unsigned long long> extent(Hid dataset) {
  hsize_t dims[2] = {0, 0};
  Id space(H5Dget_space(dataset));
  if (space.valid() && H5Sget_simple_extent_ndims(space) <= 2) H5Sget_simple_extent_dims(space, dims, nullptr);
  return {dims[0], dims[1]};
}

template <class T>
bool readInto(Hid loc, const std::string& path, T* out, std::size_t n) {
  const Id set(H5Dopen2(loc, path.c_str(), H5P_DEFAULT));
  return set.valid() && readWhole(set, out, n);
}

template <class T>
Read readArray(Hid loc, const std::string& path, std::vector<T>& out) {
  out.clear();
  const Id set(H5Dopen2(loc, path.c_str(), H5P_DEFAULT));
  if (!set.valid()) return Read::Missing;
  const long long n = pointCount(set);
  if (n < 0) return Read::Failed;
  out.resize(static_cast<std::size_t>(n));
  if (readWhole(set, out.data(), out.size())) return Read::Ok;
  out.clear();
  return Read::Failed;
}

bool holdsIntegers(Hid loc, const std::string& path) {
  Id set(H5Dopen2(loc, path.c_str(), H5P_DEFAULT));
  if (!set.valid()) return false;
  Id type(H5Dget_type(set));
  return H5Tget_class(type) == H5T_INTEGER;
}

template bool writeArray<double>(Hid, const std::string&, std::span<const double>, std::size_t, Hid, Hid);
template bool writeArray<std::int64_t>(Hid, const std::string&, std::span<const std::int64_t>, std::size_t, Hid, Hid);
template bool writeArray<std::uint8_t>(Hid, const std::string&, std::span<const std::uint8_t>, std::size_t, Hid, Hid);
template bool writeArray<char>(Hid, const std::string&, std::span<const char>, std::size_t, Hid, Hid);
template Read readArray<double>(Hid, const std::string&, std::vector<double>&);
template Read readArray<std::int64_t>(Hid, const std::string&, std::vector<std::int64_t>&);
template bool readInto<double>(Hid, const std::string&, double*, std::size_t);
template bool readInto<std::int64_t>(Hid, const std::string&, std::int64_t*, std::size_t);
template bool readInto<std::uint8_t>(Hid, const std::string&, std::uint8_t*, std::size_t);
template bool readInto<char>(Hid, const std::string&, char*, std::size_t);

void writeAttribute(Hid obj, const std::string& name, const std::string& text) {
  Id space(H5Screate(H5S_SCALAR));
  Id str(H5Tcopy(H5T_C_S1));
  H5Tset_size(str, text.size() + 1);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Id a(H5Acreate2(obj, name.c_str(), str, space, H5P_DEFAULT, H5P_DEFAULT));
  H5Awrite(a, str, text.c_str());
}

void writeAttribute(Hid obj, const std::string& name, double value) {
  Id space(H5Screate(H5S_SCALAR));
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Id a(H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT));
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
}

std::string textAttribute(Hid obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) return "";
  Id a(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  Id type(H5Aget_type(a));
  std::string s(H5Tget_size(type), '\0');
  H5Aread(a, type, s.data());
  if (auto z = s.find('\0'); z != std::string::npos) s.resize(z);
  return s;
}

double numberAttribute(Hid obj, const std::string& name) {
  double v = 0;
  if (H5Aexists(obj, name.c_str()) <= 0) return v;
  Id a(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  return v;
}

std::vector<std::string> children(Hid loc, const std::string& path) {
  std::vector<std::string> out;
  if (!exists(loc, path)) return out;
  Id g(H5Gopen2(loc, path.c_str(), H5P_DEFAULT));
  H5G_info_t info;
  if (H5Gget_info(g, &info) < 0) return out;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[512];
    if (H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT) < 0) continue;
    out.emplace_back(name);
  }
  return out;
}

}  // namespace floe::h5
