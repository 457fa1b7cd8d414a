#include "traffic.hpp"

#include "floe/hdf5_quiet.hpp"

#include <hdf5.h>

#include <stdexcept>

namespace floe::orch {

namespace {

void attrText(hid_t obj, const std::string& name, const std::string& value) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, value.size() + 1);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  hid_t a = H5Acreate2(obj, name.c_str(), str, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, str, value.c_str());
  H5Aclose(a);
  H5Tclose(str);
  H5Sclose(space);
}

std::string readAttrText(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) return "";
  hid_t a = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  std::string s(H5Tget_size(t), '\0');
  H5Aread(a, t, s.data());
  H5Tclose(t);
  H5Aclose(a);
  if (auto z = s.find('\0'); z != std::string::npos) s.resize(z);
  return s;
}

void attrNumber(hid_t obj, const std::string& name, double v) {
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  hid_t a = H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  H5Sclose(space);
}

double readAttrNumber(hid_t obj, const std::string& name) {
  double v = 0;
  if (H5Aexists(obj, name.c_str()) <= 0) return v;
  hid_t a = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  return v;
}

hid_t group(hid_t file, const std::string& path) {
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0) return H5Gopen2(file, path.c_str(), H5P_DEFAULT);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t g = H5Gcreate2(file, path.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  if (g < 0) throw std::runtime_error("traffic.h5: cannot create group " + path);
  return g;
}

std::vector<std::string> children(hid_t file, const std::string& path) {
  std::vector<std::string> out;
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0) return out;
  hid_t g = H5Gopen2(file, path.c_str(), H5P_DEFAULT);
  H5G_info_t info;
  H5Gget_info(g, &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[512];
    if (H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT) < 0) continue;
    out.emplace_back(name);
  }
  H5Gclose(g);
  return out;
}

}  // namespace

TrafficWriter::~TrafficWriter() {
  try {
    close();
  } catch (...) {
  }
}

void TrafficWriter::create(const std::string& path, const std::string& scene, double dt) {
  path_ = path;
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw std::runtime_error("cannot create " + path);
  attrText(static_cast<hid_t>(file_), "scene", scene);
  attrNumber(static_cast<hid_t>(file_), "dt", dt);
  attrNumber(static_cast<hid_t>(file_), "steps", 0);
}

void TrafficWriter::setText(const std::string& instance, const std::string& key, const std::string& text) {
  hid_t g = group(static_cast<hid_t>(file_), "/" + instance);
  attrText(g, key, text);
  H5Gclose(g);
}

void TrafficWriter::setMesh(const std::string& instance, const std::string& mesh, std::span<const double> points,
                            std::span<const std::int64_t> cells, const std::string& cell_type) {
  std::string base = "/" + instance + "/mesh/" + mesh;
  hid_t g = group(static_cast<hid_t>(file_), base);
  attrText(g, "cell_type", cell_type);
  auto write = [&](const char* name, hid_t type, std::size_t n, const void* data) {
    hsize_t dims[1] = {n};
    hid_t space = H5Screate_simple(1, dims, nullptr);
    hid_t d = H5Dcreate2(g, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (n) H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(d);
    H5Sclose(space);
  };
  write("points", H5T_NATIVE_DOUBLE, points.size(), points.data());
  write("cells", H5T_NATIVE_INT64, cells.size(), cells.data());
  H5Gclose(g);
}

TrafficWriter::Set& TrafficWriter::set(const std::string& path, int components, std::size_t n) {
  for (Set& s : sets_)
    if (s.path == path) return s;
  std::size_t width = n ? n : 1;  // an empty block is stored as one unused column
  hsize_t dims[2] = {0, width}, maxdims[2] = {H5S_UNLIMITED, width}, chunk[2] = {1, width};
  hid_t space = H5Screate_simple(2, dims, maxdims);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 2, chunk);
  hid_t d = H5Dcreate2(static_cast<hid_t>(file_), path.c_str(), H5T_NATIVE_DOUBLE, space, lcpl, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  H5Pclose(lcpl);
  H5Sclose(space);
  if (d < 0) throw std::runtime_error("traffic.h5: cannot create " + path);
  attrNumber(d, "components", components);
  attrNumber(d, "values", static_cast<double>(n));
  sets_.push_back({path, d, n});
  return sets_.back();
}

void TrafficWriter::append(const std::string& instance, const std::string& dir, const std::string& block,
                           int components, std::span<const double> values, std::uint64_t row) {
  std::string path = "/" + instance + "/" + dir + "/" + block;
  Set& s = set(path, components, values.size());
  if (values.size() != s.width)
    throw std::runtime_error("traffic.h5: " + path + " changed size from " + std::to_string(s.width) + " to " +
                             std::to_string(values.size()) + " values");
  hid_t d = static_cast<hid_t>(s.id);
  std::size_t width = s.width ? s.width : 1;
  hsize_t dims[2] = {row + 1, width};
  H5Dset_extent(d, dims);
  hid_t fs = H5Dget_space(d);
  hsize_t start[2] = {row, 0}, count[2] = {1, width};
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
  hid_t ms = H5Screate_simple(2, count, nullptr);
  double zero = 0;
  H5Dwrite(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, values.empty() ? &zero : values.data());
  H5Sclose(ms);
  H5Sclose(fs);
}

void TrafficWriter::setSteps(std::uint64_t steps) {
  if (file_ >= 0) attrNumber(static_cast<hid_t>(file_), "steps", static_cast<double>(steps));
}

void TrafficWriter::close() {
  if (file_ < 0) return;
  for (Set& s : sets_) H5Dclose(static_cast<hid_t>(s.id));
  sets_.clear();
  H5Fclose(static_cast<hid_t>(file_));
  file_ = -1;
}

TrafficReader::TrafficReader(const std::string& path) : path_(path) {
  {
    QuietHdf5 quiet;
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  if (file_ < 0) throw std::runtime_error("cannot open " + path + " (was the run made with --record?)");
  scene_ = readAttrText(static_cast<hid_t>(file_), "scene");
  dt_ = readAttrNumber(static_cast<hid_t>(file_), "dt");
  steps_ = static_cast<std::uint64_t>(readAttrNumber(static_cast<hid_t>(file_), "steps"));
}

TrafficReader::~TrafficReader() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
}

bool TrafficReader::hasInstance(const std::string& instance) const {
  return H5Lexists(static_cast<hid_t>(file_), ("/" + instance).c_str(), H5P_DEFAULT) > 0;
}

std::string TrafficReader::text(const std::string& instance, const std::string& key) const {
  hid_t g = H5Gopen2(static_cast<hid_t>(file_), ("/" + instance).c_str(), H5P_DEFAULT);
  std::string s = readAttrText(g, key);
  H5Gclose(g);
  return s;
}

std::vector<std::string> TrafficReader::blocks(const std::string& instance, const std::string& dir) const {
  return children(static_cast<hid_t>(file_), "/" + instance + "/" + dir);
}

std::vector<std::string> TrafficReader::meshes(const std::string& instance) const {
  return children(static_cast<hid_t>(file_), "/" + instance + "/mesh");
}

int TrafficReader::components(const std::string& instance, const std::string& dir, const std::string& block) const {
  hid_t d = H5Dopen2(static_cast<hid_t>(file_), ("/" + instance + "/" + dir + "/" + block).c_str(), H5P_DEFAULT);
  int c = static_cast<int>(readAttrNumber(d, "components"));
  H5Dclose(d);
  return c;
}

std::uint64_t TrafficReader::rows(const std::string& instance, const std::string& dir, const std::string& block) const {
  hid_t d = H5Dopen2(static_cast<hid_t>(file_), ("/" + instance + "/" + dir + "/" + block).c_str(), H5P_DEFAULT);
  hid_t s = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(s, dims, nullptr);
  H5Sclose(s);
  H5Dclose(d);
  return dims[0];
}

std::vector<double> TrafficReader::row(const std::string& instance, const std::string& dir, const std::string& block,
                                       std::uint64_t row) const {
  std::string path = "/" + instance + "/" + dir + "/" + block;
  hid_t d = H5Dopen2(static_cast<hid_t>(file_), path.c_str(), H5P_DEFAULT);
  if (d < 0) throw std::runtime_error(path_ + ": no " + path);
  std::size_t n = static_cast<std::size_t>(readAttrNumber(d, "values"));
  hid_t fs = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(fs, dims, nullptr);
  if (row >= dims[0]) {
    H5Sclose(fs);
    H5Dclose(d);
    throw std::runtime_error(path_ + ": " + path + " has no row " + std::to_string(row) + " (the recording is short)");
  }
  std::vector<double> v(dims[1]);
  hsize_t start[2] = {row, 0}, count[2] = {1, dims[1]};
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
  hid_t ms = H5Screate_simple(2, count, nullptr);
  H5Dread(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, v.data());
  H5Sclose(ms);
  H5Sclose(fs);
  H5Dclose(d);
  v.resize(n);
  return v;
}

void TrafficReader::mesh(const std::string& instance, const std::string& mesh, std::vector<double>& points,
                         std::vector<std::int64_t>& cells, std::string& cell_type) const {
  std::string base = "/" + instance + "/mesh/" + mesh;
  hid_t g = H5Gopen2(static_cast<hid_t>(file_), base.c_str(), H5P_DEFAULT);
  if (g < 0) throw std::runtime_error(path_ + ": no mesh " + base);
  cell_type = readAttrText(g, "cell_type");
  // HDF5 converts on reading: the cells of a recording made before protocol version 2 are
  // doubles (integers exactly, below 2^53) and are read as int64 all the same.
  auto read = [&](const char* name, hid_t type, auto& v) {
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0) {
      H5Gclose(g);
      throw std::runtime_error(path_ + ": no " + base + "/" + name);
    }
    hid_t s = H5Dget_space(d);
    v.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
    herr_t rc = v.empty() ? 0 : H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(s);
    H5Dclose(d);
    if (rc < 0) {
      H5Gclose(g);
      throw std::runtime_error(path_ + ": cannot read " + base + "/" + name);
    }
  };
  read("points", H5T_NATIVE_DOUBLE, points);
  read("cells", H5T_NATIVE_INT64, cells);
  H5Gclose(g);
}

}  // namespace floe::orch
