// DIR/traffic.h5 (floe run --record): every field block a module received and sent, step by
// step, so that `floe replay` can feed one module its recorded inputs and compare its outputs.
// Layout, per module instance:
//   /<instance>                   attributes: exec, initialize (fields asked for at INITIALIZE),
//                                 global_text (names of the global sums), setup (mesh calls)
//   /<instance>/in/<block>        [step, values]   inputs of step n (STEP message blocks)
//   /<instance>/out/<block>       [row, values]    row 0: the INITIALIZE reply, row n+1: step n
//   /<instance>/mesh/<mesh>/...   points, cells (int64; doubles in recordings made before
//                                 protocol version 2, still read), cell_type of a mesh handed over
//                                 by SET_MESH
// Root attributes: scene, dt, steps (the steps recorded).
#pragma once

#include "floe/h5.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace floe::orch {

class TrafficWriter {
 public:
  TrafficWriter() = default;
  ~TrafficWriter();
  TrafficWriter(const TrafficWriter&) = delete;
  TrafficWriter& operator=(const TrafficWriter&) = delete;

  void create(const std::string& path, const std::string& scene, double dt);
  bool isOpen() const { return file_.valid(); }
  void setText(const std::string& instance, const std::string& key, const std::string& text);
  void setMesh(const std::string& instance, const std::string& mesh, std::span<const double> points,
               std::span<const std::int64_t> cells, const std::string& cell_type);
  // Appends row `row` of /<instance>/<dir>/<block> (rows must come in order 0, 1, ...).
  void append(const std::string& instance, const std::string& dir, const std::string& block, int components,
              std::span<const double> values, std::uint64_t row);
  void setSteps(std::uint64_t steps);
  void close();

 private:
  struct Set { std::string path; h5::Id id; std::size_t width; };
  Set& set(const std::string& path, int components, std::size_t n);
  h5::Id file_;
  std::vector<Set> sets_;
  std::string path_;
};

class TrafficReader {
 public:
  explicit TrafficReader(const std::string& path);
  ~TrafficReader();
  TrafficReader(const TrafficReader&) = delete;
  TrafficReader& operator=(const TrafficReader&) = delete;

  double dt() const { return dt_; }
  std::uint64_t steps() const { return steps_; }
  std::string scene() const { return scene_; }
  bool hasInstance(const std::string& instance) const;
  std::string text(const std::string& instance, const std::string& key) const;
  std::vector<std::string> blocks(const std::string& instance, const std::string& dir) const;
  std::vector<std::string> meshes(const std::string& instance) const;
  int components(const std::string& instance, const std::string& dir, const std::string& block) const;
  std::uint64_t rows(const std::string& instance, const std::string& dir, const std::string& block) const;
  std::vector<double> row(const std::string& instance, const std::string& dir, const std::string& block,
                          std::uint64_t row) const;
  void mesh(const std::string& instance, const std::string& mesh, std::vector<double>& points,
            std::vector<std::int64_t>& cells, std::string& cell_type) const;

 private:
  h5::Id file_;
  std::string path_, scene_;
  double dt_ = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace floe::orch
