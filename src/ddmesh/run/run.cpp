#include "ddmesh/run/run.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/version.hpp"
#include "ddmesh/io/atomic_file.hpp"
#include "ddmesh/run/diagnosis.hpp"
#include "ddmesh/run/output_folder.hpp"

namespace ddmesh {

namespace {

namespace fs = std::filesystem;

// A checkpoint's totals: the seconds of each step so far, then the run's wall seconds.
std::vector<double> totals_of(const StepTimings& t, double seconds) {
  std::vector<double> v;
  for (const auto& [name, field] : StepTimings::kStages) v.push_back(t.*field);
  v.push_back(seconds);
  return v;
}

// A value of run.json's settings as the command line writes it: ply,obj for an array.
std::string shown(const nlohmann::json& j) {
  if (j.is_string()) return j.get<std::string>();
  if (!j.is_array()) return j.dump();
  std::string s;
  for (const auto& e : j) s += (s.empty() ? "" : ",") + shown(e);
  return s;
}

// The options of a resumed run (RunOptions::given) from the settings of DIR/run.json.
RunOptions resumed_options(RunOptions o, const fs::path& dir) {
  check_resumable(dir);
  const std::string path = (dir / "run.json").string();
  nlohmann::json settings;
  try {
    const nlohmann::json run = nlohmann::json::parse(read_text_file(path));
    if (run.contains("not_resumable"))
      throw InputError(dir.string() + ": " + run["not_resumable"].get<std::string>() +
                       ": it cannot be resumed");
    settings = run.at("settings");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not the run.json of a ddmesh run (" + e.what() + ")");
  }
  FrameFormats& f = o.formats;
  nlohmann::json formats = names_of(f);
  const RunOptions unset;
  // Each setting: the run's where not given; refused where given and different.
  auto keep = [&](const char* key, const char* option, auto& value, const auto& default_value) {
    using T = std::decay_t<decltype(value)>;
    try {
      const nlohmann::json& theirs = settings.at(key);
      if (!o.given.count(key) && nlohmann::json(value) == nlohmann::json(default_value)) {
        value = theirs.get<T>();
      } else if (nlohmann::json(value) != theirs && std::string(key) != "frames" &&
                 std::string(key) != "threads") {
        throw InputError(dir.string() + ": this run was made with " + option + " " + shown(theirs) +
                         ", not " + shown(nlohmann::json(value)) +
                         "; a resumed run keeps its settings (leave " + option +
                         " out, or start a new run with --force)");
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(path + ": settings." + key + " is missing or not valid (" + e.what() + ")");
    }
  };
  keep("frames", "--frames", o.frames, unset.frames);
  keep("threads", "--threads", o.simulation.threads, unset.simulation.threads);
  keep("locator", "--locator", o.simulation.locator, unset.simulation.locator);
  keep("grid_density", "--grid-density", o.simulation.grid_density, unset.simulation.grid_density);
  keep("remesh", "--remesh", o.simulation.remesh, unset.simulation.remesh);
  keep("every", "--every", o.every, unset.every);
  keep("checkpoint_every", "--checkpoint-every", o.checkpoint_every, unset.checkpoint_every);
  keep("cutaway", "--cutaway", f.cutaway, unset.formats.cutaway);
  std::array<int, 2> size{f.png_width, f.png_height};
  if (settings.contains("png_size"))  // a run of an older ddmesh has none: the scene's size
    keep("png_size", "--png-size", size, std::array<int, 2>{0, 0});
  keep("formats", "--format", formats, names_of(unset.formats));
  const bool cutaway = f.cutaway;
  try {
    f = formats_named(formats.get<std::vector<std::string>>());
  } catch (const std::exception& e) {
    throw InputError(path + ": settings.formats: " + e.what());
  }
  f.cutaway = cutaway;
  f.png_width = size[0], f.png_height = size[1];
  return o;
}

}  // namespace

RunFolder::RunFolder(const Scene& scene, const std::string& origin, const RunOptions& o)
    : scene_(scene),
      o_(o),
      frames_(o.frames >= 0 ? o.frames : scene.frames),
      checkpoint_every_(o.checkpoint_every >= 0 ? o.checkpoint_every : scene.checkpoint_every),
      dir_(o.out_dir.empty() ? fs::path("out") / scene.name : fs::path(o.out_dir)),
      fingerprint_(scene_fingerprint(scene.source.dump())) {
  if (o.resume) {
    resume(origin);
  } else {
    own_.emplace(scene_, origin, o_.simulation);
    sim_ = &*own_;
    start(origin, "");
  }
  save_run_json();
}

RunFolder::RunFolder(const Scene& scene, const std::string& origin, const RunOptions& o,
                     Simulation& sim, const std::string& not_resumable)
    : scene_(scene),
      o_(o),
      frames_(o.frames >= 0 ? o.frames : scene.frames),
      checkpoint_every_(o.checkpoint_every >= 0 ? o.checkpoint_every : scene.checkpoint_every),
      dir_(o.out_dir.empty() ? fs::path("out") / scene.name : fs::path(o.out_dir)),
      fingerprint_(scene_fingerprint(scene.source.dump())),
      sim_(&sim) {
  if (o.resume) throw InputError("a run folder of a simulation in hand cannot resume one");
  start(origin, not_resumable);
  save_run_json();
}

void RunFolder::save_run_json() {
  write_file_atomic((dir_ / "run.json").string(), run_.dump(2) + "\n");
}

double RunFolder::seconds() const {
  return seconds_before_ +
         std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

void RunFolder::interrupted() {
  write_checkpoint();  // asked to stop: this frame is written; keep it and say so
  run_["status"] = "interrupted";
  save_run_json();
}

void RunFolder::failed(const std::string& why) {
  run_["status"] = "failed";
  run_["error"] = why;
  save_run_json();
}

namespace {

// Frame 0 (a new run's), then every step; returns what stopped it (0: nothing).
int frames_loop(RunFolder& run, const RunHooks& hooks) {
  Simulation& sim = run.simulation();
  if (!run.resumed()) run.first_frame(hooks);
  for (;;) {
    if (const int stop = hooks.stop_requested ? hooks.stop_requested() : 0) {
      run.interrupted();
      std::fprintf(stderr, "ddmesh: stopped after frame %d; --resume goes on\n", sim.index());
      return stop;
    }
    if (sim.index() >= run.last_frame()) break;
    FrameMetrics m;
    try {
      m = sim.step();
    } catch (const InputError& e) {  // a motion the method cannot follow: say so in run.json
      run.failed(e.what());
      throw;
    }
    run.add_frame(std::move(m), hooks);
  }
  run.complete();
  return 0;
}

}  // namespace

void RunFolder::start(const std::string& origin, const std::string& not_resumable) {
  prepare_output_folder(dir_, o_.force);
  run_ = {{"ddmesh_version", version()},
          {"scene", scene_.source},
          {"scene_origin", origin},
          {"spacing", scene_.spacing},  // h, chosen for target_cells when the scene gives that
          {"settings",
           {{"frames", frames_},
            {"threads", o_.simulation.threads},
            {"locator", o_.simulation.locator},
            {"remesh", o_.simulation.remesh.empty() ? scene_.remesh : o_.simulation.remesh},
            {"grid_density", o_.simulation.grid_density},
            {"every", o_.every},
            {"checkpoint_every", checkpoint_every_},
            {"cutaway", o_.formats.cutaway},
            {"png_size", {o_.formats.png_width, o_.formats.png_height}},
            {"formats", names_of(o_.formats)},
            {"out", dir_.string()}}},
          {"status", "running"}};
  if (!not_resumable.empty()) run_["not_resumable"] = not_resumable;
  writers_.emplace(scene_, dir_, o_.formats);
  run_["view"] = view_json(scene_, writers_->camera());
  run_["stages"] = StepTimings::stage_names();
}

void RunFolder::resume(const std::string& origin) {
  const fs::path path = dir_ / kCheckpointFile;
  Checkpoint c = decode_checkpoint(read_text_file(path), path.string());
  if (c.scene_hash != fingerprint_)
    throw InputError(path.string() + ": was written by a run of another scene");
  if (c.frame > frames_)
    throw InputError(path.string() + ": is of frame " + std::to_string(c.frame) +
                     ", after this run's last frame " + std::to_string(frames_));
  run_ = nlohmann::json::parse(read_text_file(dir_ / "run.json"));  // read by resumed_options
  if (c.frame == frames_ && run_.value("status", "") == "complete")
    throw InputError(dir_.string() + ": this run is complete at frame " + std::to_string(c.frame) +
                     "; --frames N, more than " + std::to_string(c.frame) + ", extends it");
  remove_interrupted_writes(dir_);
  if (c.totals.size() == StepTimings::kStages.size() + 1) {
    for (size_t i = 0; i < StepTimings::kStages.size(); ++i)
      sum_.*StepTimings::kStages[i].second = c.totals[i];
    seconds_before_ = c.totals.back();
  }
  own_.emplace(Simulation::resume(scene_, origin, o_.simulation, std::move(c), path.string()));
  sim_ = &*own_;
  resumed_ = true;
  // The metrics of the frames after the checkpoint are measured again.
  std::string kept;
  std::istringstream lines(read_text_file(dir_ / "metrics.jsonl"));
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.contains("frame") && j["frame"].get<int>() <= sim_->index())
      kept += line + "\n";
  }
  write_file_atomic((dir_ / "metrics.jsonl").string(), kept);
  run_["status"] = "running";
  run_["settings"]["frames"] = frames_;
  run_["settings"]["threads"] = o_.simulation.threads;  // the frames do not depend on them
  run_["resumed_from_frame"] = sim_->index();
  std::vector<std::pair<int, std::string>> series;  // the VTU frames already written
  for (int f = 0; f <= sim_->index(); ++f) {
    std::error_code ec;
    if (fs::exists(dir_ / "frames" / frame_file(f, "vtu"), ec))
      series.emplace_back(f, "frames/" + frame_file(f, "vtu"));
  }
  writers_.emplace(scene_, dir_, o_.formats, std::move(series));
  run_["view"] = view_json(scene_, writers_->camera());  // a folder of an older ddmesh has none
  run_["stages"] = StepTimings::stage_names();           // nor these
}

void RunFolder::first_frame(const RunHooks& hooks) {
  const auto clock = std::chrono::steady_clock::now();
  FrameMetrics m0 = sim_->measure();
  m0.timings.surface =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock).count();
  m0.identity_drift = sim_->identity_drift();
  // How each object was sampled; an auto object refined says why.
  nlohmann::json sampling = nlohmann::json::array();
  const auto& how = sim_->initial_sampling();
  for (size_t o = 0; o < how.size(); ++o) {
    nlohmann::json j = {{"object", o},
                        {"sampling", how[o].refined ? "delaunay_refinement" : "blue_noise"}};
    if (!how[o].why.empty()) {
      j["why"] = how[o].why;
      std::fprintf(stderr,
                   "ddmesh: objects[%zu] (material %d) sampled by Delaunay refinement: %s\n", o,
                   int(scene_.objects[o].material), how[o].why.c_str());
    }
    sampling.push_back(j);
  }
  run_["sampling"] = sampling;
  // What is wrong with the objects' meshes that ddmesh accepts, and an object too thin for the
  // spacing that comes out broken: say where, never silently.
  std::vector<std::string> lines;
  for (const auto& o : scene_.objects)
    lines.insert(lines.end(), o.warnings.begin(), o.warnings.end());
  for (const std::string& w :
       initial_frame_warnings(scene_, sim_->frame(), sim_->surfaces(), m0.materials))
    lines.push_back(w);
  nlohmann::json warnings = nlohmann::json::array();
  for (const std::string& w : lines) {
    std::fprintf(stderr, "ddmesh: warning: %s\n", w.c_str());
    warnings.push_back(w);
  }
  run_["warnings"] = warnings;
  record(m0, hooks);
  if (checkpoint_every_ > 0) write_checkpoint();
}

void RunFolder::add_frame(FrameMetrics m, const RunHooks& hooks) {
  record(std::move(m), hooks);
  if (checkpoint_every_ > 0 && sim_->index() % checkpoint_every_ == 0) write_checkpoint();
}

void RunFolder::record(FrameMetrics m, const RunHooks& hooks) {
  const auto clock = std::chrono::steady_clock::now();
  if (m.frame % o_.every == 0 || m.frame == frames_)
    writers_->write(m.frame, sim_->frame(), sim_->surfaces(), sim_->previous_positions());
  m.timings.output =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock).count();
  append_line((dir_ / "metrics.jsonl").string(), m.to_json().dump());
  sum_ += m.timings;
  if (hooks.frame_done) hooks.frame_done(m, frames_);
}

void RunFolder::write_checkpoint() {
  if (checkpointed_ == sim_->index()) return;  // this frame's is written
  checkpointed_ = sim_->index();
  write_file_atomic((dir_ / kCheckpointFile).string(),
                    encode_checkpoint(sim_->checkpoint(fingerprint_, totals_of(sum_, seconds()))));
}

void RunFolder::complete() {
  if (checkpoint_every_ > 0) write_checkpoint();  // so that the run can be extended
  const double steps = sum_.motion + sum_.remesh + sum_.locator_build + sum_.relabel;
  const double relabel_step = sum_.locator_build + sum_.relabel;  // the thesis' relabel step
  run_["status"] = "complete";
  run_["totals"] = {
      {"frames_written", sim_->index() + 1},
      {"seconds", seconds()},
      {"timings_s", sum_.to_json()},
      {"relabel_share_of_frame", sum_.total() > 0 ? relabel_step / sum_.total() : 0.0},
      {"relabel_share_of_steps", steps > 0 ? relabel_step / steps : 0.0}};
  save_run_json();
}

RunResult run_simulation(const Scene& scene, const std::string& origin, RunOptions options,
                         const RunHooks& hooks) {
  check_threads(options.simulation.threads);
  if (options.every < 1) throw InputError("--every must be at least 1");
  if (options.force && options.resume) throw InputError("--force and --resume: choose one");
  if (options.resume) {
    const fs::path dir =
        options.out_dir.empty() ? fs::path("out") / scene.name : fs::path(options.out_dir);
    options = resumed_options(std::move(options), dir);
  }
  if (options.formats.cutaway && !options.formats.png)
    throw InputError("--cutaway draws PNG pictures: add png to --format");
  RunFolder run(scene, origin, options);
  const int stopped = frames_loop(run, hooks);
  return {run.dir().string(), stopped, options};
}

}  // namespace ddmesh
