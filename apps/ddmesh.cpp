// ddmesh command line: run a scene, list the built-in scenes.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>

#include "../bench/side_by_side.hpp"
#include "ddmesh/error.hpp"
#include "ddmesh/io/atomic_file.hpp"
#include "ddmesh/io/png.hpp"
#include "ddmesh/locate/locator.hpp"
#include "ddmesh/scene.hpp"
#include "ddmesh/shapes/mesh_solid.hpp"
#include "ddmesh/simulation.hpp"

namespace {

int list_scenes() {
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

// DIR/contact_sheet.png from the pictures of `chosen` frames, or up to 12 of DIR/png/*.png
// evenly chosen; DIR/movie.mp4 from all of them when ffmpeg is on the PATH.
int movie(const std::string& dir, const std::vector<int>& chosen) {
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
  int sw, sh;
  const auto sheet = ddmesh::contact_sheet(pictures, width, height, 4, 3, sw, sh);
  const std::string sheet_path = (fs::path(dir) / "contact_sheet.png").string();
  ddmesh::write_file_atomic(sheet_path, ddmesh::encode_png(sheet, sw, sh));
  std::printf("wrote %s (%zu of %zu frames)\n", sheet_path.c_str(), shown.size(), frames.size());
  if (std::system("command -v ffmpeg > /dev/null 2>&1") == 0) {
    const std::string mp4 = (fs::path(dir) / "movie.mp4").string();
    const std::string cmd = "ffmpeg -loglevel error -y -framerate 10 -pattern_type glob -i '" +
                            (fs::path(dir) / "png").string() + "/frame_*.png' -pix_fmt yuv420p '" +
                            mp4 + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("ffmpeg failed: " + cmd);
    std::printf("wrote %s\n", mp4.c_str());
  } else {
    std::printf("ffmpeg is not installed: no movie (apt-get install ffmpeg)\n");
  }
  return 0;
}

int check(const std::string& path) {
  const ddmesh::MeshReport r = ddmesh::check_mesh(path);
  if (r.vertices > 0) {
    std::printf("%s\n  vertices %zu, faces %zu\n  closed %s, manifold %s, self-intersections %zu\n",
                path.c_str(), r.vertices, r.faces, r.closed ? "yes" : "no",
                r.manifold ? "yes" : "no", r.self_intersections);
    if (r.faces > 0)
      std::printf(
          "  components %zu, genus %lld, volume %.6g, area %.6g, sharp edges %zu\n"
          "  bounding box [%g, %g, %g] - [%g, %g, %g]\n",
          r.components, (long long)r.genus, r.volume, r.area, r.sharp_edges, r.lo.x, r.lo.y, r.lo.z,
          r.hi.x, r.hi.y, r.hi.z);
  }
  if (r.acceptable()) {
    std::printf("  accepted\n");
    return 0;
  }
  std::fprintf(stderr, "ddmesh: error: %s\n", r.problem.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ddmesh: deformable objects as labeled Delaunay tetrahedral meshes"};
  app.require_subcommand(1);

  ddmesh::RunOptions run;
  std::string scene_arg;
  auto* run_cmd = app.add_subcommand("run", "run a scene's frame loop and write its frames");
  run_cmd->add_option("SCENE", scene_arg, "scene JSON file or built-in scene name")->required();
  run_cmd->add_option("--frames", run.frames, "frames after the initial one (default: the scene's)")
      ->check(CLI::Range(0, 1000000));
  run_cmd->add_option("--out", run.out_dir, "output folder (default: out/<scene name>)");
  run_cmd->add_option("--threads", run.threads, "threads for relabeling")
      ->check(CLI::Range(1, 1024));
  run_cmd->add_option("--locator", run.locator, "point locator for relabeling")
      ->check(CLI::IsMember(ddmesh::locator_names()));
  run_cmd
      ->add_option("--grid-density", run.grid_density,
                   "the grids' density rho (default 1 for grid, 1.5 for grid+, 2 for region, 1/8 "
                   "for the walks' seed grid)")
      ->check(CLI::PositiveNumber);
  run_cmd->add_flag("--quiet", run.quiet, "no progress lines");
  std::vector<std::string> formats{"ply"};
  run_cmd->add_option("--format", formats, "files per frame: ply, obj, vtu, png (default ply)")
      ->delimiter(',')
      ->check(CLI::IsMember({"ply", "obj", "vtu", "png"}));
  run_cmd->add_flag("--cutaway", run.cutaway,
                    "PNG pictures cut the objects open by a vertical plane through the middle, "
                    "the tetrahedra on the cut outlined (with --format png)");
  run_cmd->add_option("--every", run.every, "write every k-th frame (and the last)")
      ->check(CLI::Range(1, 1000000));
  run_cmd
      ->add_option("--checkpoint-every", run.checkpoint_every,
                   "frames between checkpoints, 0 for none (default: the scene's, 10)")
      ->check(CLI::Range(0, 1000000));
  run_cmd->add_flag("--force", run.force, "overwrite a folder that holds a previous run");
  run_cmd->add_flag("--resume", run.resume, "go on from the folder's last checkpoint");

  app.add_subcommand("scenes", "list the built-in scenes");
  std::string movie_dir;
  auto* movie_cmd = app.add_subcommand(
      "movie", "a contact sheet of a run's pictures, and an MP4 when ffmpeg is installed");
  movie_cmd->add_option("DIR", movie_dir, "a run folder written with --format png")->required();
  std::vector<int> movie_frames;
  movie_cmd
      ->add_option("--frames", movie_frames, "the frames on the contact sheet (default: 12 evenly)")
      ->delimiter(',');
  std::string mesh_path;
  auto* check_cmd = app.add_subcommand("check", "what ddmesh sees in a mesh file");
  check_cmd->add_option("MESHFILE", mesh_path, "OFF, OBJ, STL or PLY file")->required();

  ddmesh::BenchOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "side-by-side benchmarks of the locators");
  bench_cmd->require_subcommand(1);
  auto* bench_relabel = bench_cmd->add_subcommand(
      "relabel", "relabel the same frame with every locator and compare with cgal");
  auto* bench_frame = bench_cmd->add_subcommand(
      "frame", "time whole frames with the cgal pipeline and with the other locators");
  auto* bench_remesh = bench_cmd->add_subcommand(
      "remesh", "triangulate the same points serially and with CGAL's Parallel_tag");
  for (auto* cmd : {bench_relabel, bench_frame, bench_remesh}) {
    cmd->add_option("--scene", bench.scene, "scene file or built-in name (torus, cube, ...)");
    cmd->add_option("--cells", bench.cells, "target cell count (the spacing is scaled)")
        ->check(CLI::Range(100.0, 2e8));
    cmd->add_option("--threads", bench.threads, "thread counts, e.g. 1,2")
        ->delimiter(',')
        ->check(CLI::Range(1, 1024));
    cmd->add_option("--repeat", bench.repeat, "runs per measurement (median)")
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--json", bench.json, "write the results as JSON");
    cmd->add_option("--locators", bench.locators, "locators to compare (default: all)")
        ->delimiter(',')
        ->check(CLI::IsMember(ddmesh::locator_names()));
    cmd->add_option("--grid-density", bench.grid_density, "the grids' rho (default: each's own)")
        ->check(CLI::PositiveNumber);
  }
  bench_relabel->add_option("--warmup", bench.warmup, "frames run before the measured one")
      ->check(CLI::Range(0, 1000));
  bench_frame->add_option("--frames", bench.frames, "frames to run")->check(CLI::Range(1, 1000));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  try {
    if (app.got_subcommand("scenes")) return list_scenes();
    if (check_cmd->parsed()) return check(mesh_path);
    if (movie_cmd->parsed()) return movie(movie_dir, movie_frames);
    if (bench_relabel->parsed()) return ddmesh::bench_relabel(bench);
    if (bench_frame->parsed()) return ddmesh::bench_frame(bench);
    if (bench_remesh->parsed()) return ddmesh::bench_remesh(bench);
    run.ply = std::find(formats.begin(), formats.end(), "ply") != formats.end();
    run.obj = std::find(formats.begin(), formats.end(), "obj") != formats.end();
    run.vtu = std::find(formats.begin(), formats.end(), "vtu") != formats.end();
    run.png = std::find(formats.begin(), formats.end(), "png") != formats.end();
    if (run.cutaway && !run.png)
      throw ddmesh::InputError("--cutaway draws PNG pictures: add png to --format");
    const ddmesh::Scene scene = ddmesh::load_scene(scene_arg);
    const ddmesh::RunResult result = ddmesh::run_simulation(scene, scene_arg, run);
    const char* dir = result.dir.c_str();
    if (!run.quiet && result.exit_code == 0)
      std::printf("wrote %s/frames/, %s/metrics.jsonl, %s/run.json\n", dir, dir, dir);
    return result.exit_code;
  } catch (const ddmesh::InputError& e) {
    std::fprintf(stderr, "ddmesh: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ddmesh: internal error: %s\n", e.what());
    return 1;
  }
}
