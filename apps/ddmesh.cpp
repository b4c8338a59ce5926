// ddmesh command line: run a scene, list the built-in scenes, pictures and Blender scenes of runs.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "air.hpp"
#include "blender_bridge.hpp"
#include "collision.hpp"
#include "ddmesh/core/error.hpp"
#include "ddmesh/core/version.hpp"
#include "ddmesh/io/atomic_file.hpp"
#include "ddmesh/io/png.hpp"
#include "ddmesh/locate/locator.hpp"
#include "ddmesh/run/run.hpp"
#include "ddmesh/scene/scene.hpp"
#include "ddmesh/shapes/mesh_solid.hpp"
#include "fidelity.hpp"
#include "heap.hpp"
#include "inside_test.hpp"
#include "side_by_side.hpp"

namespace {

// The signal that asked the run to stop (SIGINT, SIGTERM), 0 while none has.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int signal) { g_stop_signal = signal; }

// While it lives, SIGINT and SIGTERM ask the run to stop after its current frame; the
// handlers before it are back on every way out.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    int_ = std::signal(SIGINT, on_stop_signal);
    term_ = std::signal(SIGTERM, on_stop_signal);
  }
  ~StopSignals() {
    std::signal(SIGINT, int_);
    std::signal(SIGTERM, term_);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  void (*int_)(int);
  void (*term_)(int);
};

// A progress bar with frames per second and time left on a terminal; a plain line per frame
// otherwise (a log, a pipe).
class Progress {
 public:
  explicit Progress(std::string header) : header_(std::move(header)) {}
  void operator()(const ddmesh::FrameMetrics& m, int frames) {
    if (!header_.empty()) std::printf("%s", header_.c_str()), header_.clear();
    if (isatty(fileno(stdout))) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      const double fps = elapsed > 0 ? (m.frame + 1) / elapsed : 0;
      const int width = 30, done = frames > 0 ? width * m.frame / frames : width;
      std::printf("\r[%s%s] frame %d/%d  %zu cells  %.2f frames/s  %.0f s left   ",
                  std::string(size_t(done), '#').c_str(),
                  std::string(size_t(width - done), '.').c_str(), m.frame, frames, m.cells, fps,
                  fps > 0 ? (frames - m.frame) / fps : 0.0);
      if (m.frame == frames) std::printf("\n");
    } else {
      std::printf("frame %d/%d  vertices %zu  cells %zu  %.3f s\n", m.frame, frames, m.vertices,
                  m.cells, m.timings.total());
    }
    std::fflush(stdout);
  }

 private:
  std::string header_;  // printed before the first frame's line
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// `ddmesh run`: the run, its progress, and SIGINT / SIGTERM as a clean stop (exit 128 + the
// signal's number, after a checkpoint).
int run_scene(const std::string& scene_arg, const ddmesh::RunOptions& options, bool quiet) {
  const ddmesh::Scene scene = ddmesh::load_scene(scene_arg);
  const StopSignals signals;
  ddmesh::RunHooks hooks;
  if (!quiet) {
    const auto cells = scene.source.find("target_cells");
    char line[200];
    std::snprintf(
        line, sizeof line, "%s: spacing h = %g%s, air lattice %g h (%s)\n", scene.name.c_str(),
        scene.spacing,
        cells == scene.source.end() ? "" : (" (for target_cells " + cells->dump() + ")").c_str(),
        scene.lattice_spacing, scene.graded_air ? "graded" : "uniform");
    hooks.frame_done = Progress{line};
  }
  hooks.stop_requested = [] { return int(g_stop_signal); };
  const ddmesh::RunResult result = ddmesh::run_simulation(scene, scene_arg, options, hooks);
  if (result.stopped_by) return 128 + result.stopped_by;
  if (quiet) return 0;
  // What the folder holds now, as the formats and checkpoints asked.
  const ddmesh::RunOptions& o = result.options;
  std::string kinds;
  for (const auto& [on, kind] : {std::pair{o.formats.ply, "PLY"},
                                 {o.formats.obj, "OBJ"},
                                 {o.formats.vtu, "VTU"},
                                 {o.formats.vdb, "VDB"}})
    if (on) kinds += std::string(kinds.empty() ? "" : ", ") + kind;
  const std::string dir = result.dir + "/";
  std::string wrote = "wrote ";
  if (!kinds.empty()) wrote += dir + "frames/ (" + kinds + "), ";
  if (o.formats.vtu) wrote += dir + "series.pvd, ";
  if (o.formats.png) wrote += dir + "png/, ";
  const int every = o.checkpoint_every >= 0 ? o.checkpoint_every : scene.checkpoint_every;
  if (every > 0) wrote += dir + "checkpoint.ddmc, ";
  std::printf("%s%smetrics.jsonl and %srun.json\n", wrote.c_str(), dir.c_str(), dir.c_str());
  return 0;
}

// Option checks whose messages read as the scene file's: "must be from 1 to 1024, got 0".
std::string shown_number(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%g", x);
  return s;
}

CLI::Validator in_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !(x >= lo && x <= hi))
          return "must be from " + shown_number(lo) + " to " + shown_number(hi) + ", got " + text;
        return "";
      },
      "in [" + shown_number(lo) + ", " + shown_number(hi) + "]");
}

CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !(x > 0 && x < HUGE_VAL))
          return "must be a positive number, got " + text;
        return "";
      },
      "POSITIVE");
}

// Edit distance of two words (Levenshtein), for "did you mean".
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// " (did you mean X?)" for the closest of `known` to `word`, within 2 edits or as a prefix.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  size_t best_distance = 3;
  for (const std::string& k : known) {
    const size_t d = k.rfind(word, 0) == 0 ? 1 : edit_distance(word, k);
    if (d < best_distance) best = k, best_distance = d;
  }
  return best.empty() ? "" : " (did you mean " + best + "?)";
}

// A usage error as one line: what is wrong, the closest command or option to a misspelled
// one, and where the help is.
std::string usage_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  const CLI::App* command = &app;  // the deepest (sub)command named on the line
  std::string path = "ddmesh", unknown_command;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.empty() || a[0] == '-') continue;
    const auto subs = command->get_subcommands([](const CLI::App*) { return true; });
    const auto it = std::find_if(subs.begin(), subs.end(),
                                 [&](const CLI::App* s) { return s->get_name() == a; });
    if (it != subs.end()) {
      command = *it, path += " " + a;
    } else {
      if (!subs.empty()) unknown_command = a;
      break;
    }
  }
  std::vector<std::string> names;
  for (const CLI::App* s : command->get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(s->get_name());
  std::string message = e.what(), list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  if (!unknown_command.empty()) {
    message = "unknown command '" + unknown_command + "'" + did_you_mean(unknown_command, names) +
              "; the commands: " + list;
  } else if (message == "A subcommand is required") {
    message = "a command is required: " + list;
  } else if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    std::vector<std::string> options;
    for (const CLI::Option* o : command->get_options()) options.push_back(o->get_name());
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a.rfind("--", 0) == 0 && !command->get_option_no_throw(a.substr(0, a.find('='))))
        message = "unknown option " + a + did_you_mean(a.substr(0, a.find('=')), options);
    }
  }
  std::replace(message.begin(), message.end(), '\n', ' ');
  return message + "; see " + path + " --help";
}

int list_scenes(const std::string& show) {
  if (!show.empty()) {  // one scene's JSON, to start a scene of one's own from
    std::vector<std::string> names;
    for (const auto& [name, text] : ddmesh::builtin_scenes()) {
      if (name == show) return std::printf("%s", text.c_str()) < 0;
      names.push_back(name);
    }
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw ddmesh::InputError("no built-in scene '" + show + "'" + did_you_mean(show, names) +
                             "; the scenes: " + list);
  }
  // From the JSON alone: the meshes some scenes read are loaded (and may be absent) only to run.
  for (const auto& [name, text] : ddmesh::builtin_scenes()) {
    const auto json = nlohmann::json::parse(text);
    const size_t objects = json.at("objects").size();
    std::set<std::string> meshes;
    for (const auto& o : json.at("objects"))
      if (o.value("shape", "") == "mesh")
        meshes.insert(std::filesystem::path(o.at("path").get<std::string>()).filename().string());
    std::string reads;
    for (const auto& m : meshes) reads += (reads.empty() ? ", reads " : " ") + m;
    if (!reads.empty()) reads += " (scripts/setup.sh --data)";
    std::printf("%-22s %zu object%s, spacing %g, %d frames%s\n", name.c_str(), objects,
                objects == 1 ? "" : "s", json.value("spacing", 0.0), json.value("frames", 30),
                reads.c_str());
  }
  return 0;
}

// The pictures a second that play a run in real time: its scene's frame_rate (24 unless it
// says) over the frames between pictures (--every), from run.json; 10 without one.
double movie_rate(const std::string& dir) {
  std::ifstream in(std::filesystem::path(dir) / "run.json");
  const auto run = nlohmann::json::parse(in, nullptr, false);
  if (run.is_discarded() || !run.is_object()) return 10;
  const double rate = run.value("scene", nlohmann::json::object()).value("frame_rate", 24.0);
  const int every = run.value("settings", nlohmann::json::object()).value("every", 1);
  return rate / std::max(every, 1);
}

// DIR/contact_sheet.png from the pictures of `chosen` frames, or up to 12 of DIR/png/*.png
// evenly chosen; DIR/movie.mp4 from all of them when ffmpeg is on the PATH.
int movie(const std::string& dir, const std::vector<int>& chosen, double fps) {
  namespace fs = std::filesystem;
  std::vector<fs::path> frames;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "png", ec))
    if (e.path().extension() == ".png") frames.push_back(e.path());
  if (ec || frames.empty())
    throw ddmesh::InputError(dir + ": no png/*.png pictures (run with --format png)");
  std::sort(frames.begin(), frames.end());
  std::vector<fs::path> shown;
  for (int f : chosen) {
    char name[40];
    std::snprintf(name, sizeof name, "frame_%05d.png", f);
    shown.push_back(fs::path(dir) / "png" / name);
    if (!fs::exists(shown.back(), ec))
      throw ddmesh::InputError(shown.back().string() +
                               ": no picture of that frame (see --every of the run)");
  }
  const size_t count = std::min<size_t>(12, frames.size());
  for (size_t k = 0; chosen.empty() && k < count; ++k)
    shown.push_back(frames[count == 1 ? 0 : k * (frames.size() - 1) / (count - 1)]);
  std::vector<std::vector<uint8_t>> pictures;
  int width = 0, height = 0;
  for (size_t k = 0; k < shown.size(); ++k) {
    int w, h;
    pictures.push_back(ddmesh::read_png(shown[k].string(), w, h));
    if (k > 0 && (w != width || h != height))
      throw ddmesh::InputError(shown[k].string() + ": not the size of the other pictures");
    width = w, height = h;
  }
  std::vector<long> numbers;  // the frame of frame_NNNNN.png: the digits after the last '_'
  for (const auto& p : shown) {
    const std::string stem = p.stem().string();
    numbers.push_back(std::atol(stem.c_str() + (stem.find_last_of('_') + 1)));
  }
  int sw, sh;
  const auto sheet = ddmesh::contact_sheet(pictures, numbers, width, height, 4, 3, sw, sh);
  const std::string sheet_path = (fs::path(dir) / "contact_sheet.png").string();
  ddmesh::write_file_atomic(sheet_path, ddmesh::encode_png(sheet, sw, sh));
  std::printf("wrote %s (%zu of %zu frames)\n", sheet_path.c_str(), shown.size(), frames.size());
  if (std::system("command -v ffmpeg > /dev/null 2>&1") == 0) {
    const std::string mp4 = (fs::path(dir) / "movie.mp4").string();
    if (fps <= 0) fps = movie_rate(dir);
    const std::string cmd = "ffmpeg -loglevel error -y -framerate " + shown_number(fps) +
                            " -pattern_type glob -i '" + (fs::path(dir) / "png").string() +
                            "/frame_*.png' -pix_fmt yuv420p '" + mp4 + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("ffmpeg failed: " + cmd);
    std::printf("wrote %s (%g frames a second)\n", mp4.c_str(), fps);
  } else {
    std::printf("ffmpeg is not installed: no movie (apt-get install ffmpeg)\n");
  }
  return 0;
}

int check(const std::string& path, const ddmesh::MeshRules& rules) {
  const ddmesh::MeshReport r = ddmesh::check_mesh(path, rules);
  if (r.vertices > 0) {
    std::printf("%s\n  vertices %zu, faces %zu\n  closed %s, manifold %s, self-intersections %zu\n",
                path.c_str(), r.vertices, r.faces, r.closed ? "yes" : "no",
                r.manifold ? "yes" : "no", r.self_intersections);
    if (r.holes > 0)
      std::printf("  holes %zu (%zu boundary edges), undecided %.3g%% of the solid\n", r.holes,
                  r.boundary_edges, 100 * r.ambiguous_share);
    if (r.faces > 0 && !r.measured) {
      std::printf("  components %zu (not measured further: the mesh is refused)\n", r.components);
    } else if (r.faces > 0) {
      std::printf("  components %zu, ", r.components);
      if (r.genus_known) std::printf("genus %lld, ", (long long)r.genus);
      std::printf(
          "volume %.6g, area %.6g, sharp edges %zu\n"
          "  bounding box [%g, %g, %g] - [%g, %g, %g]\n",
          r.volume, r.area, r.sharp_edges, r.lo.x, r.lo.y, r.lo.z, r.hi.x, r.hi.y, r.hi.z);
    }
  }
  if (r.acceptable()) {
    for (const std::string& w : r.warnings)
      std::fprintf(stderr, "ddmesh: warning: %s\n", w.c_str());
    std::printf(r.warnings.empty() ? "  accepted\n" : "  accepted, with the warnings above\n");
    return 0;
  }
  std::fprintf(stderr, "ddmesh: error: %s\n", r.problem.c_str());
  return 2;
}

// `ddmesh run`'s arguments.
struct RunArgs {
  ddmesh::RunOptions run;
  bool quiet = false;
  std::string scene;
  std::vector<std::string> formats{"ply"};
  std::string png_size;  // WxH
};

CLI::App* add_run_command(CLI::App& app, RunArgs& a) {
  auto* run_cmd = app.add_subcommand("run", "run a scene's frame loop and write its frames");
  run_cmd->add_option("SCENE", a.scene, "scene JSON file or built-in scene name")->required();
  run_cmd
      ->add_option("--frames", a.run.frames, "frames after the initial one (default: the scene's)")
      ->check(in_range(0, 1000000));
  run_cmd->add_option("--out", a.run.out_dir, "output folder (default: out/<scene name>)");
  run_cmd
      ->add_option("--threads", a.run.simulation.threads,
                   "threads of every parallel step (default 1)")
      ->check(in_range(1, ddmesh::kMaxThreads));
  run_cmd->add_option("--locator", a.run.simulation.locator, "point locator for relabeling")
      ->check(CLI::IsMember(ddmesh::locator_names()));
  run_cmd
      ->add_option("--grid-density", a.run.simulation.grid_density,
                   "the grids' density rho (default 1 for grid, 1.5 for grid+, 2 for region, 1/8 "
                   "for the walks' seed grid)")
      ->check(positive());
  run_cmd
      ->add_option("--remesh", a.run.simulation.remesh,
                   "local: update the previous frame's mesh where it changed; rebuild: "
                   "triangulate anew (the same cells; default: the scene's, local)")
      ->check(CLI::IsMember({"local", "rebuild"}));
  run_cmd->add_flag("--quiet", a.quiet, "no progress lines");
  run_cmd
      ->add_option("--format", a.formats,
                   "files per frame: ply, obj, vtu, png, vdb (level sets; default ply)")
      ->delimiter(',')
      ->check(CLI::IsMember(ddmesh::format_names()));
  run_cmd->add_option("--png-size", a.png_size,
                      "PNG pictures' WIDTHxHEIGHT (default: the scene's view size, 960x720)");
  run_cmd->add_flag("--cutaway", a.run.formats.cutaway,
                    "PNG pictures cut the objects open by a vertical plane through the middle, "
                    "the tetrahedra on the cut outlined (with --format png)");
  run_cmd->add_option("--every", a.run.every, "write every k-th frame (and the last)")
      ->check(in_range(1, 1000000));
  run_cmd
      ->add_option("--checkpoint-every", a.run.checkpoint_every,
                   "frames between checkpoints, 0 for none (default: the scene's, 10)")
      ->check(in_range(0, 1000000));
  run_cmd->add_flag("--force", a.run.force, "overwrite a folder that holds a previous run");
  run_cmd->add_flag("--resume", a.run.resume,
                    "go on from the folder's last checkpoint, with the run's settings");

  return run_cmd;
}

// `ddmesh bench relabel|frame|remesh`.
struct BenchCommands {
  CLI::App *relabel, *frame, *remesh, *inside, *enright, *zalesak, *air, *memory;
};

BenchCommands add_bench_commands(CLI::App& app, ddmesh::BenchOptions& bench,
                                 ddmesh::InsideBenchOptions& inside,
                                 ddmesh::FidelityOptions& fidelity, ddmesh::AirBenchOptions& air) {
  auto* bench_cmd = app.add_subcommand("bench", "side-by-side benchmarks");
  bench_cmd->require_subcommand(1);
  auto* bench_relabel = bench_cmd->add_subcommand(
      "relabel", "relabel the same frame with every locator and compare with cgal");
  auto* bench_frame = bench_cmd->add_subcommand(
      "frame", "time whole frames with the cgal pipeline and with the other locators");
  auto* bench_remesh = bench_cmd->add_subcommand(
      "remesh", "remesh consecutive frames: serial and parallel rebuilds, local update");
  auto* bench_memory = bench_cmd->add_subcommand(
      "memory", "resident memory by stage and by array, per cell (the last of --threads)");
  for (auto* cmd : {bench_relabel, bench_frame, bench_remesh, bench_memory}) {
    cmd->add_option("--scene", bench.scene, "scene file or built-in name (torus, cube, ...)");
    cmd->add_option("--air", bench.air,
                    "the scene's air lattice instead of its own: uniform (the thesis') or graded")
        ->check(CLI::IsMember({"uniform", "graded"}));
    cmd->add_option("--cells", bench.cells, "target cell count (the spacing is scaled)")
        ->check(in_range(100.0, 2e8));
    cmd->add_option("--threads", bench.threads, "thread counts, e.g. 1,2")
        ->delimiter(',')
        ->check(in_range(1, ddmesh::kMaxThreads));
    cmd->add_option("--repeat", bench.repeat, "runs per measurement (median)")
        ->check(in_range(1, 1000));
    cmd->add_option("--json", bench.json, "write the results as JSON");
    cmd->add_option("--locators", bench.locators, "locators to compare (default: all)")
        ->delimiter(',')
        ->check(CLI::IsMember(ddmesh::locator_names()));
    cmd->add_option("--grid-density", bench.grid_density, "the grids' rho (default: each's own)")
        ->check(positive());
  }
  bench_relabel->add_option("--warmup", bench.warmup, "frames run before the measured one")
      ->check(in_range(0, 1000));
  for (auto* cmd : {bench_frame, bench_remesh, bench_memory})
    cmd->add_option("--frames", bench.frames, "frames to run")->check(in_range(1, 1000));
  auto* bench_inside = bench_cmd->add_subcommand(
      "inside", "the inside test of mesh solids against the tests it replaced");
  inside.meshes = {"data/cow.off", "data/elephant.off"};
  bench_inside
      ->add_option("--meshes", inside.meshes, "mesh files (default: CGAL's cow and elephant)")
      ->delimiter(',');
  bench_inside->add_option("--spacing", inside.spacing, "spacing, a share of the largest side")
      ->check(in_range(1e-4, 1.0));
  bench_inside->add_option("--repeat", inside.repeat, "runs per measurement (median)")
      ->check(in_range(1, 1000));

  auto* bench_enright = bench_cmd->add_subcommand(
      "enright", "Enright's deformation of a sphere: ddmesh against OpenVDB's level set");
  auto* bench_zalesak = bench_cmd->add_subcommand(
      "zalesak", "Zalesak's slotted sphere turned once: ddmesh against OpenVDB's level set");
  for (auto* cmd : {bench_enright, bench_zalesak}) {
    cmd->add_option("--h", fidelity.h, "spacing and voxel size (default: the scene's, 0.01)")
        ->check(in_range(0.002, 0.2));
    cmd->add_option("--frames", fidelity.frames, "frames a period (default: the scene's)")
        ->check(in_range(2, 100000));
    cmd->add_option("--threads", fidelity.threads, "thread counts, e.g. 1,2")
        ->delimiter(',')
        ->check(in_range(1, ddmesh::kMaxThreads));
    cmd->add_flag("!--no-openvdb", fidelity.openvdb, "run ddmesh only");
    cmd->add_option("--scene", fidelity.scene,
                    "a scene file to run instead of the test's built-in one (one object, a "
                    "velocity_field motion)");
    cmd->add_option("--json", fidelity.json, "write the results as JSON");
    cmd->add_option("--pictures", fidelity.pictures,
                    "a folder for TEST.png: both surfaces at T/2 and T");
    cmd->add_option("--air", fidelity.air,
                    "run ddmesh with each of these air lattices, e.g. uniform,graded "
                    "(default: the scene's)")
        ->delimiter(',')
        ->check(CLI::IsMember({"uniform", "graded"}));
  }

  auto* bench_air = bench_cmd->add_subcommand(
      "air", "the built-in scenes with uniform and with graded air: cells, time, volume");
  bench_air->add_option("--scenes", air.scenes, "built-in scenes (default: all)")->delimiter(',');
  bench_air->add_option("--frames", air.frames, "frames a scene (default: the scene's)")
      ->check(in_range(1, 100000));
  bench_air->add_option("--threads", air.threads, "threads")
      ->check(in_range(1, ddmesh::kMaxThreads));
  bench_air->add_option("--json", air.json, "write the results as JSON");

  return {bench_relabel, bench_frame,   bench_remesh, bench_inside,
          bench_enright, bench_zalesak, bench_air,    bench_memory};
}

// `ddmesh bench collision`, under the bench command.
CLI::App* add_bench_collision(CLI::App& app, ddmesh::CollisionBenchOptions& o) {
  auto* cmd = app.get_subcommand("bench")->add_subcommand(
      "collision", "a collision scene's surfaces against the exact shape its motion gives");
  cmd->add_option("--scene", o.scene,
                  "a built-in name or scene file: a collision of two objects (default: demo)");
  cmd->add_option("--every", o.every, "measure every this many frames (and the last)")
      ->check(in_range(1, 100000));
  cmd->add_option("--frames", o.frames, "frames to run (default: the scene's)")
      ->check(in_range(1, 100000));
  cmd->add_option("--threads", o.threads, "threads")->check(in_range(1, ddmesh::kMaxThreads));
  cmd->add_option("--json", o.json, "write the results as JSON");
  cmd->add_option("--pictures", o.pictures, "a folder for SCENE_collision.png");
  return cmd;
}

// `ddmesh run`'s options as RunOptions: the formats, --png-size, and the options typed (for
// a resume to check against the run's).
void finish_run_options(RunArgs& args, const CLI::App& run_cmd) {
  const bool cutaway = args.run.formats.cutaway;
  args.run.formats = ddmesh::formats_named(args.formats);
  args.run.formats.cutaway = cutaway;
  if (!args.png_size.empty()) {
    int w = 0, h = 0;
    char rest = 0;
    if (std::sscanf(args.png_size.c_str(), "%dx%d%c", &w, &h, &rest) != 2 || w < 16 || h < 16 ||
        w > 8192 || h > 8192)
      throw ddmesh::InputError(
          "--png-size: must be WIDTHxHEIGHT, whole pixels from 16 to "
          "8192 (960x720 is the default), got " +
          args.png_size);
    args.run.formats.png_width = w, args.run.formats.png_height = h;
  }
  for (const auto& [key, option] : {std::pair{"frames", "--frames"},
                                    {"png_size", "--png-size"},
                                    {"threads", "--threads"},
                                    {"locator", "--locator"},
                                    {"grid_density", "--grid-density"},
                                    {"remesh", "--remesh"},
                                    {"formats", "--format"},
                                    {"every", "--every"},
                                    {"checkpoint_every", "--checkpoint-every"},
                                    {"cutaway", "--cutaway"}})
    if (run_cmd.count(option)) args.run.given.insert(key);
}

}  // namespace

int main(int argc, char** argv) {
  ddmesh::keep_freed_memory_for_reuse();
  CLI::App app{"ddmesh: deformable objects as labeled Delaunay tetrahedral meshes"};
  app.set_version_flag("--version", std::string("ddmesh ") + ddmesh::version());
  app.require_subcommand(1);

  RunArgs args;
  CLI::App* run_cmd = add_run_command(app, args);

  std::string show_scene;
  app.add_subcommand("scenes", "list the built-in scenes")
      ->add_option("--show", show_scene,
                   "print the JSON of this built-in scene (a start for a scene of one's own)");
  std::string movie_dir;
  auto* movie_cmd = app.add_subcommand(
      "movie", "a contact sheet of a run's pictures, and an MP4 when ffmpeg is installed");
  movie_cmd->add_option("DIR", movie_dir, "a run folder written with --format png")->required();
  std::vector<int> movie_frames;
  movie_cmd
      ->add_option("--frames", movie_frames, "the frames on the contact sheet (default: 12 evenly)")
      ->delimiter(',');
  double movie_fps = 0;
  movie_cmd
      ->add_option("--fps", movie_fps,
                   "the MP4's pictures a second (default: the run's in real time, the scene's "
                   "frame_rate over --every)")
      ->check(in_range(0.1, 1000));
  ddmesh_cli::BlenderOptions blender;
  auto* blender_cmd = app.add_subcommand(
      "blender", "a run as a Blender scene, DIR/scene.blend; with --render, Cycles pictures");
  blender_cmd->add_option("DIR", blender.dir, "a run folder with PLY frames")->required();
  blender_cmd->add_flag("--render", blender.render,
                        "render every written frame with Cycles on the CPU into DIR/blender/");
  blender_cmd
      ->add_option("--frames", blender.frames,
                   "with --render: the frames to render (default: every written one)")
      ->delimiter(',')
      ->check(in_range(0, 1e9));
  blender_cmd->add_option("--samples", blender.samples, "Cycles samples a pixel (default 16)")
      ->check(in_range(1, 100000));
  blender_cmd
      ->add_option("--percent", blender.percent,
                   "picture size, percent of the PNG pictures' 960 by 720 (default 100)")
      ->check(in_range(1, 400));
  std::string mesh_path;
  auto* check_cmd = app.add_subcommand("check", "what ddmesh sees in a mesh file");
  check_cmd->add_option("MESHFILE", mesh_path, "OFF, OBJ, STL or PLY file")->required();
  ddmesh::MeshRules mesh_rules;
  check_cmd->add_flag("--strict", mesh_rules.strict,
                      "refuse any defect, as a scene object's \"strict\": true does");
  check_cmd->add_flag("--allow-self-intersections", mesh_rules.allow_self_intersections,
                      "with --strict: accept intersecting faces");

  ddmesh::BenchOptions bench;
  ddmesh::InsideBenchOptions inside;
  ddmesh::FidelityOptions fidelity;
  ddmesh::AirBenchOptions air;
  const BenchCommands benches = add_bench_commands(app, bench, inside, fidelity, air);
  ddmesh::CollisionBenchOptions collision;
  const CLI::App* bench_collision = add_bench_collision(app, collision);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "ddmesh: error: %s\n", usage_error(app, e, argc, argv).c_str());
    return 2;
  }

  try {
    if (app.got_subcommand("scenes")) return list_scenes(show_scene);
    if (check_cmd->parsed()) return check(mesh_path, mesh_rules);
    if (movie_cmd->parsed()) return movie(movie_dir, movie_frames, movie_fps);
    if (blender_cmd->parsed()) return ddmesh_cli::blender(blender);
    if (benches.relabel->parsed()) return ddmesh::bench_relabel(bench);
    if (benches.frame->parsed()) return ddmesh::bench_frame(bench);
    if (benches.remesh->parsed()) return ddmesh::bench_remesh(bench);
    if (benches.memory->parsed()) return ddmesh::bench_memory(bench);
    if (benches.inside->parsed()) return ddmesh::bench_inside(inside);
    if (benches.air->parsed()) return ddmesh::bench_air(air);
    if (bench_collision->parsed()) return ddmesh::bench_collision(collision);
    for (auto* cmd : {benches.enright, benches.zalesak})
      if (cmd->parsed()) {
        fidelity.test = cmd->get_name();
        return ddmesh::bench_fidelity(fidelity);
      }
    finish_run_options(args, *run_cmd);
    return run_scene(args.scene, args.run, args.quiet);
  } catch (const ddmesh::InputError& e) {
    std::fprintf(stderr, "ddmesh: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ddmesh: internal error: %s\n", e.what());
    return 1;
  }
}
