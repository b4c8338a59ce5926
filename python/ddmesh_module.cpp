// ddmesh in Python: the Simulation's frames as numpy arrays, motions written in Python, and
// the command line's writers. Every array the module hands out is a read-only copy owned by
// Python: it stays valid, and unchanged, however the simulation steps on.
//
// Threads: every C++ stage runs with the GIL released; a Python motion is called on the thread
// that called step(), with the GIL held, once per frame with the whole frame's arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/version.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/io/checkpoint.hpp"
#include "ddmesh/locate/locator.hpp"
#include "ddmesh/motion/motion.hpp"
#include "ddmesh/run/frame_writers.hpp"
#include "ddmesh/run/output_folder.hpp"
#include "ddmesh/run/run.hpp"
#include "ddmesh/scene/scene.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

static_assert(sizeof(ddmesh::Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

// ---- numpy copies -------------------------------------------------------------------------

py::array read_only(py::array a) {
  a.attr("flags").attr("writeable") = false;
  return a;
}

// A (n,) copy of v.
template <typename T>
py::array copy_column(const std::vector<T>& v) {
  py::array_t<T> a(py::ssize_t(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(T));
  return read_only(a);
}

// A (n, K) copy of rows of K values of type T (Vec3 rows as K = 3 doubles).
template <typename T, size_t K, typename Row>
py::array copy_rows(const std::vector<Row>& v) {
  static_assert(sizeof(Row) == K * sizeof(T));
  py::array_t<T> a({py::ssize_t(v.size()), py::ssize_t(K)});
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(Row));
  return read_only(a);
}

py::array copy_points(const std::vector<ddmesh::Vec3>& v) { return copy_rows<double, 3>(v); }

// nlohmann JSON <-> Python objects, through Python's json module.
py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// ---- positions from Python ----------------------------------------------------------------

// #V positions from an array-like of shape (V, 3) with real values; throws ValueError naming
// `what` and the problem (the length and finiteness are checked again by move_to).
std::vector<ddmesh::Vec3> positions_from(py::handle obj, size_t vertices, const std::string& what) {
  py::array any = py::module_::import("numpy").attr("asarray")(obj);
  const char kind = any.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::value_error(what + ": dtype " + std::string(py::str(any.dtype())) +
                          " is not a real number type (float64 expected)");
  if (any.ndim() != 2 || any.shape(1) != 3) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < any.ndim(); ++d)
      shape += (d ? ", " : "") + std::to_string(any.shape(d));
    throw py::value_error(what + ": shape " + shape + (any.ndim() == 1 ? ",)" : ")") +
                          " is not (V, 3) with V = " + std::to_string(vertices));
  }
  if (size_t(any.shape(0)) != vertices)
    throw py::value_error(what + ": " + std::to_string(any.shape(0)) +
                          " points given, the frame has " + std::to_string(vertices));
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(any);
  std::vector<ddmesh::Vec3> p(vertices);
  if (vertices)
    std::memcpy(static_cast<void*>(p.data()), a.data(), vertices * sizeof(ddmesh::Vec3));
  for (size_t i = 0; i < vertices; ++i)
    if (!ddmesh::is_finite(p[i]))
      throw py::value_error(what + ": point " + std::to_string(i) + " is not finite");
  return p;
}

// Increasing point indices below `vertices`, from a 1-D integer array-like.
std::vector<uint32_t> kept_from(py::handle obj, size_t vertices) {
  py::array any = py::module_::import("numpy").attr("asarray")(obj);
  if ((any.dtype().kind() != 'i' && any.dtype().kind() != 'u') || any.ndim() != 1)
    throw py::value_error("motion: kept must be a 1-D array of point indices");
  auto a = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(any);
  std::vector<uint32_t> kept(size_t(a.size()));
  for (size_t i = 0; i < kept.size(); ++i) {
    const int64_t v = a.data()[i];
    if (v < 0 || size_t(v) >= vertices || (i > 0 && v <= int64_t(kept[i - 1])))
      throw py::value_error("motion: kept must hold increasing point indices below " +
                            std::to_string(vertices) + " (entry " + std::to_string(i) + ")");
    kept[i] = uint32_t(v);
  }
  return kept;
}

// ---- a frame as numpy arrays --------------------------------------------------------------

// One frame's arrays, copied when the frame is first asked for (see the module's docstring).
struct FrameArrays {
  int index = 0;
  py::array points, ids, object, flags, durability, previous_positions, cells, neighbors, labels;

  FrameArrays(int frame_index, const ddmesh::Frame& f, const std::vector<ddmesh::Vec3>& previous)
      : index(frame_index),
        points(copy_points(f.points.positions)),
        ids(copy_column(f.points.ids)),
        object(copy_column(f.points.object)),
        flags(copy_column(f.points.flags)),
        durability(copy_column(f.points.durability)),
        previous_positions(copy_points(previous)),
        cells(copy_rows<uint32_t, 4>(f.mesh.cells)),
        neighbors(copy_rows<int32_t, 4>(f.mesh.neighbors)),
        labels(copy_column(f.mesh.labels)) {}

  // The frame as ddmesh's VTU has it: tetrahedra (air included), cell data `material`, point
  // data `id`, `object`, `previous_position`.
  py::object to_meshio() const {
    py::module_ meshio = py::module_::import("meshio");
    py::list cell_blocks;
    cell_blocks.append(py::make_tuple("tetra", cells));
    py::dict point_data, cell_data;
    point_data["id"] = ids;
    point_data["object"] = object;
    point_data["previous_position"] = previous_positions;
    py::list material;
    material.append(labels);
    cell_data["material"] = material;
    return meshio.attr("Mesh")(points, cell_blocks, "point_data"_a = point_data,
                               "cell_data"_a = cell_data);
  }
};

class PySimulation;

// The air lattice does not move (the resampler keeps it where the objects are not): positions
// given for its points are replaced by where they are.
void keep_the_lattice(const ddmesh::PointSet& points, std::vector<ddmesh::Vec3>& positions) {
  for (size_t v = 0; v < points.size(); ++v)
    if (points.flags[v] & ddmesh::kLatticePoint) positions[v] = points.positions[v];
}

// The PySimulation whose step() runs on this thread: a Python motion's frame is its frame.
thread_local PySimulation* g_stepping = nullptr;
struct Stepping {
  explicit Stepping(PySimulation* s) { g_stepping = s; }
  ~Stepping() { g_stepping = nullptr; }
};

// A motion written in Python: motion(frame, index) returns the (V, 3) positions of frame
// `index` for the points of `frame` (index - 1), or (positions, kept) to keep only the points
// at the increasing indices `kept`. Called with the GIL held, on the thread of step().
class PythonMotion final : public ddmesh::Motion {
 public:
  explicit PythonMotion(py::object f) : f_(std::move(f)) {}
  ~PythonMotion() override {  // may be destroyed where the GIL is released
    py::gil_scoped_acquire gil;
    f_ = py::object();
  }
  ddmesh::MovedPoints advance(const ddmesh::MotionInput& input) override;

 private:
  py::object f_;
};

// The module's Simulation: a scene's ddmesh::Simulation, its current frame's arrays, the
// metrics of its last step, and the writers of write().
class PySimulation {
 public:
  PySimulation(py::handle scene, int threads, const std::string& locator, py::object motion,
               double grid_density);
  // The simulation of the run folder `dir` at its checkpoint's frame (Simulation.resume).
  static std::unique_ptr<PySimulation> resume(const std::filesystem::path& dir,
                                              std::optional<int> threads);

  // The current frame's arrays, copied once per frame.
  py::object frame() {
    check_idle();
    if (frame_.is_none() || frame_index_ != sim_->index()) {
      frame_ = py::cast(FrameArrays(sim_->index(), sim_->frame(), sim_->previous_positions()));
      frame_index_ = sim_->index();
    }
    return frame_;
  }
  const ddmesh::Frame& cpp_frame() const { return sim_->frame(); }
  int index() const {
    check_idle();
    return sim_->index();
  }
  py::object metrics() const { return to_python(last_.to_json()); }
  const ddmesh::FrameMetrics& last_metrics() const { return last_; }

  // One frame, with the scene's motion or with `positions`; returns the new frame.
  py::object step(py::object positions) {
    if (busy_) throw std::runtime_error("ddmesh.Simulation: a step is running");
    if (!positions.is_none()) manual_steps_ = true;
    last_ = positions.is_none() ? step_with_motion() : step_to(positions);
    return frame();
  }

  py::list surfaces() const;
  py::tuple surface_mesh() const;
  void write(const std::filesystem::path& dir, const std::vector<std::string>& formats, bool force);
  int scene_frames() const { return scene_->frames; }

  // A run folder of this simulation from its current frame, as `ddmesh run` writes one; `o`
  // says where and what, its simulation settings are this simulation's.
  std::unique_ptr<ddmesh::RunFolder> open_run_folder(ddmesh::RunOptions o) {
    check_idle();
    o.simulation = settings_;
    // Resumable only when every frame is the scene's motion's, which the folder can make again.
    const std::string why = python_motion_  ? "its motion was a Python function, not its scene's"
                            : manual_steps_ ? "its frames were stepped to positions given in Python"
                                            : "";
    return std::make_unique<ddmesh::RunFolder>(*scene_, origin_, o, *sim_, why);
  }

 private:
  PySimulation() = default;
  // While a step runs with the GIL released, another Python thread must not read or step the
  // simulation: a RuntimeError instead of a race. (Its motion, on the stepping thread, reads.)
  struct Busy {
    bool& flag;
    explicit Busy(bool& f) : flag(f) { flag = true; }
    ~Busy() { flag = false; }
  };
  ddmesh::FrameMetrics step_with_motion() {
    const Busy busy(busy_);
    const Stepping stepping(this);
    py::gil_scoped_release release;
    return sim_->step();
  }
  ddmesh::FrameMetrics step_to(py::handle positions) {
    std::vector<ddmesh::Vec3> p =
        positions_from(positions, sim_->frame().points.size(), "positions");
    keep_the_lattice(sim_->frame().points, p);
    const Busy busy(busy_);
    py::gil_scoped_release release;
    return sim_->step(std::move(p));
  }
  void check_idle() const {
    if (busy_ && g_stepping != this)
      throw std::runtime_error("ddmesh.Simulation: a step is running in another thread");
  }

  std::unique_ptr<ddmesh::Scene> scene_;  // outlives sim_
  std::string origin_;                    // what the scene's messages start with
  ddmesh::SimulationSettings settings_;
  std::optional<ddmesh::Simulation> sim_;
  ddmesh::FrameMetrics last_;  // of the last step (frame 0's when none)
  py::object frame_ = py::none();
  int frame_index_ = -1;
  // write()'s run folder, its formats and the last frame it holds.
  std::unique_ptr<ddmesh::RunFolder> written_;
  std::filesystem::path written_dir_;
  std::vector<std::string> written_formats_;
  int written_frame_ = -1;
  bool python_motion_ = false;  // the motion is a Python function, not the scene's
  bool manual_steps_ = false;   // a step went to positions given in Python
  bool busy_ = false;           // a step is running
};

ddmesh::MovedPoints PythonMotion::advance(const ddmesh::MotionInput& input) {
  py::gil_scoped_acquire gil;
  const ddmesh::PointSet& in = input.frame.points;
  // The frame as Python sees it: the stepping Simulation's (one copy a frame), or, in a run of
  // ddmesh.run(), a copy of the run's.
  const bool stepping = g_stepping && &g_stepping->cpp_frame() == &input.frame;
  py::object frame = stepping
                         ? g_stepping->frame()
                         : py::cast(FrameArrays(input.index - 1, input.frame,
                                                input.previous ? *input.previous : in.positions));
  py::object out = f_(frame, input.index);
  py::object positions = out, kept = py::none();
  if (py::isinstance<py::tuple>(out)) {
    py::tuple t = out;
    if (t.size() != 2) throw py::value_error("motion: return positions or (positions, kept)");
    positions = t[0], kept = t[1];
  }
  ddmesh::MovedPoints moved;
  moved.points = in;
  moved.points.positions = positions_from(positions, in.size(), "motion returned positions");
  keep_the_lattice(in, moved.points.positions);
  moved.previous = in.positions;
  if (!kept.is_none()) moved.keep_only(kept_from(kept, in.size()));
  return moved;
}

// ---- scenes -------------------------------------------------------------------------------

// A scene and the name its error messages start with ("scene dict", "scene JSON", the path
// or "built-in scene NAME"), from a dict, a JSON string, a path or a built-in scene's name.
struct SceneSource {
  std::unique_ptr<ddmesh::Scene> scene;
  std::string origin;
};
SceneSource scene_from(py::handle scene) {
  auto parse = [](const std::string& text, const std::string& origin) {
    nlohmann::json json;
    try {
      json = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw ddmesh::InputError(origin + ": not valid JSON: " + e.what());
    }
    return SceneSource{std::make_unique<ddmesh::Scene>(ddmesh::parse_scene(json, origin)), origin};
  };
  if (py::isinstance<py::dict>(scene))
    return parse(py::str(py::module_::import("json").attr("dumps")(scene)), "scene dict");
  if (py::isinstance<py::str>(scene)) {
    const std::string s = scene.cast<std::string>();
    const size_t first = s.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && s[first] == '{') return parse(s, "scene JSON");
  }
  // A path or a name, as `ddmesh run SCENE` takes it (os.fspath: TypeError for anything else).
  const std::string path = py::str(py::module_::import("os").attr("fspath")(scene));
  return {std::make_unique<ddmesh::Scene>(ddmesh::load_scene(path)), path};
}

PySimulation::PySimulation(py::handle scene, int threads, const std::string& locator,
                           py::object motion, double grid_density) {
  ddmesh::check_threads(threads);
  if (!motion.is_none() && !PyCallable_Check(motion.ptr()))
    throw py::type_error("motion must be callable: motion(frame, index) -> positions");
  SceneSource source = scene_from(scene);
  scene_ = std::move(source.scene);
  origin_ = source.origin;
  std::unique_ptr<ddmesh::Motion> own;
  python_motion_ = !motion.is_none();
  if (python_motion_) own = std::make_unique<PythonMotion>(std::move(motion));
  settings_ = {threads, locator, grid_density, ""};  // the scene's remesh
  py::gil_scoped_release release;
  sim_.emplace(*scene_, origin_, settings_, std::move(own));
  last_ = sim_->measure();
  last_.identity_drift = sim_->identity_drift();  // as `ddmesh run`'s frame 0
}

std::unique_ptr<PySimulation> PySimulation::resume(const std::filesystem::path& dir,
                                                   std::optional<int> threads) {
  ddmesh::check_resumable(dir);
  const std::string run_path = (dir / "run.json").string();
  nlohmann::json run;
  try {
    run = nlohmann::json::parse(ddmesh::read_text_file(dir / "run.json"));
    if (run.contains("not_resumable"))
      throw ddmesh::InputError(dir.string() + ": " + run["not_resumable"].get<std::string>() +
                               ": it cannot be resumed");
    run.at("scene"), run.at("settings");
  } catch (const nlohmann::json::exception& e) {
    throw ddmesh::InputError(run_path + ": not the run.json of a ddmesh run (" + e.what() + ")");
  }
  // The scene as the run read it: from its file or built-in name when that is where it came
  // from (its meshes found as then), else the JSON run.json holds.
  const std::string origin = run.value("scene_origin", run_path);
  std::unique_ptr<ddmesh::Scene> scene;
  std::error_code ec;
  if (std::filesystem::is_regular_file(origin, ec) || run["scene"].value("name", "") == origin)
    scene = std::make_unique<ddmesh::Scene>(ddmesh::load_scene(origin));
  else
    scene =
        std::make_unique<ddmesh::Scene>(ddmesh::parse_scene(run["scene"], run_path + ": scene"));
  const std::string path = (dir / ddmesh::kCheckpointFile).string();
  ddmesh::Checkpoint c = ddmesh::decode_checkpoint(ddmesh::read_text_file(path), path);
  if (c.scene_hash != ddmesh::scene_fingerprint(scene->source.dump()))
    throw ddmesh::InputError(path + ": was written by a run of another scene than " + origin +
                             " is now");
  const auto& s = run["settings"];
  if (threads) ddmesh::check_threads(*threads);
  std::unique_ptr<PySimulation> out(new PySimulation());
  out->settings_ = {threads.value_or(s.value("threads", 1)), s.value("locator", "region"),
                    s.value("grid_density", 0.0), s.value("remesh", "")};
  out->origin_ = origin;
  out->scene_ = std::move(scene);
  py::gil_scoped_release release;
  out->sim_.emplace(
      ddmesh::Simulation::resume(*out->scene_, origin, out->settings_, std::move(c), path));
  out->last_ = out->sim_->measure();
  return out;
}

py::list PySimulation::surfaces() const {
  check_idle();
  const ddmesh::PointSet& p = sim_->frame().points;
  py::list out;
  for (const ddmesh::MaterialSurface& s : sim_->surfaces()) {
    std::vector<ddmesh::Vec3> vertices;
    std::vector<uint64_t> ids;
    for (uint32_t v : s.vertices) vertices.push_back(p.positions[v]), ids.push_back(p.ids[v]);
    py::dict d;
    d["material"] = s.material;
    d["vertices"] = copy_points(vertices);
    d["faces"] = copy_rows<uint32_t, 3>(s.faces);
    d["point_indices"] = copy_column(s.vertices);
    d["point_ids"] = copy_column(ids);
    d["across"] = copy_column(s.across);
    out.append(d);
  }
  return out;
}

py::tuple PySimulation::surface_mesh() const {
  check_idle();
  const ddmesh::PointSet& p = sim_->frame().points;
  std::vector<ddmesh::Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> faces;
  std::vector<ddmesh::Label> material;
  for (const ddmesh::MaterialSurface& s : sim_->surfaces()) {
    const uint32_t offset = uint32_t(vertices.size());
    for (uint32_t v : s.vertices) vertices.push_back(p.positions[v]);
    for (const auto& f : s.faces) {
      faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
      material.push_back(s.material);
    }
  }
  return py::make_tuple(copy_points(vertices), copy_rows<uint32_t, 3>(faces),
                        copy_column(material));
}

void PySimulation::write(const std::filesystem::path& dir, const std::vector<std::string>& formats,
                         bool force) {
  check_idle();
  const ddmesh::FrameFormats f = ddmesh::formats_named(formats);
  if (written_ && written_dir_ == dir) {
    if (formats != written_formats_)
      throw ddmesh::InputError(dir.string() +
                               ": written by this simulation with other formats; "
                               "give it the same formats, or write into another folder");
    if (written_frame_ == sim_->index()) return;  // this frame is there
    py::gil_scoped_release release;
    written_->add_frame(last_, {});
  } else {
    ddmesh::RunOptions o;
    o.out_dir = dir.string();
    o.formats = f;
    o.checkpoint_every = 0;  // a folder written frame by frame has no checkpoints
    o.force = force;
    o.frames = std::max(scene_->frames, sim_->index());
    std::unique_ptr<ddmesh::RunFolder> folder = open_run_folder(o);
    py::gil_scoped_release release;
    folder->first_frame({});
    written_ = std::move(folder), written_dir_ = dir, written_formats_ = formats;
  }
  written_frame_ = sim_->index();
}

// ---- run(): a generator of frames ---------------------------------------------------------

// Steps `frames` times, yielding every `every`-th frame and the last; with `out`, a run folder
// as `ddmesh run` writes one (RunFolder): the frame it starts from and every yielded one, the
// metrics of every frame, checkpoints, run.json. Ctrl-C stops it between frames (the folder
// checkpointed and "interrupted"); with `progress`, a line a frame on stderr.
// An optional count given to run(): InputError "NAME must be at least LEAST, got N" below it
// (None is the scene's, or the run's).
void check_count(const char* name, std::optional<int> given, int least) {
  if (given && *given < least)
    throw ddmesh::InputError(std::string(name) + " must be at least " + std::to_string(least) +
                             ", got " + std::to_string(*given));
}

struct RunSettings {
  int frames = -1, every = 1, checkpoint_every = -1;
  std::optional<std::filesystem::path> out;
  std::vector<std::string> formats{"ply"};
  bool force = false, progress = false;
};

class RunIterator {
 public:
  RunIterator(py::object sim, const RunSettings& r) : sim_(std::move(sim)), r_(r) {
    PySimulation& s = sim_.cast<PySimulation&>();
    check_count("every", r.every, 1);
    last_ = s.index() + (r.frames >= 0 ? r.frames : std::max(0, s.scene_frames() - s.index()));
    if (r_.out) {
      ddmesh::RunOptions o;
      o.frames = last_;
      o.out_dir = r_.out->string();
      o.formats = ddmesh::formats_named(r_.formats);
      o.every = r.every;
      o.checkpoint_every = r.checkpoint_every;
      o.force = r.force;
      folder_ = s.open_run_folder(o);
      py::gil_scoped_release release;
      folder_->first_frame({});
    }
  }

  py::object next() {
    PySimulation& s = sim_.cast<PySimulation&>();
    for (;;) {
      if (s.index() >= last_) {
        if (folder_) folder_->complete(), folder_.reset();
        throw py::stop_iteration();
      }
      py::object frame;
      try {
        frame = s.step(py::none());
      } catch (const ddmesh::InputError& e) {  // a motion the method cannot follow
        if (folder_) folder_->failed(e.what());
        throw;
      }
      if (folder_) folder_->add_frame(s.last_metrics(), {});
      if (r_.progress) {
        const auto& m = s.last_metrics();
        py::print("frame " + std::to_string(m.frame) + "/" + std::to_string(last_) + "  cells " +
                      std::to_string(m.cells) + "  " + std::to_string(m.timings.total()) + " s",
                  "file"_a = py::module_::import("sys").attr("stderr"));
      }
      if (PyErr_CheckSignals() != 0) {
        if (folder_) folder_->interrupted();
        throw py::error_already_set();
      }
      if (s.index() % r_.every == 0 || s.index() == last_) return frame;
    }
  }

 private:
  py::object sim_;
  RunSettings r_;
  int last_ = 0;
  std::unique_ptr<ddmesh::RunFolder> folder_;
};

// ---- ddmesh.run(): `ddmesh run` from Python ------------------------------------------------

// The command line's run (run_simulation) of a scene into a run folder, with the GIL released
// but for Python motions, Ctrl-C (a checkpoint, then KeyboardInterrupt) and progress lines.
// Every setting left None is the scene's, or on resume the run's; one given is checked
// against the run's as `ddmesh run --resume` checks its options.
py::object run_scene(py::handle scene, std::optional<std::filesystem::path> out,
                     std::optional<int> frames, std::optional<std::vector<std::string>> formats,
                     std::optional<int> every, std::optional<int> threads,
                     std::optional<std::string> locator, std::optional<int> checkpoint_every,
                     bool force, bool resume, bool progress) {
  check_count("frames", frames, 0);
  check_count("every", every, 1);
  check_count("checkpoint_every", checkpoint_every, 0);
  SceneSource source = scene_from(scene);
  ddmesh::RunOptions o;
  o.force = force, o.resume = resume;
  if (out) o.out_dir = out->string();
  const auto set = [&](const char* key, auto& value, const auto& given) {
    if (given) value = *given, o.given.insert(key);
  };
  set("frames", o.frames, frames);
  set("every", o.every, every);
  set("threads", o.simulation.threads, threads);
  set("locator", o.simulation.locator, locator);
  set("checkpoint_every", o.checkpoint_every, checkpoint_every);
  if (formats) o.formats = ddmesh::formats_named(*formats), o.given.insert("formats");
  ddmesh::RunHooks hooks;
  hooks.stop_requested = [] {
    py::gil_scoped_acquire gil;
    return PyErr_CheckSignals() != 0 ? 2 : 0;  // SIGINT's number: the KeyboardInterrupt set
  };
  if (progress)
    hooks.frame_done = [](const ddmesh::FrameMetrics& m, int last) {
      py::gil_scoped_acquire gil;
      py::print("frame " + std::to_string(m.frame) + "/" + std::to_string(last) + "  cells " +
                    std::to_string(m.cells) + "  " + std::to_string(m.timings.total()) + " s",
                "file"_a = py::module_::import("sys").attr("stderr"));
    };
  ddmesh::RunResult r;
  {
    py::gil_scoped_release release;
    r = ddmesh::run_simulation(*source.scene, source.origin, o, hooks);
  }
  if (r.stopped_by) throw py::error_already_set();
  return py::module_::import("pathlib").attr("Path")(r.dir);
}

// ---- motions registered by name -----------------------------------------------------------

// Registers a Python motion factory: a scene whose motion says {"type": name, ...} gets
// factory(motion_dict), called with the GIL held, as its motion. The factories live in the
// module's _motion_factories dict, so that Python, not the C++ registry, owns them.
void register_python_motion(const std::string& name, py::object factory) {
  if (!PyCallable_Check(factory.ptr()))
    throw py::type_error("register_motion: the factory must be callable");
  if (name.empty() || name.find_first_of(" \t\n\"") != std::string::npos)
    throw ddmesh::InputError("register_motion: '" + name +
                             "' is not a motion type name (a word a scene's \"type\" can say)");
  py::object factories = py::module_::import("ddmesh").attr("_motion_factories");
  const auto types = ddmesh::motion_types();
  if (std::find(types.begin(), types.end(), name) != types.end() &&
      !factories.contains(py::str(name)))
    throw ddmesh::InputError("register_motion: '" + name +
                             "' is a built-in motion type; choose another name");
  factories[py::str(name)] = factory;
  ddmesh::register_motion(
      name,
      [name](const ddmesh::Scene& scene,
             const ddmesh::JsonReader& r) -> std::unique_ptr<ddmesh::Motion> {
        py::gil_scoped_acquire gil;
        py::object f = py::module_::import("ddmesh").attr("_motion_factories")[py::str(name)];
        try {
          py::object motion = f(to_python(scene.motion));
          if (!PyCallable_Check(motion.ptr()))
            throw ddmesh::InputError(r.where() + ": the factory of '" + name +
                                     "' returned something that is not callable");
          return std::make_unique<PythonMotion>(std::move(motion));
        } catch (py::error_already_set& e) {
          if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_KeyError) &&
              !e.matches(PyExc_TypeError))
            throw;
          throw ddmesh::InputError(r.where() + ": " + std::string(py::str(e.value())));
        }
      });
}

}  // namespace

PYBIND11_MODULE(ddmesh, m) {
  m.doc() = R"(ddmesh: deformable objects as labeled Delaunay tetrahedral meshes.

sim = ddmesh.Simulation("two_spheres_collision", threads=2)
for frame in sim.run(frames=10):
    print(frame.index, frame.cells.shape, sim.metrics()["materials"])

Arrays: every array this module returns (Frame's, surfaces(), surface_mesh()) is a
read-only numpy copy owned by Python: valid for as long as it is referenced, and unchanged
when the simulation steps on. sim.frame is copied once per frame (the same object until the
next step).

Threads: the C++ stages run with the GIL released; a Python motion is called once per frame,
on the thread that called step(), with the GIL held. While a step runs, other threads that
read or step the same Simulation get a RuntimeError.)";
  m.attr("__version__") = ddmesh::version();  // as `ddmesh --version` prints it, after "ddmesh "

  py::register_exception<ddmesh::InputError>(m, "InputError", PyExc_ValueError);
  m.attr("_motion_factories") = py::dict();

  py::class_<FrameArrays>(m, "Frame", R"(One frame's arrays (read-only numpy copies).
  index               the frame's number (0: the initial frame)
  points              (V, 3) float64 positions
  ids                 (V,) uint64 stable point ids, kept across frames
  object              (V,) int32 scene object that made each point, -1 for none
  flags               (V,) uint8 VertexFlag bits (1 lattice, 2 shared, 4 interior lattice, 8 refined)
  durability          (V,) float32 how slowly each point weathers
  previous_positions  (V, 3) float64 where each point was in the previous frame
  cells               (C, 4) uint32 tetrahedra, positively oriented (air cells included)
  neighbors           (C, 4) int32 cell across the face opposite each vertex, -1 on the hull
  labels              (C,) int32 material of each cell, 0 for air)")
      .def_readonly("index", &FrameArrays::index)
      .def_readonly("points", &FrameArrays::points)
      .def_readonly("ids", &FrameArrays::ids)
      .def_readonly("object", &FrameArrays::object)
      .def_readonly("flags", &FrameArrays::flags)
      .def_readonly("durability", &FrameArrays::durability)
      .def_readonly("previous_positions", &FrameArrays::previous_positions)
      .def_readonly("cells", &FrameArrays::cells)
      .def_readonly("neighbors", &FrameArrays::neighbors)
      .def_readonly("labels", &FrameArrays::labels)
      .def("to_meshio", &FrameArrays::to_meshio,
           "The frame as a meshio.Mesh (tetra cells, cell data 'material', point data 'id', "
           "'object', 'previous_position'), as ddmesh's VTU frames. Needs meshio.")
      .def("__repr__", [](const FrameArrays& f) {
        return "<ddmesh.Frame " + std::to_string(f.index) + ": " +
               std::to_string(f.points.shape(0)) + " points, " + std::to_string(f.cells.shape(0)) +
               " cells>";
      });

  py::class_<PySimulation>(m, "Simulation")
      .def(py::init<py::handle, int, const std::string&, py::object, double>(), "scene"_a,
           "threads"_a = 1, "locator"_a = "region", "motion"_a = py::none(), "grid_density"_a = 0.0,
           R"(A scene's simulation at frame 0, as `ddmesh run` starts it.
  scene         a dict, a JSON string, a path to a scene file or a built-in scene's name
  threads       threads of every parallel stage (the frames do not depend on it)
  locator       the point locator of the relabel step (region, grid+, grid, walk, cgal, ...)
  motion        None for the scene's motion, else motion(frame, index) -> positions (V, 3)
                or (positions, kept), called once per frame (see register_motion)
  grid_density  the locator's grid density, 0 for its default
Raises ddmesh.InputError (a ValueError) with the command line's message on a bad scene or
setting.)")
      .def_static("resume", &PySimulation::resume, "dir"_a, "threads"_a = py::none(),
                  R"(The simulation of the run folder `dir` (of `ddmesh run`, ddmesh.run or
Simulation.run) at the frame of its checkpoint, with the run's settings (threads: the run's
unless given; the frames do not depend on them). Stepping it gives the frames of an
uninterrupted run, byte for byte. It does not write into `dir`: ddmesh.run(scene,
out=dir, resume=True) goes on with the folder. Raises InputError for a folder without a run
or a checkpoint, a run that cannot be resumed (a Python function's), or a scene file that
has changed since.)")
      .def_property_readonly("frame", &PySimulation::frame,
                             "The current Frame (copied once per frame; kept valid by Python).")
      .def_property_readonly("index", &PySimulation::index, "The current frame's number.")
      .def("metrics", &PySimulation::metrics,
           "The last frame's metrics as a dict: the same as its line of metrics.jsonl.")
      .def("surfaces", &PySimulation::surfaces,
           R"(The current frame's material surfaces, by increasing material: a list of dicts
  material       the material
  vertices       (n, 3) float64 positions of the surface's vertices
  faces          (m, 3) uint32 indices into vertices, oriented outwards from the material
  point_indices  (n,) uint32 the frame's point of each vertex
  point_ids      (n,) uint64 the id of that point
  across         (m,) int32 the label on the other side of each face (0: air or the hull))")
      .def("surface_mesh", &PySimulation::surface_mesh,
           "All surfaces in one mesh: (V (n, 3) float64, F (m, 3) uint32, face_material (m,) "
           "int32); a point on several surfaces is repeated, once per material.")
      .def("step", &PySimulation::step, "positions"_a = py::none(),
           R"(One frame: the motion, resampling, remesh, relabel, repair; returns the new Frame.
  positions  None for the simulation's motion, else (V, 3) real values: where each point of
             the current frame goes, in its order. The air lattice's points (flags & 1) stay
             where they are, whatever is given for them, as with a Python motion's positions.
             A wrong shape, dtype or length, or a NaN or infinite value, raises ValueError and
             leaves the simulation as it was.)")
      .def(
          "run",
          [](py::object self, std::optional<int> frames, int every,
             std::optional<std::filesystem::path> out, std::vector<std::string> formats, bool force,
             std::optional<int> checkpoint_every, bool progress) {
            check_count("frames", frames, 0);
            check_count("checkpoint_every", checkpoint_every, 0);
            return RunIterator(std::move(self),
                               {frames.value_or(-1), every, checkpoint_every.value_or(-1),
                                std::move(out), std::move(formats), force, progress});
          },
          "frames"_a = py::none(), "every"_a = 1, "out"_a = py::none(),
          "formats"_a = std::vector<std::string>{"ply"}, "force"_a = false,
          "checkpoint_every"_a = py::none(), "progress"_a = false,
          R"(Steps `frames` times (None: up to the scene's frames), yielding every `every`-th
frame and the last. With out=DIR, DIR becomes a run folder as `ddmesh run` writes one: the
frame it starts from and each yielded one (formats: "ply", "obj", "vtu", "png", "vdb"), every
frame's metrics (metrics.jsonl), checkpoints (every checkpoint_every frames, None: the
scene's) and run.json; `ddmesh blender`, `ddmesh movie` and `ddmesh run --resume` take it
(a resume only when every frame came from the scene's own motion). A folder that holds a
previous run is refused unless force=True (it is then emptied). Ctrl-C stops it between
frames (KeyboardInterrupt), the folder checkpointed. progress=True prints a line a frame.)")
      .def("write", &PySimulation::write, "dir"_a, "formats"_a = std::vector<std::string>{"ply"},
           "force"_a = false,
           R"(Writes the current frame with the command line's writers: DIR/frames/frame_NNNNN.ply
(.obj, .vtu with DIR/series.pvd listing every VTU written by this simulation into DIR) and
DIR/png/frame_NNNNN.png, formats any of "ply", "obj", "vtu", "png", "vdb", with its metrics line
and DIR/run.json: a run folder `ddmesh blender` and `ddmesh movie` take (no checkpoints: it
cannot be resumed). The first write into a folder refuses one that holds a previous run
unless force=True; later ones add this simulation's frames to it, with the same formats.)");

  py::class_<RunIterator>(m, "_Run")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &RunIterator::next);

  m.def("register_motion", &register_python_motion, "name"_a, "factory"_a,
        R"(Registers a motion type for scenes to name in "motion": {"type": name, ...}.
factory(motion_dict) makes the motion (a class taking the dict works): a callable
motion(frame, index) that returns the (V, 3) positions of frame `index` for the points of
`frame`, or (positions, kept) to keep only the points at the increasing indices `kept`.
A ValueError, KeyError or TypeError of the factory becomes an InputError naming the scene.)");
  m.def(
      "scenes",
      [] {
        std::vector<std::string> names;
        for (const auto& [name, text] : ddmesh::builtin_scenes()) names.push_back(name);
        return names;
      },
      "The built-in scenes' names.");
  m.def("run", &run_scene, "scene"_a, "out"_a = py::none(), "frames"_a = py::none(),
        "formats"_a = py::none(), "every"_a = py::none(), "threads"_a = py::none(),
        "locator"_a = py::none(), "checkpoint_every"_a = py::none(), "force"_a = false,
        "resume"_a = false, "progress"_a = true,
        R"(Runs a scene as `ddmesh run` does, into a run folder; returns its path.
  scene     a dict, a JSON string, a path to a scene file or a built-in scene's name
  out       the folder (None: out/<scene name>)
  frames, formats, every, threads, locator, checkpoint_every: as `ddmesh run`'s options
            (None: the scene's, or with resume the run's own)
  force     empty a folder that holds a previous run
  resume    go on from the folder's checkpoint, with its settings: a setting given that
            differs from the run's raises InputError (frames extends the run)
  progress  a line a frame on stderr
Scenes may name motions registered with register_motion. Ctrl-C stops the run after the
current frame, with a checkpoint, and raises KeyboardInterrupt; resume=True goes on.)");
  m.def("motion_types", &ddmesh::motion_types, "The registered motion types.");
  m.def("locators", &ddmesh::locator_names, "The point locators' names.");
}
