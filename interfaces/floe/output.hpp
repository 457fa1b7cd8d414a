// Field output shared by all modules: one HDF5 file and one XDMF file per module instance,
// DIR/<name>_fields.h5 and DIR/<name>.xdmf, a temporal collection that ParaView opens
// directly. The HDF5 file is closed after each output step (and reopened, without HDF5's file
// lock, for the next one), and the XDMF is replaced after it: between outputs both are
// complete, so ParaView or h5py open a running run, and a run that dies leaves a readable
// file up to its last output.
// An output's datasets are kept until endStep() (or setMesh() of a fixed mesh) and then
// written at once, into disk space reserved for them first (posix_fallocate of their bytes
// plus a margin for HDF5's metadata): a full disk or a file-size limit then fails the
// reservation, before the file is touched, and the file stays as its last output left it.
#pragma once

#include "floe/h5.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace floe {

enum class Topology { Polyvertex, Triangle, Quadrilateral, Hexahedron };

class FieldSeriesWriter {
 public:
  FieldSeriesWriter() = default;
  ~FieldSeriesWriter();
  FieldSeriesWriter(const FieldSeriesWriter&) = delete;
  FieldSeriesWriter& operator=(const FieldSeriesWriter&) = delete;

  // Opens DIR/<name>_fields.h5; the XDMF file is rewritten at every endStep(). Without a
  // restored state (see restore()) the file is created (truncated) and open() returns Fresh:
  // the caller then writes its fixed mesh. After restore() it reopens the checkpointed file
  // instead, drops any output written after the checkpoint and continues from there; it
  // returns Resumed (the mesh is already in the file).
  enum class Opened { Fresh, Resumed };
  Opened open(const std::string& dir, const std::string& name);
  bool isOpen() const { return open_; }

  // Restart support. snapshot(): the writer's state (outputs written so far) as text, for a
  // module checkpoint: "" when nothing was written yet, and the restored state itself between
  // restore() and the next open(), so that a checkpoint taken there loses nothing.
  // restore(): closes the file and keeps a checkpoint's snapshot for the next open() (where
  // the output directory and instance name are known); "" means nothing had been written.
  std::string snapshot() const;
  void restore(const std::string& snapshot);
  // Reopens DIR/<name>_fields.h5 from a snapshot now (what open() does after restore()).
  void resume(const std::string& dir, const std::string& name, const std::string& snapshot);

  // Geometry and topology. Called once for a fixed mesh (before the first beginStep), or
  // inside a step for a mesh that moves (hull). points: 3 per point; cells: nodes_per_cell
  // indices per cell (ignored for Polyvertex).
  void setMesh(std::span<const double> points, Topology topology,
               std::span<const std::int64_t> cells = {});

  void beginStep(double time);
  // Values per point (components 1 or 3), or per cell.
  void pointField(const std::string& name, std::span<const double> values, int components);
  void cellField(const std::string& name, std::span<const double> values, int components);
  void endStep();
  void close();

 private:
  struct Attribute { std::string name; std::string dataset; int components; bool cell; };
  struct Step { double time; std::string points; std::string cells; std::size_t n_points;
                std::size_t n_cells; std::vector<Attribute> attributes; };

  // A dataset of the output under way, kept until writePending().
  struct Pending { std::string path; std::variant<std::vector<double>, std::vector<std::int64_t>> values; int columns; };
  std::string writeDataset(const std::string& path, std::span<const double> values, int columns);
  std::string writeDataset(const std::string& path, std::span<const std::int64_t> values, int columns);
  // Reserves the disk space of the kept datasets, writes them and closes the file.
  void writePending();
  void reserve(std::uint64_t bytes);
  void writeXdmf() const;
  // The HDF5 file of an open series: reopened for writing (attach) and closed after each
  // output step (detach).
  void attach();
  void detach();
  std::string filePath() const;  // DIR/<name>_fields.h5 of the open series

  bool open_ = false;    // a series is open (its file may be closed between outputs)
  h5::Id file_;  // while attached
  std::string dir_, name_, h5_name_;
  Topology topology_ = Topology::Polyvertex;
  std::string mesh_points_, mesh_cells_;
  std::size_t n_points_ = 0, n_cells_ = 0;
  int mesh_version_ = 0;
  std::vector<Step> steps_;
  std::vector<Pending> pending_;
  bool in_step_ = false;  // between beginStep() and endStep()
  std::string restored_;  // snapshot kept by restore() until the next open()
};

}  // namespace floe
