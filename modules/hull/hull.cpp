#include "hull.hpp"

#include <fmt/format.h>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "floe/cells.hpp"
#include "floe/checkpoint.hpp"
#include "floe/vec3.hpp"
#include "lindqvist.hpp"

namespace floe::hull {

double LoadStats::stddev() const {
  if (contact_steps == 0) return 0.0;
  double m = mean();
  return std::sqrt(std::max(0.0, sum2 / contact_steps - m * m));
}

void forceAndMoment(std::span<const double> pts, std::span<const double> f, const std::array<double, 3>& r,
                    std::array<double, 3>& F, std::array<double, 3>& M) {
  const Vec3 ref = toVec3(r);
  Vec3 Fs = Vec3::Zero(), Ms = Vec3::Zero();
  for (std::size_t i = 0; 3 * i + 2 < f.size() && 3 * i + 2 < pts.size(); ++i) {
    const auto fi = vec3At(&f[3 * i]);
    Fs += fi;
    Ms += (vec3At(&pts[3 * i]) - ref).cross(fi);
  }
  F = toArray(Fs);
  M = toArray(Ms);
}

namespace {
std::array<double, 3> arr3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }
}  // namespace

HullConfig parseHullConfig(const Params& p) {
  HullConfig c;
  c.geometry = p.choice("geometry", "bow", {"bow", "stl"});
  if (c.geometry == "bow") {
    BowParams& b = c.bow;
    if (p.has("bow")) {
      Params q = p.child("bow");
      b.length = q.number("length", b.length, Range::positive());
      b.breadth = q.number("breadth", b.breadth, Range::positive());
      b.depth = q.number("depth", b.depth, Range::positive());
      b.bow_length = q.number("bow_length", b.bow_length, Range::positive());
      b.draft = q.number("draft", b.draft, Range::positive());
      b.stem_angle_deg = q.number("stem_angle_deg", b.stem_angle_deg, {0, 90, true, true});
      b.waterline_angle_deg = q.number("waterline_angle_deg", b.waterline_angle_deg, {0, 90, true, true});
      auto d = q.numbers("divisions", {double(b.divisions_long), double(b.divisions_vert)}, 2, Range::closed(1, 1000));
      if (d[0] != std::floor(d[0]) || d[1] != std::floor(d[1])) q.fail("divisions", "must be two integers");
      b.divisions_long = int(d[0]);
      b.divisions_vert = int(d[1]);
      b.parallel_midbody_length_m = q.number("parallel_midbody_length_m", 0.0, Range::nonNegative());
      if (!(b.draft < b.depth)) q.fail("draft", "must be less than depth (the deck is above the waterline)");
      double x_keel = -b.draft / std::tan(b.stem_angle_deg * 3.14159265358979323846 / 180.0);
      if (!(x_keel > -b.bow_length))
        q.fail("stem_angle_deg", "the stem reaches the keel at x = " + std::to_string(x_keel) +
                                     " m, aft of bow_length; increase bow_length or the stem angle");
    }
  } else {
    Params q = p.child("stl");
    c.stl_file = q.string("file");
    std::string units = q.choice("units", "m", {"m", "cm", "mm", "in", "ft"});
    c.stl_scale = units == "m" ? 1.0 : units == "cm" ? 0.01 : units == "mm" ? 0.001 : units == "in" ? 0.0254 : 0.3048;
    c.stl_origin = arr3(q.numbers("origin", {0, 0, 0}, 3));
    c.stl_rotation_deg = arr3(q.numbers("rotation_deg", {0, 0, 0}, 3));
  }
  c.start_position = arr3(p.numbers("start_position", {0, 0, 0}, 3));
  c.heading = arr3(p.numbers("heading", {1, 0, 0}, 3));
  const double hn = toVec3(c.heading).norm();
  if (!(hn > 0)) p.fail("heading", "must be a non-zero direction");
  for (double& h : c.heading) h /= hn;
  bool kn = p.has("speed_knots"), ms = p.has("speed_m_per_s");
  if (kn && ms) p.fail("speed_knots", "give either speed_knots or speed_m_per_s, not both");
  if (kn) c.speed = p.number("speed_knots", Range::nonNegative()) * kKnot;
  else if (ms) c.speed = p.number("speed_m_per_s", Range::nonNegative());
  else p.fail("speed_knots", "required: the surge speed (speed_knots or speed_m_per_s)");
  c.moment_reference = arr3(p.numbers("moment_reference", {0, 0, 0}, 3));
  c.contact_threshold_N = p.number("contact_threshold_N", 0.0, Range::nonNegative());
  if (p.has("stem_region_m")) c.stem_region_m = p.number("stem_region_m", Range::positive());
  return c;
}

TriMesh buildHullMesh(const HullConfig& c) {
  TriMesh m;
  if (c.geometry == "bow") {
    m = buildBow(c.bow);
    requireValid(m, "parametric bow");
  } else {
    m = readStl(c.stl_file);
    requireValid(m, "STL file " + c.stl_file);  // checked in file coordinates (a mirroring rotation is impossible)
    transform(m, c.stl_scale, c.stl_origin, c.stl_rotation_deg);
  }
  return m;
}

Description Hull::describe() const {
  Description d;
  d.kind = "hull";
  d.summary = "rigid triangle hull (parametric icebreaker bow or STL) in prescribed surge; sums the ice load";
  d.meshes = {{"surface",
               {{"position", 3, true, FieldTiming::State, false, "m"},
                {"force", 3, false, FieldTiming::Response, true, "N"}}}};
  d.results = {"mean_ice_force_x_N", "max_ice_force_x_N", "std_ice_force_x_N", "mean_ice_resistance_N",
               "max_ice_resistance_N", "std_ice_resistance_N", "ice_contact_time_s",
               "time_averaged_ice_resistance_N", "first_ice_contact_s", "hull_triangles",
               "hull_volume_m3", "speed_m_per_s",
               // full engagement and the load by region (docs/hull.md)
               "steady_ice_resistance_N", "steady_ice_resistance_std_N", "steady_window_s",
               "hull_bow_length_m", "hull_parallel_midbody_length_m", "resistance_by_region_N",
               "resistance_by_region_window_s",
               // with an `ice:` block: Riska et al. (1997)
               "riska_total_N", "riska_bow_length_m", "riska_parallel_midbody_length_m"};
  // With an `ice:` block: Lindqvist (1989) for this hull, speed and ice (`floe lindqvist` looks
  // for a module that declares lindqvist_total_N).
  for (const char* k : kLindqvistKeyNames)
    if (std::string(k) != "speed_m_per_s") d.results.push_back(k);
  return d;
}

void Hull::configure(const Params& p) {
  c_ = parseHullConfig(p);
  if (c_.geometry == "stl") {
    std::ifstream f(c_.stl_file);
    if (!f) p.fail("stl", "STL file " + c_.stl_file + " cannot be opened (relative paths are from the working directory)");
    // Read and checked here (closed, outward normals), so that `floe check --quick` finds a
    // broken file too: a hull mesh is small.
    try {
      buildHullMesh(c_);
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& e) {
      p.fail("stl", e.what());
    }
  }
  stem_region_m_ = c_.stem_region_m;
  // Lindqvist's inputs: the ice from `ice:`, the hull's main dimensions and angles from `bow`
  // (or, for an STL hull, from `lindqvist_hull:`, which a mesh does not carry), the speed.
  lindqvist_on_ = p.has("ice");
  if (!lindqvist_on_) {
    if (p.has("lindqvist_hull")) p.fail("lindqvist_hull", "is used only with an `ice:` block (Lindqvist's inputs)");
    return;
  }
  Params ice = p.child("ice");
  LindqvistInput in = parseLindqvistIce(ice);
  // Riska's L_par: the `ice:` block's, else the hull's own parallel midbody.
  const bool lpar_given = ice.has("parallel_midbody_length_m");
  const double lpar = lpar_given ? ice.number("parallel_midbody_length_m", Range::nonNegative()) : 0.0;
  if (stem_region_m_ < 0) stem_region_m_ = in.ice_thickness_m;  // Lindqvist's crushing zone at the stem
  riska_in_ = RiskaInput{};
  if (c_.geometry == "bow") {
    if (p.has("lindqvist_hull")) p.fail("lindqvist_hull", "only for geometry: stl (a bow gives its own dimensions)");
    in.length_m = c_.bow.length;
    in.breadth_m = c_.bow.breadth;
    in.draft_m = c_.bow.draft;
    in.stem_angle_deg = c_.bow.stem_angle_deg;
    in.waterline_angle_deg = c_.bow.waterline_angle_deg;
    riska_in_.bow_length_m = c_.bow.bow_length;
    riska_in_.parallel_midbody_length_m = lpar_given ? lpar : c_.bow.parallel_midbody_length_m;
  } else {
    if (!p.has("lindqvist_hull"))
      p.fail("lindqvist_hull", "required with `ice:` for an STL hull: {length, breadth, draft, stem_angle_deg, waterline_angle_deg}");
    Params q = p.child("lindqvist_hull");
    in.length_m = q.number("length", Range::positive());
    in.breadth_m = q.number("breadth", Range::positive());
    in.draft_m = q.number("draft", Range::positive());
    in.stem_angle_deg = q.number("stem_angle_deg", {0, 90, true, true});
    in.waterline_angle_deg = q.number("waterline_angle_deg", {0, 90, true, true});
    // Riska's L_bow and L_par: given, or from the mesh's waterline (stem to the first section
    // at full breadth; the length at full breadth)
    const WaterlineGeometry wl = waterlineGeometry(buildHullMesh(c_), c_.heading);
    if (q.has("bow_length")) riska_in_.bow_length_m = q.number("bow_length", Range::positive());
    else if (wl.ok && wl.bowLength() > 0) riska_in_.bow_length_m = wl.bowLength();
    else q.fail("bow_length", "required: the plane z = 0 of this STL hull has no waterline to measure the bow length from (Riska's L_bow)");
    riska_in_.parallel_midbody_length_m = lpar_given ? lpar : (wl.ok ? wl.parallelLength() : 0.0);
  }
  in.speed_m_per_s = c_.speed;
  try {
    lindqvist_ = lindqvist(in);
  } catch (const std::invalid_argument& e) {
    p.fail("ice", e.what());
  }
  shareShipAndIce(riska_in_, in);
  try {
    riska_ = riska(riska_in_);
  } catch (const std::invalid_argument& e) {
    p.fail("ice", e.what());
  }
}

void Hull::setup() {
  local_ = buildHullMesh(c_);
  force_in_.assign(local_.points.size(), 0.0);
  steps_done_ = 0;
  wl_ = waterlineGeometry(local_, c_.heading);
  region_.clear();
  if (stem_region_m_ > 0) region_ = hullRegions(local_, c_.heading, stem_region_m_);
}

double Hull::steadyWindowStart() const {
  const double inf = std::numeric_limits<double>::infinity();
  if (first_contact_step_ < 0 || !wl_.ok || !(c_.speed > 0)) return inf;
  return double(first_contact_step_) * dt_ + wl_.bowLength() / c_.speed;
}

std::array<double, 3> Hull::originAt(double t) const {
  return {c_.start_position[0] + c_.speed * t * c_.heading[0], c_.start_position[1] + c_.speed * t * c_.heading[1],
          c_.start_position[2] + c_.speed * t * c_.heading[2]};
}

std::vector<double> Hull::positionsAt(double t) const {
  auto o = originAt(t);
  std::vector<double> p = local_.points;
  for (std::size_t i = 0; i < p.size(); ++i) p[i] += o[i % 3];
  return p;
}

CouplingMesh Hull::couplingMesh(const std::string& mesh) {
  if (mesh != "surface") throw std::runtime_error("hull has no mesh " + mesh);
  CouplingMesh m;
  m.points = positionsAt(0.0);
  m.cell_type = floe::cells::name(floe::cells::CellType::Tri3);  // the triangles (PD adopts them for contact)
  m.cells = local_.triangles;
  return m;
}

void Hull::readData(const std::string& mesh, const std::string& field, std::span<const double> v) {
  if (mesh != "surface" || field != "force") throw std::runtime_error("hull reads no " + mesh + "." + field);
  if (v.size() != force_in_.size())
    throw std::runtime_error("hull surface.force: got " + std::to_string(v.size()) + " values, expected " +
                             std::to_string(force_in_.size()));
  std::copy(v.begin(), v.end(), force_in_.begin());
}

void Hull::advance(const StepInfo& step) {
  // The force read for step n acts on the vertices at t_n.
  std::vector<double> pts = positionsAt(step.time);
  auto o = originAt(step.time);
  std::array<double, 3> ref{o[0] + c_.moment_reference[0], o[1] + c_.moment_reference[1], o[2] + c_.moment_reference[2]};
  forceAndMoment(pts, force_in_, ref, F_, M_);
  const Vec3 heading = toVec3(c_.heading);
  const double mag = toVec3(F_).norm();
  double res = 0;  // the resistance of this step (0 without contact)
  std::array<double, kRegionCount> share{};
  if (mag > c_.contact_threshold_N) {
    if (first_contact_step_ < 0) first_contact_step_ = static_cast<std::int64_t>(step.step);
    fx_.add(F_[0]);
    res = -toVec3(F_).dot(heading);
    resistance_.add(res);
    // the same resistance vertex by vertex, summed by region
    for (std::size_t i = 0; i < region_.size() && 3 * i + 2 < force_in_.size(); ++i)
      share[static_cast<int>(region_[i])] -= vec3At(&force_in_[3 * i]).dot(heading);
  }
  if (first_contact_step_ >= 0) {
    for (int k = 0; k < kRegionCount; ++k) region_all_[k] += share[k];
    if (double(step.step) * dt_ >= steadyWindowStart()) {  // full engagement: to the end of the run
      if (steady_first_step_ < 0) steady_first_step_ = static_cast<std::int64_t>(step.step);
      steady_.add(res);
      for (int k = 0; k < kRegionCount; ++k) region_steady_[k] += share[k];
    }
  }
  steps_done_ = step.step + 1;
}

void Hull::writeData(const std::string& mesh, const std::string& field, std::span<double> v) {
  if (mesh != "surface" || field != "position") throw std::runtime_error("hull writes no " + mesh + "." + field);
  std::vector<double> p = positionsAt(double(steps_done_) * dt_);  // State: t_n (t_{n+1} after advance)
  std::copy(p.begin(), p.begin() + std::min(p.size(), v.size()), v.begin());
}

void Hull::scalars(Scalars& out) const {
  out.set("ice_force_x_N", F_[0]);
  out.set("ice_force_y_N", F_[1]);
  out.set("ice_force_z_N", F_[2]);
  out.set("ice_moment_x_Nm", M_[0]);
  out.set("ice_moment_y_Nm", M_[1]);
  out.set("ice_moment_z_Nm", M_[2]);
  out.set("hull_x_m", originAt(double(steps_done_) * dt_)[0]);
}

void Hull::writeOutput(const OutputRequest& r) {
  if (!writer_.isOpen()) writer_.open(r.dir, r.name);  // resumes a restored checkpoint's file
  std::vector<double> pts = positionsAt(r.time);
  // The mesh first: beginStep takes the current mesh for the step (set after it, the step would
  // keep the previous output's hull position).
  writer_.setMesh(pts, Topology::Triangle, local_.triangles);
  writer_.beginStep(r.time);
  writer_.pointField("force", force_in_, 3);
  writer_.endStep();
  if (r.last) writer_.close();
}

std::map<std::string, double> Hull::finalize() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  bool any = fx_.contact_steps > 0;
  std::map<std::string, double> r{{"mean_ice_force_x_N", any ? fx_.mean() : 0.0},
          {"max_ice_force_x_N", any ? fx_.max : 0.0},
          {"std_ice_force_x_N", any ? fx_.stddev() : 0.0},
          {"mean_ice_resistance_N", any ? resistance_.mean() : 0.0},
          {"max_ice_resistance_N", any ? resistance_.max : 0.0},
          {"std_ice_resistance_N", any ? resistance_.stddev() : 0.0},
          {"ice_contact_time_s", dt_ > 0 ? double(fx_.contact_steps) * dt_ : nan},
          // The paper's "average ice force during the period of ship-ice interaction" (Table 5):
          // every step from the first contact to the end, steps without contact as zero.
          {"time_averaged_ice_resistance_N",
           any && steps_done_ > static_cast<std::uint64_t>(first_contact_step_)
               ? resistance_.sum / double(steps_done_ - static_cast<std::uint64_t>(first_contact_step_))
               : 0.0},
          {"first_ice_contact_s", any ? double(first_contact_step_) * dt_ : nan},
          {"hull_triangles", double(local_.triangleCount())},
          {"hull_volume_m3", signedVolume(local_)},
          {"speed_m_per_s", c_.speed}};
  if (lindqvist_on_) {
    for (const auto& [k, v] : lindqvistKeys(lindqvist_)) r[k] = v;
    r["riska_total_N"] = riska_.total_N;
    r["riska_bow_length_m"] = riska_in_.bow_length_m;
    r["riska_parallel_midbody_length_m"] = riska_in_.parallel_midbody_length_m;
  }
  // Full engagement (docs/hull.md): from first contact + bow length / speed to the end of the
  // run, every step (no contact: 0). Null when the run ends before the window opens.
  // Summary keys "a[i]" form a JSON array a, "a/b" an object a (floe/json.hpp).
  const bool steady = steady_.contact_steps > 0;
  const double end_s = double(steps_done_) * dt_;
  r["steady_ice_resistance_N"] = steady ? steady_.mean() : nan;
  r["steady_ice_resistance_std_N"] = steady ? steady_.stddev() : nan;
  if (steady) {
    r["steady_window_s[0]"] = double(steady_first_step_) * dt_;
    r["steady_window_s[1]"] = end_s;
  } else {
    r["steady_window_s"] = nan;
  }
  r["hull_bow_length_m"] = wl_.ok ? wl_.bowLength() : nan;
  r["hull_parallel_midbody_length_m"] = wl_.ok ? wl_.parallelLength() : nan;
  // By region: over the steady window, or over the whole contact period without one.
  if (!region_.empty()) {
    const std::uint64_t first = static_cast<std::uint64_t>(std::max<std::int64_t>(first_contact_step_, 0));
    const std::uint64_t n_all = any && steps_done_ > first ? steps_done_ - first : 0;
    if (steady || n_all > 0) {
      const auto& sums = steady ? region_steady_ : region_all_;
      const double n = steady ? double(steady_.contact_steps) : double(n_all);
      std::array<bool, kRegionCount> present{true, true, false, false};
      for (Region g : region_) present[static_cast<int>(g)] = true;
      for (int k = 0; k < kRegionCount; ++k)
        if (present[k]) r[std::string("resistance_by_region_N/") + kRegionNames[k]] = sums[k] / n;
      r["resistance_by_region_window_s[0]"] = double(steady ? steady_first_step_ : first_contact_step_) * dt_;
      r["resistance_by_region_window_s[1]"] = end_s;
    } else {
      r["resistance_by_region_N"] = nan;
      r["resistance_by_region_window_s"] = nan;
    }
  }
  return r;
}

// Everything that changes after initialize(): the step counter (the hull's time), the force
// last read (written with the fields), F and M of the last step, the contact statistics and
// the field writer. Refused for another hull mesh or dt.
void Hull::saveCheckpoint(const std::string& path) const {
  CheckpointWriter w(path, "floe-hull");
  w.integer("hull_vertices", static_cast<std::int64_t>(local_.vertexCount()));
  w.integer("hull_triangles", static_cast<std::int64_t>(local_.triangleCount()));
  w.integer("steps_done", static_cast<std::int64_t>(steps_done_));
  w.put("dt", dt_);
  w.put("force_in", force_in_);
  w.scalar("force_x_N", F_[0]);
  w.scalar("force_y_N", F_[1]);
  w.scalar("force_z_N", F_[2]);
  w.scalar("moment_x_Nm", M_[0]);
  w.scalar("moment_y_Nm", M_[1]);
  w.scalar("moment_z_Nm", M_[2]);
  w.integer("fx_contact_steps", static_cast<std::int64_t>(fx_.contact_steps));
  w.integer("resistance_contact_steps", static_cast<std::int64_t>(resistance_.contact_steps));
  w.scalar("fx_sum_N", fx_.sum);
  w.scalar("fx_sum2_N2", fx_.sum2);
  w.scalar("fx_max_N", fx_.max);
  w.scalar("resistance_sum_N", resistance_.sum);
  w.scalar("resistance_sum2_N2", resistance_.sum2);
  w.scalar("resistance_max_N", resistance_.max);
  w.integer("first_contact_step", first_contact_step_);
  w.integer("steady_contact_steps", static_cast<std::int64_t>(steady_.contact_steps));
  w.integer("steady_first_step", steady_first_step_);
  w.scalar("steady_sum_N", steady_.sum);
  w.scalar("steady_sum2_N2", steady_.sum2);
  w.scalar("steady_max_N", steady_.max);
  for (int k = 0; k < kRegionCount; ++k) {
    w.scalar(std::string("region_all_") + kRegionNames[k], region_all_[k]);
    w.scalar(std::string("region_steady_") + kRegionNames[k], region_steady_[k]);
  }
  w.putText("fields", writer_.snapshot());
  w.commit();
}

void Hull::restoreCheckpoint(const std::string& path) {
  CheckpointReader r(path, "floe-hull");
  // The layouts of the positional arrays written before issue 14 ("first_contact_step" was a
  // one-value array of that name, read as the named entry).
  const CheckpointLegacy shape(r, "shape", {"hull_vertices", "hull_triangles", "steps_done"});
  const CheckpointLegacy fm(r, "force_moment",
                           {"force_x_N", "force_y_N", "force_z_N", "moment_x_Nm", "moment_y_Nm", "moment_z_Nm"});
  const CheckpointLegacy counts(r, "contact_steps", {"fx_contact_steps", "resistance_contact_steps"});
  const CheckpointLegacy stats(r, "stats", {"fx_sum_N", "fx_sum2_N2", "fx_max_N", "resistance_sum_N",
                                            "resistance_sum2_N2", "resistance_max_N"});
  const CheckpointLegacy steady_n(r, "steady_steps", {"steady_contact_steps", "steady_first_step"});
  const CheckpointLegacy steady_s(r, "steady_stats", {"steady_sum_N", "steady_sum2_N2", "steady_max_N"});
  std::vector<std::string> region_names;
  for (const char* prefix : {"region_all_", "region_steady_"})
    for (int k = 0; k < kRegionCount; ++k) region_names.push_back(prefix + std::string(kRegionNames[k]));
  const CheckpointLegacy regions(r, "region_sums", region_names);
  if (!shape.has("hull_vertices")) throw std::runtime_error("hull: checkpoint " + path + " has no mesh shape");
  const std::int64_t vertices = shape.integer("hull_vertices"), triangles = shape.integer("hull_triangles");
  if (vertices != static_cast<std::int64_t>(local_.vertexCount()) ||
      triangles != static_cast<std::int64_t>(local_.triangleCount()))
    throw std::runtime_error("hull: checkpoint " + path + " was written for a hull of " + std::to_string(vertices) +
                             " vertices and " + std::to_string(triangles) + " triangles; this scene's hull has " +
                             std::to_string(local_.vertexCount()) + " vertices and " +
                             std::to_string(local_.triangleCount()) +
                             " triangles: restart with the scene the checkpoint was written with");
  const double dt = r.scalar("dt");
  if (dt != dt_) {
    const std::string buf = fmt::format(
        "hull: checkpoint {} was written with dt = {:.17g} s; this run has dt = {:.17g} s", path.c_str(), dt, dt_);
    throw std::runtime_error(buf);
  }
  steps_done_ = static_cast<std::uint64_t>(shape.integer("steps_done"));
  r.get("force_in", force_in_);
  F_ = {fm.scalar("force_x_N"), fm.scalar("force_y_N"), fm.scalar("force_z_N")};
  M_ = {fm.scalar("moment_x_Nm"), fm.scalar("moment_y_Nm"), fm.scalar("moment_z_Nm")};
  fx_.contact_steps = static_cast<std::size_t>(counts.integer("fx_contact_steps"));
  resistance_.contact_steps = static_cast<std::size_t>(counts.integer("resistance_contact_steps"));
  fx_.sum = stats.scalar("fx_sum_N"), fx_.sum2 = stats.scalar("fx_sum2_N2"), fx_.max = stats.scalar("fx_max_N");
  resistance_.sum = stats.scalar("resistance_sum_N"), resistance_.sum2 = stats.scalar("resistance_sum2_N2");
  resistance_.max = stats.scalar("resistance_max_N");
  if (!r.has("first_contact_step"))
    throw std::runtime_error("hull: checkpoint " + path + " has no first_contact_step (written by an older floe-hull)");
  first_contact_step_ = r.integer("first_contact_step");
  if (!steady_n.has("steady_contact_steps") || !regions.has(region_names.front()))
    throw std::runtime_error("hull: checkpoint " + path + " has no steady-window statistics (written by an older floe-hull)");
  steady_.contact_steps = static_cast<std::size_t>(steady_n.integer("steady_contact_steps"));
  steady_first_step_ = steady_n.integer("steady_first_step");
  steady_.sum = steady_s.scalar("steady_sum_N"), steady_.sum2 = steady_s.scalar("steady_sum2_N2");
  steady_.max = steady_s.scalar("steady_max_N");
  for (int k = 0; k < kRegionCount; ++k) {
    region_all_[k] = regions.scalar(region_names[k]);
    region_steady_[k] = regions.scalar(region_names[kRegionCount + k]);
  }
  if (writer_.isOpen()) writer_.close();
  writer_.restore(r.text("fields"));  // resumed at the next writeOutput
}

}  // namespace floe::hull
