#include "floe/output.hpp"
#include "floe/write_error.hpp"

#include "floe/cells.hpp"
#include "floe/h5.hpp"

#include <fmt/format.h>
#include <fcntl.h>
#include <hdf5.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <variant>

namespace floe {

namespace {

const char* topologyName(Topology t) {
  switch (t) {
    case Topology::Polyvertex: return "Polyvertex";
    case Topology::Triangle: return "Triangle";
    case Topology::Quadrilateral: return "Quadrilateral";
    case Topology::Hexahedron: return "Hexahedron";
  }
  return "Polyvertex";
}

int nodesPerCell(Topology t) {
  switch (t) {
    case Topology::Polyvertex: return cells::nodeCount(cells::CellType::Point);
    case Topology::Triangle: return cells::nodeCount(cells::CellType::Tri3);
    case Topology::Quadrilateral: return cells::nodeCount(cells::CellType::Quad4);
    case Topology::Hexahedron: return cells::nodeCount(cells::CellType::Hex8);
  }
  return 1;
}

// A failed write, naming the file ("disk full?" where errno says so).
[[noreturn]] void writeFailed(const std::string& file, const std::string& what) {
  throw std::runtime_error("cannot write " + file + ": " + what + writeErrorReason(errno));
}

// DIR/<name>_fields.h5.writing exists while the file is open for writing: found by a restart, it
// says the run stopped in the middle of an output (killed, or a write failed), so the file is
// repaired from the checkpointed outputs instead of trusted.
std::string writingMarker(const std::string& path) { return path + ".writing"; }

// File access for the writer (h5::unlockedFileAccess): without HDF5's file lock, so that a
// reader holding the file open between two outputs (ParaView, h5py) does not make the next
// output fail. Readers see the file closed and complete between outputs.

// A field file's dataset with its parent groups ("/a/b/c"); a failure names the file (writeFailed).
template <class T>
void writeDatasetOrFail(hid_t file, const std::string& file_name, const std::string& path, std::span<const T> v,
                        int columns) {
  errno = 0;
  if (const std::string g = h5::createParentGroups(file, path); !g.empty())
    writeFailed(file_name, "HDF5: cannot create group " + g);
  if (!h5::writeArray(file, path, v, static_cast<std::size_t>(columns)))
    writeFailed(file_name, "HDF5: cannot write dataset " + path);
}

// A file whose superblock (version 0, as H5Fcreate writes it by default) stores an end of file
// beyond its size, by less than 1 GiB, is padded with zeros to that size. Returns whether it was.
bool padToStoredEof(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char sb[48] = {};
  if (!in.read(reinterpret_cast<char*>(sb), sizeof sb)) return false;
  static const unsigned char signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(sb, signature, 8) != 0 || sb[8] != 0 || sb[13] != 8) return false;  // v0, 8-byte addresses
  std::uint64_t eof = 0;
  for (int i = 7; i >= 0; --i) eof = (eof << 8) | sb[40 + i];  // end-of-file address, little-endian
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || eof <= size || eof - size > (std::uint64_t(1) << 30)) return false;
  in.close();
  std::filesystem::resize_file(path, eof, ec);
  return !ec;
}

// Whether field file `path` opens read-only and every output from `steps` and mesh from
// `meshes` on (those written after the checkpoint, to be dropped) has a readable object header.
bool laterOutputsReadable(const std::string& path, std::size_t steps, int meshes) {
  h5::Id f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, h5::unlockedFileAccess()));
  if (!f.valid()) return false;
  bool ok = true;
  std::vector<std::string> later;
  for (std::size_t i = steps;; ++i) {
    std::string g = "/step_" + std::to_string(i);
    if (!h5::exists(f, g)) break;
    later.push_back(g);
  }
  if (h5::exists(f, "/mesh"))
    for (int v = meshes;; ++v) {
      std::string g = "/mesh/" + std::to_string(v);
      if (!h5::exists(f, g)) break;
      later.push_back(g);
    }
  for (const std::string& g : later) {
    H5O_info_t info;
    ok = ok && H5Oget_info_by_name2(f, g.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) >= 0;
  }
  return ok;
}

// The meshes 0 .. meshes-1 and outputs 0 .. steps-1 of field file `path` into a new file that
// replaces it (the repair of a file damaged by a failed write).
void copyOutputs(const std::string& path, int meshes, std::size_t steps) {
  const std::string tmp = path + ".tmp";
  h5::Id src(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!src.valid()) throw std::runtime_error("cannot resume field output: cannot open " + path);
  errno = 0;
  h5::Id dst(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!dst.valid())
    throw std::runtime_error("cannot resume field output: cannot create " + tmp + ": " + std::strerror(errno));
  const h5::Id lcpl = h5::intermediateGroups();
  std::vector<std::string> objects;
  for (int v = 0; v < meshes; ++v) objects.push_back("/mesh/" + std::to_string(v));
  for (std::size_t i = 0; i < steps; ++i) objects.push_back("/step_" + std::to_string(i));
  // Every checkpointed output must be there: a mesh version only where the series has one.
  std::string bad;
  for (const std::string& o : objects) {
    if (!bad.empty()) break;
    const std::string top = o.substr(0, o.find('/', 1));
    const bool mesh = top == "/mesh";
    if (mesh && H5Lexists(src, "/mesh", H5P_DEFAULT) == 0) continue;  // (a series without a mesh)
    if (!h5::exists(src, top) || !h5::exists(src, o) || H5Ocopy(src, o.c_str(), dst, o.c_str(), H5P_DEFAULT, lcpl) < 0)
      bad = o;
  }
  src.close();
  const herr_t st = dst.close();
  std::error_code ec;
  if (!bad.empty() || st < 0) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot resume field output: " + path + " was left incomplete by a failed write or a stop "
                             "during an output, and " +
                             (bad.empty() ? "its repair cannot be written to " + tmp
                                          : "its checkpointed output " + bad + " cannot be read back") +
                             " (results.h5 and the checkpoints are intact; the field outputs before the checkpoint "
                             "are lost with this file)");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot resume field output: cannot rename " + tmp + ": " + ec.message());
  std::fprintf(stderr,
               "warning: %s was left incomplete (a failed write, or the run stopped during an output); its %zu "
               "checkpointed outputs were copied to a new file\n",
               path.c_str(), steps);
}

}  // namespace

FieldSeriesWriter::~FieldSeriesWriter() {
  try {
    close();
  } catch (...) {
  }
}

FieldSeriesWriter::Opened FieldSeriesWriter::open(const std::string& dir, const std::string& name) {
  close();
  if (!restored_.empty()) {
    const std::string snapshot = std::move(restored_);
    restored_.clear();
    resume(dir, name, snapshot);
    return Opened::Resumed;
  }
  dir_ = dir;
  name_ = name;
  h5_name_ = name + "_fields.h5";
  std::string path = (std::filesystem::path(dir) / h5_name_).string();
  errno = 0;
  std::ofstream(writingMarker(path)).close();
  file_ = h5::Id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, h5::unlockedFileAccess()));
  if (!file_.valid()) writeFailed(path, "cannot create it");
  open_ = true;
  steps_.clear();
  pending_.clear();
  in_step_ = false;
  mesh_version_ = 0;
  n_points_ = n_cells_ = 0;
  detach();  // an empty, closed file until the first write
  return Opened::Fresh;
}

std::string FieldSeriesWriter::filePath() const { return (std::filesystem::path(dir_) / h5_name_).string(); }

void FieldSeriesWriter::attach() {
  if (file_.valid()) return;
  if (!open_) throw std::runtime_error("FieldSeriesWriter: write before open");
  std::string path = filePath();
  errno = 0;
  {
    std::ofstream marker(writingMarker(path));
    marker.close();
    if (!marker) writeFailed(writingMarker(path), "cannot create it");
  }
  file_ = h5::Id(H5Fopen(path.c_str(), H5F_ACC_RDWR, h5::unlockedFileAccess()));
  if (!file_.valid()) writeFailed(path, "cannot reopen it for the next output");
}

void FieldSeriesWriter::detach() {
  if (!file_.valid()) return;
  errno = 0;
  // Flushed first: a flush that fails (disk full) leaves the file as its last complete output
  // left it, apart from links to objects that never reached it (resume() repairs that), where a
  // close that fails half-way may leave a file HDF5 cannot open. It is then not closed.
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) {
    file_.release();
    writeFailed(filePath(), "HDF5 cannot flush it");
  }
  const herr_t st = file_.close();
  const std::string path = filePath();
  if (st < 0) writeFailed(path, "HDF5 cannot close it");
  std::error_code ec;
  std::filesystem::remove(writingMarker(path), ec);  // complete
}

void FieldSeriesWriter::restore(const std::string& snapshot) {
  close();
  restored_ = snapshot;
}

std::string FieldSeriesWriter::snapshot() const {
  if (!restored_.empty()) return restored_;
  if (!open_) return "";
  std::ostringstream o;
  o << "floe-fields 1\n" << static_cast<int>(topology_) << " " << mesh_version_ << " " << n_points_ << " " << n_cells_
    << " " << (mesh_points_.empty() ? "-" : mesh_points_) << " " << (mesh_cells_.empty() ? "-" : mesh_cells_) << "\n"
    << steps_.size() << "\n";
  for (const Step& s : steps_) {
    const std::string t = fmt::format("{:a}", s.time);  // exact
    o << t << " " << (s.points.empty() ? "-" : s.points) << " " << (s.cells.empty() ? "-" : s.cells) << " "
      << s.n_points << " " << s.n_cells << " " << s.attributes.size() << "\n";
    for (const Attribute& a : s.attributes)
      o << a.name << " " << a.dataset << " " << a.components << " " << (a.cell ? 1 : 0) << "\n";
  }
  return o.str();
}

void FieldSeriesWriter::resume(const std::string& dir, const std::string& name, const std::string& snapshot) {
  close();
  restored_.clear();
  std::istringstream in(snapshot);
  std::string tag, t, pts, cells;
  int version = 0, topo = 0;
  std::size_t n_steps = 0;
  auto dash = [](const std::string& s) { return s == "-" ? std::string() : s; };
  if (!(in >> tag >> version) || tag != "floe-fields" || version != 1)
    throw std::runtime_error("field output of '" + name + "': the checkpoint holds no field-writer state");
  in >> topo >> mesh_version_ >> n_points_ >> n_cells_ >> pts >> cells >> n_steps;
  topology_ = static_cast<Topology>(topo);
  mesh_points_ = dash(pts);
  mesh_cells_ = dash(cells);
  steps_.clear();
  for (std::size_t i = 0; i < n_steps && in; ++i) {
    Step s;
    std::size_t n_attr = 0;
    in >> t >> pts >> cells >> s.n_points >> s.n_cells >> n_attr;
    s.time = std::strtod(t.c_str(), nullptr);
    s.points = dash(pts);
    s.cells = dash(cells);
    for (std::size_t a = 0; a < n_attr; ++a) {
      Attribute at;
      int cell = 0;
      in >> at.name >> at.dataset >> at.components >> cell;
      at.cell = cell != 0;
      s.attributes.push_back(at);
    }
    steps_.push_back(std::move(s));
  }
  if (!in) throw std::runtime_error("field output of '" + name + "': the checkpointed field-writer state is truncated");
  dir_ = dir;
  name_ = name;
  h5_name_ = name + "_fields.h5";
  std::string path = (std::filesystem::path(dir) / h5_name_).string();
  if (!std::filesystem::exists(path)) throw std::runtime_error("cannot resume field output: " + path + " is missing");
  // A write that failed (disk full, file-size limit) can leave the file with links to objects
  // that never reached it, or an end of file beyond its bytes: it is then repaired by copying
  // the checkpointed outputs into a new file, which replaces it. Looked at read-only first.
  bool damaged = std::filesystem::exists(writingMarker(path));
  damaged = padToStoredEof(path) || damaged;
  if (!damaged) damaged = !laterOutputsReadable(path, steps_.size(), mesh_version_);
  if (!damaged) {
    file_ = h5::Id(H5Fopen(path.c_str(), H5F_ACC_RDWR, h5::unlockedFileAccess()));
    damaged = !file_.valid();
  }
  if (!damaged) {
    // Outputs written after the checkpoint are dropped: the restarted run writes them again.
    for (std::size_t i = steps_.size();; ++i) {
      std::string g = "/step_" + std::to_string(i);
      if (!h5::exists(file_, g)) break;
      damaged |= H5Ldelete(file_, g.c_str(), H5P_DEFAULT) < 0;
    }
    if (h5::exists(file_, "/mesh"))
      for (int v = mesh_version_;; ++v) {
        std::string g = "/mesh/" + std::to_string(v);
        if (!h5::exists(file_, g)) break;
        damaged |= H5Ldelete(file_, g.c_str(), H5P_DEFAULT) < 0;
      }
    if (damaged) file_.close();
  }
  if (damaged) copyOutputs(path, mesh_version_, steps_.size());
  open_ = true;
  detach();
  std::error_code ec;
  std::filesystem::remove(writingMarker(path), ec);  // consistent again
  writeXdmf();
}

std::string FieldSeriesWriter::writeDataset(const std::string& path, std::span<const double> v, int columns) {
  pending_.push_back(Pending{path, std::vector<double>(v.begin(), v.end()), columns});
  return path;
}

std::string FieldSeriesWriter::writeDataset(const std::string& path, std::span<const std::int64_t> v, int columns) {
  pending_.push_back(Pending{path, std::vector<std::int64_t>(v.begin(), v.end()), columns});
  return path;
}

void FieldSeriesWriter::reserve(std::uint64_t bytes) {
  const std::string path = filePath();
  int* fd = nullptr;
  if (H5Fget_vfd_handle(file_, H5P_DEFAULT, reinterpret_cast<void**>(&fd)) < 0 || !fd)
    return;  // (not the POSIX driver: written without a reservation)
  struct stat st {};
  if (fstat(*fd, &st) != 0) return;
  const int err = posix_fallocate(*fd, st.st_size, static_cast<off_t>(bytes));
  if (err == 0) return;
  // Nothing of this output was written: the file is closed as it was (HDF5 cuts the part of the
  // reservation that was made on closing it) and stays consistent.
  file_.close();
  std::error_code ec;
  std::filesystem::remove(writingMarker(path), ec);
  errno = err;
  std::string what;
  if (!steps_.empty())  // from endStep(); a fixed mesh is written before the first output
    what = fmt::format(
        "cannot reserve {} bytes for output {} (t = {:g} s); the file is left as its "
        "last output left it",
        static_cast<unsigned long long>(bytes), steps_.size() - 1, steps_.back().time);
  else
    what = fmt::format("cannot reserve {} bytes for the mesh", static_cast<unsigned long long>(bytes));
  writeFailed(path, what);
}

void FieldSeriesWriter::writePending() {
  if (pending_.empty()) return;
  // The data, plus HDF5's metadata: 4 KiB per dataset (its object header and, for a new group,
  // the group's header, B-tree node and heap, in HDF5's 2 KiB blocks), twice the root group's
  // name heap (HDF5 moves it to a block twice as large when it fills; ~32 bytes a name) and
  // 64 KiB for B-tree splits and the rest.
  std::uint64_t bytes = 65536 + 64 * (steps_.size() + static_cast<std::uint64_t>(mesh_version_));
  for (const Pending& p : pending_)
    bytes += 8 * std::visit([](const auto& v) { return v.size(); }, p.values) + 4096;
  attach();
  reserve(bytes);
  const std::string file_name = filePath();
  for (const Pending& p : pending_)
    std::visit(
        [&](const auto& v) {
          using T = typename std::decay_t<decltype(v)>::value_type;
          writeDatasetOrFail(file_, file_name, p.path, std::span<const T>(v), p.columns);
        },
        p.values);
  pending_.clear();
  detach();
}

void FieldSeriesWriter::setMesh(std::span<const double> points, Topology topology,
                                std::span<const std::int64_t> cells) {
  if (!open_) throw std::runtime_error("FieldSeriesWriter: setMesh before open");
  topology_ = topology;
  int k = nodesPerCell(topology);
  n_points_ = points.size() / 3;
  std::string base = "/mesh/" + std::to_string(mesh_version_++);
  mesh_points_ = writeDataset(base + "/points", points, 3);
  if (topology == Topology::Polyvertex) {
    std::vector<std::int64_t> ids(n_points_);
    std::iota(ids.begin(), ids.end(), std::int64_t{0});
    n_cells_ = n_points_;
    mesh_cells_ = writeDataset(base + "/cells", std::span<const std::int64_t>(ids), 1);
  } else {
    n_cells_ = cells.size() / k;
    mesh_cells_ = writeDataset(base + "/cells", cells, k);
  }
  if (in_step_ && steps_.back().points.empty()) {
    steps_.back().points = mesh_points_;
    steps_.back().cells = mesh_cells_;
    steps_.back().n_points = n_points_;
    steps_.back().n_cells = n_cells_;
  }
  if (!in_step_) writePending();  // a fixed mesh: written now
}

void FieldSeriesWriter::beginStep(double time) {
  if (!open_) throw std::runtime_error("FieldSeriesWriter: beginStep before open");
  steps_.push_back(Step{time, mesh_points_, mesh_cells_, n_points_, n_cells_, {}});
  in_step_ = true;
}

void FieldSeriesWriter::pointField(const std::string& name, std::span<const double> values, int components) {
  Step& s = steps_.back();
  if (values.size() != s.n_points * components)
    throw std::runtime_error("FieldSeriesWriter: field " + name + " has " + std::to_string(values.size()) +
                             " values for " + std::to_string(s.n_points) + " points");
  std::string path = "/step_" + std::to_string(steps_.size() - 1) + "/" + name;
  s.attributes.push_back({name, writeDataset(path, values, components), components, false});
}

void FieldSeriesWriter::cellField(const std::string& name, std::span<const double> values, int components) {
  Step& s = steps_.back();
  std::string path = "/step_" + std::to_string(steps_.size() - 1) + "/" + name;
  s.attributes.push_back({name, writeDataset(path, values, components), components, true});
}

void FieldSeriesWriter::endStep() {
  // Closed until the next output (readers open it meanwhile); the XDMF names this step only
  // once its data are in the closed file.
  in_step_ = false;
  writePending();
  writeXdmf();
}

void FieldSeriesWriter::writeXdmf() const {
  std::filesystem::path final_path = std::filesystem::path(dir_) / (name_ + ".xdmf");
  std::filesystem::path tmp = final_path;
  tmp += ".tmp";
  {
    std::ofstream x(tmp);
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"" << name_ << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    int k = nodesPerCell(topology_);
    for (std::size_t i = 0; i < steps_.size(); ++i) {
      const Step& s = steps_[i];
      const std::string tbuf = fmt::format("{:.17g}", s.time);
      x << "   <Grid Name=\"step_" << i << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << tbuf << "\"/>\n"
        << "    <Topology TopologyType=\"" << topologyName(topology_) << "\" NumberOfElements=\"" << s.n_cells
        << "\"" << (topology_ == Topology::Polyvertex ? " NodesPerElement=\"1\"" : "") << ">\n"
        << "     <DataItem Dimensions=\"" << s.n_cells << " " << k
        << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << h5_name_ << ":" << s.cells
        << "</DataItem>\n    </Topology>\n"
        << "    <Geometry GeometryType=\"XYZ\">\n     <DataItem Dimensions=\"" << s.n_points
        << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5_name_ << ":" << s.points
        << "</DataItem>\n    </Geometry>\n";
      for (const Attribute& a : s.attributes) {
        std::size_t rows = a.cell ? s.n_cells : s.n_points;
        x << "    <Attribute Name=\"" << a.name << "\" AttributeType=\"" << (a.components == 3 ? "Vector" : "Scalar")
          << "\" Center=\"" << (a.cell ? "Cell" : "Node") << "\">\n     <DataItem Dimensions=\"" << rows;
        if (a.components != 1) x << " " << a.components;
        x << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5_name_ << ":" << a.dataset
          << "</DataItem>\n    </Attribute>\n";
      }
      x << "   </Grid>\n";
    }
    x << "  </Grid>\n </Domain>\n</Xdmf>\n";
    errno = 0;
    x.close();
    if (!x) {
      // A truncated XDMF never replaces the complete one.
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      writeFailed(tmp.string(), "the XDMF file could not be written");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, final_path, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + final_path.string() + ": " + ec.message());
}

void FieldSeriesWriter::close() {
  if (file_.valid() && file_.close() >= 0) {
    std::error_code ec;
    std::filesystem::remove(writingMarker(filePath()), ec);
  }
  open_ = false;
  pending_.clear();
  in_step_ = false;
}

}  // namespace floe
