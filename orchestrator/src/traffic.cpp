#include "traffic.hpp"

#include "floe/h5.hpp"
#include "floe/hdf5_quiet.hpp"

#include <hdf5.h>

#include <stdexcept>

namespace floe::orch {

namespace {

// The group at path, created with its missing parents where it does not exist.
h5::Id group(hid_t file, const std::string& path) {
  if (h5::exists(file, path)) return h5::Id(H5Gopen2(file, path.c_str(), H5P_DEFAULT));
  h5::Id g(H5Gcreate2(file, path.c_str(), h5::intermediateGroups(), H5P_DEFAULT, H5P_DEFAULT));
  if (!g.valid()) throw std::runtime_error("traffic.h5: cannot create group " + path);
  return g;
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
  file_ = h5::Id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!file_.valid()) throw std::runtime_error("cannot create " + path);
  h5::writeAttribute(file_, "scene", scene);
  h5::writeAttribute(file_, "dt", dt);
  h5::writeAttribute(file_, "steps", 0.0);
}

void TrafficWriter::setText(const std::string& instance, const std::string& key, const std::string& text) {
  h5::writeAttribute(group(file_, "/" + instance), key, text);
}

void TrafficWriter::setMesh(const std::string& instance, const std::string& mesh, std::span<const double> points,
                            std::span<const std::int64_t> cells, const std::string& cell_type) {
  std::string base = "/" + instance + "/mesh/" + mesh;
  const h5::Id g = group(file_, base);
  h5::writeAttribute(g, "cell_type", cell_type);
  if (!h5::writeArray(g, "points", points) || !h5::writeArray(g, "cells", cells))
    throw std::runtime_error("traffic.h5: cannot write the mesh " + base);
}

TrafficWriter::Set& TrafficWriter::set(const std::string& path, int components, std::size_t n) {
  for (Set& s : sets_)
    if (s.path == path) return s;
  std::size_t width = n ? n : 1;  // an empty block is stored as one unused column
  hsize_t dims[2] = {0, width}, maxdims[2] = {H5S_UNLIMITED, width}, chunk[2] = {1, width};
  const h5::Id space(H5Screate_simple(2, dims, maxdims));
  const h5::Id dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl, 2, chunk);
  h5::Id d(H5Dcreate2(file_, path.c_str(), H5T_NATIVE_DOUBLE, space, h5::intermediateGroups(), dcpl, H5P_DEFAULT));
  if (!d.valid()) throw std::runtime_error("traffic.h5: cannot create " + path);
  h5::writeAttribute(d, "components", static_cast<double>(components));
  h5::writeAttribute(d, "values", static_cast<double>(n));
  sets_.push_back({path, std::move(d), n});
  return sets_.back();
}

void TrafficWriter::append(const std::string& instance, const std::string& dir, const std::string& block,
                           int components, std::span<const double> values, std::uint64_t row) {
  std::string path = "/" + instance + "/" + dir + "/" + block;
  Set& s = set(path, components, values.size());
  if (values.size() != s.width)
    throw std::runtime_error("traffic.h5: " + path + " changed size from " + std::to_string(s.width) + " to " +
                             std::to_string(values.size()) + " values");
  const hid_t d = s.id;
  std::size_t width = s.width ? s.width : 1;
  hsize_t dims[2] = {row + 1, width};
  H5Dset_extent(d, dims);
  const h5::Id fs(H5Dget_space(d));
  hsize_t start[2] = {row, 0}, count[2] = {1, width};
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const h5::Id ms(H5Screate_simple(2, count, nullptr));
  double zero = 0;
  H5Dwrite(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, values.empty() ? &zero : values.data());
}

void TrafficWriter::setSteps(std::uint64_t steps) {
  if (file_.valid()) h5::writeAttribute(file_, "steps", static_cast<double>(steps));
}

void TrafficWriter::close() {
  if (!file_.valid()) return;
  sets_.clear();
  file_.close();
}

TrafficReader::TrafficReader(const std::string& path) : path_(path) {
  {
    QuietHdf5 quiet;
    file_ = h5::Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  }
  if (!file_.valid()) throw std::runtime_error("cannot open " + path + " (was the run made with --record?)");
  scene_ = h5::textAttribute(file_, "scene");
  dt_ = h5::numberAttribute(file_, "dt");
  steps_ = static_cast<std::uint64_t>(h5::numberAttribute(file_, "steps"));
}

TrafficReader::~TrafficReader() = default;

bool TrafficReader::hasInstance(const std::string& instance) const { return h5::exists(file_, "/" + instance); }

std::string TrafficReader::text(const std::string& instance, const std::string& key) const {
  return h5::textAttribute(h5::Id(H5Gopen2(file_, ("/" + instance).c_str(), H5P_DEFAULT)), key);
}

std::vector<std::string> TrafficReader::blocks(const std::string& instance, const std::string& dir) const {
  return h5::children(file_, "/" + instance + "/" + dir);
}

std::vector<std::string> TrafficReader::meshes(const std::string& instance) const {
  return h5::children(file_, "/" + instance + "/mesh");
}

int TrafficReader::components(const std::string& instance, const std::string& dir, const std::string& block) const {
  const h5::Id d(H5Dopen2(file_, ("/" + instance + "/" + dir + "/" + block).c_str(), H5P_DEFAULT));
  return static_cast<int>(h5::numberAttribute(d, "components"));
}

std::uint64_t TrafficReader::rows(const std::string& instance, const std::string& dir, const std::string& block) const {
  const h5::Id d(H5Dopen2(file_, ("/" + instance + "/" + dir + "/" + block).c_str(), H5P_DEFAULT));
  return h5::extent(d)[0];
}

std::vector<double> TrafficReader::row(const std::string& instance, const std::string& dir, const std::string& block,
                                       std::uint64_t row) const {
  std::string path = "/" + instance + "/" + dir + "/" + block;
  const h5::Id d(H5Dopen2(file_, path.c_str(), H5P_DEFAULT));
  if (!d.valid()) throw std::runtime_error(path_ + ": no " + path);
  std::size_t n = static_cast<std::size_t>(h5::numberAttribute(d, "values"));
  const h5::Id fs(H5Dget_space(d));
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(fs, dims, nullptr);
  if (row >= dims[0]) {
    throw std::runtime_error(path_ + ": " + path + " has no row " + std::to_string(row) + " (the recording is short)");
  }
  std::vector<double> v(dims[1]);
  hsize_t start[2] = {row, 0}, count[2] = {1, dims[1]};
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const h5::Id ms(H5Screate_simple(2, count, nullptr));
  H5Dread(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, v.data());
  v.resize(n);
  return v;
}

void TrafficReader::mesh(const std::string& instance, const std::string& mesh, std::vector<double>& points,
                         std::vector<std::int64_t>& cells, std::string& cell_type) const {
  std::string base = "/" + instance + "/mesh/" + mesh;
  const h5::Id g(H5Gopen2(file_, base.c_str(), H5P_DEFAULT));
  if (!g.valid()) throw std::runtime_error(path_ + ": no mesh " + base);
  cell_type = h5::textAttribute(g, "cell_type");
  // HDF5 converts on reading: the cells of a recording made before protocol version 2 are
  // doubles (integers exactly, below 2^53) and are read as int64 all the same.
  auto read = [&](const char* name, auto& v) {
    const h5::Read r = h5::readArray(g, name, v);
    if (r != h5::Read::Ok)
      throw std::runtime_error(path_ + ": " + (r == h5::Read::Missing ? "no " : "cannot read ") + base + "/" + name);
  };
  read("points", points);
  read("cells", cells);
}

}  // namespace floe::orch
