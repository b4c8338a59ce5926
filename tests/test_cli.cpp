// The command line end to end: a short run's files, and bad input refused cleanly.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "ddmesh/io/atomic_file.hpp"
#include "ddmesh/io/png.hpp"
#include "ddmesh/scene/scene.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using test_support::Result;
using test_support::run;
using test_support::temp_dir;

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

const char* kGoodScene = R"({
  "name": "small", "spacing": 0.12, "domain_margin": 0.3, "frames": 2, "seed": 3,
  "objects": [{"shape": "sphere", "radius": 0.5, "material": 1},
              {"shape": "box", "size": [0.6, 0.6, 0.6], "material": 2,
               "transform": {"translate": [1.3, 0, 0]}}],
  "motion": {"type": "rigid", "rotate_deg_per_frame": [0, 0, 5], "jitter": 0.1}
})";

// Reads a PLY header: element counts and whether the format is binary.
std::map<std::string, long> ply_header(const fs::path& p, std::string* format) {
  std::ifstream in(p, std::ios::binary);
  std::string line;
  std::map<std::string, long> counts;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ss(line);
    std::string word, name;
    ss >> word;
    if (word == "format") ss >> *format;
    if (word == "element") {
      long n;
      ss >> name >> n;
      counts[name] = n;
    }
  }
  return counts;
}

}  // namespace

TEST(Cli, RunWritesFramesMetricsAndRunJson) {
  const fs::path d = temp_dir("good");
  write(d / "scene.json", kGoodScene);
  const Result r =
      run("run " + (d / "scene.json").string() + " --out " + (d / "out").string() + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.output;
  for (int f = 0; f <= 2; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.ply", f);
    const fs::path ply = d / "out" / "frames" / name;
    ASSERT_TRUE(fs::exists(ply)) << ply;
    std::string format;
    const auto counts = ply_header(ply, &format);
    EXPECT_EQ(format, "binary_little_endian");
    EXPECT_GT(counts.at("vertex"), 100);
    EXPECT_GT(counts.at("face"), 100);
    // 19 bytes a vertex (x, y, z, red, green, blue, material), 13 a face after the header.
    const auto size = fs::file_size(ply);
    EXPECT_GT(size, size_t(counts.at("vertex") * 19 + counts.at("face") * 13));
  }
  std::ifstream metrics(d / "out" / "metrics.jsonl");
  std::string line;
  int lines = 0;
  while (std::getline(metrics, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j.at("frame").get<int>(), lines);
    for (const char* k : {"motion", "remesh", "locator_build", "relabel", "surface", "output"})
      EXPECT_TRUE(j.at("timings_s").contains(k)) << k;
    // The remesh's parts are inside the remesh step, and every remesh triangulates.
    double parts = 0;
    for (const auto& [part, s] : j.at("remesh_parts_s").items()) parts += s.get<double>();
    EXPECT_LE(parts, j.at("timings_s").at("remesh").get<double>() + 1e-9);
    if (lines > 0) EXPECT_GT(j.at("remesh_parts_s").at("triangulate").get<double>(), 0);
    // Frame 0 is not relabeled but measures its identity drift; every later frame locates a
    // query for each of its cells.
    EXPECT_EQ(j.contains("identity_drift"), lines == 0);
    if (lines == 0) {
      EXPECT_LT(j.at("identity_drift").get<double>(), 0.01);
      EXPECT_EQ(j.at("queries").get<uint64_t>(), 0u);
    } else {
      EXPECT_EQ(j.at("queries").get<uint64_t>(), j.at("cells").get<uint64_t>());
      EXPECT_GT(j.at("inside_tests").get<uint64_t>(), 0u);
    }
    for (const char* m : {"1", "2"}) {
      const auto& mat = j.at("materials").at(m);
      EXPECT_TRUE(mat.at("closed").get<bool>()) << "material " << m << " frame " << lines;
      EXPECT_EQ(mat.at("components").get<int>(), 1);
      EXPECT_EQ(mat.at("euler_characteristic").get<int>(), 2);
      EXPECT_GT(mat.at("volume").get<double>(), 0);
      EXPECT_GT(mat.at("area").get<double>(), 0);
    }
    ++lines;
  }
  EXPECT_EQ(lines, 3);
  const auto run_json = nlohmann::json::parse(std::ifstream(d / "out" / "run.json"));
  EXPECT_EQ(run_json.at("status"), "complete");
  EXPECT_EQ(run_json.at("scene").at("name"), "small");
  // Its stages, in order, are the keys of every frame's timings but their total (what
  // report.py plots, in that order).
  std::set<std::string> stages;
  for (const auto& s : run_json.at("stages")) stages.insert(s.get<std::string>());
  EXPECT_EQ(stages.size(), run_json.at("stages").size());
  EXPECT_EQ(run_json.at("stages").front(), "motion");
  std::ifstream again(d / "out" / "metrics.jsonl");
  for (std::string row; std::getline(again, row);) {
    const auto frame = nlohmann::json::parse(row);
    std::set<std::string> keys;
    for (const auto& [k, v] : frame.at("timings_s").items())
      if (k != "total") keys.insert(k);
    EXPECT_EQ(keys, stages);
  }
}

TEST(Cli, ScenesListsTheBuiltInScenes) {
  const Result r = run("scenes");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("demo"), std::string::npos) << r.output;
  // --show prints a scene's JSON, the file's, which runs as a scene of one's own.
  const Result show = run("scenes --show demo");
  ASSERT_EQ(show.code, 0) << show.output;
  EXPECT_EQ(nlohmann::json::parse(show.output),
            nlohmann::json::parse(std::ifstream(DDMESH_SOURCE_DIR "/examples/scenes/demo.json")));
  const Result wrong = run("scenes --show dmeo");
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.output.find("no built-in scene 'dmeo' (did you mean demo?)"), std::string::npos)
      << wrong.output;
}

namespace {

// A bad scene: exit code 2, a message holding `fragment`, and no output folder.
void expect_refused(const std::string& name, const std::string& scene,
                    const std::string& fragment) {
  const fs::path d = temp_dir("bad_" + name);
  write(d / "scene.json", scene);
  const Result r = run("run " + (d / "scene.json").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << name << ": " << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << name << ": " << r.output;
  EXPECT_NE(r.output.find("scene.json"), std::string::npos) << name << ": names the file";
  EXPECT_FALSE(fs::exists(d / "out")) << name << ": left an output folder";
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << name << ": one line";
}

std::string with(const std::string& from, const std::string& to) {
  std::string s = kGoodScene;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST(Cli, BadScenesAreRefusedWithExitCodeTwo) {
  expect_refused("empty", "", "empty");
  expect_refused("not_json", "{\"spacing\": 0.1,", "not valid JSON");
  expect_refused("missing_spacing", with("\"spacing\": 0.12,", ""), "spacing: missing");
  expect_refused("negative_spacing", with("\"spacing\": 0.12", "\"spacing\": -0.1"),
                 "spacing: must be positive");
  expect_refused("nan_transform", with("[1.3, 0, 0]", "[NaN, 0, 0]"), "not valid JSON");
  expect_refused(
      "huge_transform", with("[1.3, 0, 0]", "[1e999, 0, 0]"),
      "not valid JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'");
  expect_refused("unknown_key", with("\"radius\": 0.5", "\"radius\": 0.5, \"radios\": 1"),
                 "objects[0]: unknown key 'radios'");
  expect_refused("wrong_type", with("\"radius\": 0.5", "\"radius\": \"big\""),
                 "objects[0].radius: must be a number");
  expect_refused("unknown_shape", with("\"shape\": \"box\"", "\"shape\": \"cone\""),
                 "objects[1].shape: unknown shape 'cone'");
  expect_refused("bad_motion", with("\"type\": \"rigid\"", "\"type\": \"wobble\""),
                 "motion.type: unknown motion 'wobble'");
  expect_refused("no_objects", R"({"spacing": 0.1, "objects": []})", "objects: must be");
  expect_refused("absurd_spacing", with("\"spacing\": 0.12", "\"spacing\": 1e-5"),
                 "more than this machine's memory");
  expect_refused("zero_frames", with("\"frames\": 2", "\"frames\": 0"), "frames: must be in");
}

TEST(Cli, UnreadableSceneAndBadOptions) {
  Result r = run("run /nonexistent/scene.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/nonexistent/scene.json"), std::string::npos) << r.output;
  r = run("run demo --locator nowhere");
  EXPECT_EQ(r.code, 2) << r.output;
  r = run("run demo --threads 0");
  EXPECT_EQ(r.code, 2) << r.output;
  r = run("");
  EXPECT_EQ(r.code, 2) << r.output;
  const fs::path d = temp_dir("dir_scene");
  r = run("run " + d.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("is a directory"), std::string::npos) << r.output;
}

// Every usage error is one line, "ddmesh: error: ...", that says what to type instead.
TEST(Cli, UsageErrorsAreOneLineThatSaysWhatToDo) {
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"runn cube", "unknown command 'runn' (did you mean run?); the commands: run, scenes"},
           {"run cube --frame 2", "unknown option --frame (did you mean --frames?)"},
           {"run cube --grid-density 0", "--grid-density: must be a positive number, got 0"},
           {"run cube --threads 0", "--threads: must be from 1 to 1024, got 0"},
           {"run cube --locator nowhere", "--locator: nowhere not in {"},
           {"bench relabl", "unknown command 'relabl' (did you mean relabel?)"},
           {"", "a command is required: run, scenes, movie, blender, check, bench"}}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.output.rfind("ddmesh: error: ", 0), 0u) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--help"), std::string::npos) << r.output;
  }
}

TEST(Cli, RefusesAnOutputFolderHoldingSomethingElse) {
  const fs::path d = temp_dir("occupied");
  write(d / "scene.json", kGoodScene);
  fs::create_directories(d / "out");
  write(d / "out" / "thesis.tex", "precious");
  const Result r = run("run " + (d / "scene.json").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(fs::exists(d / "out" / "thesis.tex"));
  EXPECT_FALSE(fs::exists(d / "out" / "frames"));
}

TEST(Cli, RefusesALocatorGridTooLargeForMemoryBeforeWritingAnything) {
  const fs::path d = temp_dir("huge_grid");
  write(d / "scene.json", kGoodScene);
  for (const char* locator : {"walk", "region", "grid+"}) {
    const Result r = run("run " + (d / "scene.json").string() + " --frames 1 --locator " + locator +
                         " --grid-density 1e12 --out " + (d / "out").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("--grid-density"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("memory"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d / "out")) << locator << ": left an output folder";
  }
}

// `ddmesh bench memory`: a stage of frame 0 and five a frame, each with a high-water mark no
// lower than the memory it started with; the frame's arrays as their element sizes say
// (16 bytes a cell for its vertices, 24 a point for its positions).
TEST(Cli, BenchMemoryMeasuresEveryStageAndTheFramesArrays) {
  const fs::path json = temp_dir("bench_memory") / "memory.json";
  const Result r = run("bench memory --scene sphere --cells 20000 --frames 2 --threads 1 --json " +
                       json.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(std::ifstream(json));
  const auto& stages = j.at("stages");
  ASSERT_EQ(stages.size(), 11u);
  EXPECT_EQ(stages[0].at("stage"), "frame 0");
  EXPECT_EQ(stages[10].at("stage"), "frame 2: surface");
  for (const auto& s : stages) {
    EXPECT_GE(s.at("peak").get<double>(), s.at("rss_before").get<double>()) << s.dump();
    EXPECT_GE(s.at("peak").get<double>(), s.at("rss_after").get<double>()) << s.dump();
  }
  const double cells = j.at("cells");
  EXPECT_GT(cells, 10000);
  EXPECT_GE(j.at("arrays").at("cells (4 x uint32)").get<double>(), 16 * cells);
  EXPECT_LT(j.at("arrays").at("cells (4 x uint32)").get<double>(), 2 * 16 * cells);
}

TEST(Cli, BenchRelabelComparesEveryLocatorWithCgal) {
  const fs::path d = temp_dir("bench");
  const fs::path json = d / "bench.json";
  const Result r =
      run("bench relabel --scene sphere --cells 8000 --repeat 1 --warmup 1 "
          "--threads 1,2 --json " +
          json.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(std::ifstream(json));
  EXPECT_GT(j.at("queries").get<int>(), 1000);
  EXPECT_GT(j.at("floor_s").get<double>(), 0);
  std::set<std::string> seen;
  for (const auto& row : j.at("results")) {
    const std::string name = row.at("locator");
    seen.insert(name + "/" + std::to_string(row.at("threads").get<int>()));
    EXPECT_EQ(row.at("labels_differing_from_cgal").get<int>(), 0) << name;
    EXPECT_GT(row.at("total_s").get<double>(), 0) << name;
    for (const char* k : {"build_s", "query_s", "ns_per_query", "memory_bytes", "speedup_vs_cgal"})
      EXPECT_TRUE(row.contains(k)) << name << " " << k;
  }
  for (const char* name : {"cgal", "grid", "grid+", "walk", "walk-lagrange", "region", "brute"})
    for (const char* t : {"1", "2"})
      EXPECT_EQ(seen.count(std::string(name) + "/" + t), 1u) << name << " " << t;
}

namespace {

// Runs a short run writing PLY and VTU every second frame; returns its folder.
fs::path vtu_run() {
  const fs::path d = temp_dir("vtu");
  std::ofstream(d / "scene.json") << kGoodScene;
  const Result r = run("run " + (d / "scene.json").string() + " --frames 3 --every 2 --format " +
                       "ply,vtu --quiet --out " + (d / "out").string());
  EXPECT_EQ(r.code, 0) << r.output;
  return d / "out";
}

std::vector<nlohmann::json> metrics_of(const fs::path& out) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(out / "metrics.jsonl");
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

}  // namespace

TEST(Cli, VtuFramesAndTheirCollection) {
  const fs::path out = vtu_run();
  const auto rows = metrics_of(out);
  ASSERT_EQ(rows.size(), 4u);
  for (int f : {0, 2, 3}) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.vtu", f);
    std::ifstream in(out / "frames" / name, std::ios::binary);
    ASSERT_TRUE(in) << name;
    std::string head(2000, '\0');
    in.read(head.data(), head.size());
    const std::string expect = "<Piece NumberOfPoints=\"" + rows[f]["vertices"].dump() +
                               "\" NumberOfCells=\"" + rows[f]["cells"].dump() + "\">";
    EXPECT_NE(head.find(expect), std::string::npos) << name;
  }
  EXPECT_FALSE(fs::exists(out / "frames" / "frame_00001.vtu"));
  EXPECT_FALSE(fs::exists(out / "frames" / "frame_00001.ply"));
  std::ifstream pvd(out / "series.pvd");
  std::stringstream text;
  text << pvd.rdbuf();
  for (const char* f :
       {"frames/frame_00000.vtu", "frames/frame_00002.vtu", "frames/frame_00003.vtu"})
    EXPECT_NE(text.str().find(f), std::string::npos) << f;
}

TEST(Cli, VtuFramesLoadInVtksOwnReader) {
  if (std::system("/usr/bin/python3 -c 'import vtk' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-vtk9 is not installed (scripts/setup.sh --data installs it)";
  const fs::path out = vtu_run();
  const auto rows = metrics_of(out);
  const fs::path script = out / "read.py";
  std::ofstream(script)
      << "import sys, vtk\n"
         "r = vtk.vtkXMLUnstructuredGridReader()\n"
         "r.SetFileName(sys.argv[1]); r.Update(); g = r.GetOutput()\n"
         "m = g.GetCellData().GetArray('material')\n"
         "pd = g.GetPointData()\n"
         "print(g.GetNumberOfPoints(), g.GetNumberOfCells(), int(m.GetRange()[1]),\n"
         "      pd.GetArray('id').GetNumberOfTuples(), g.GetCellType(0),\n"
         "      pd.GetArray('shared').GetNumberOfTuples(), "
         "pd.GetArray('durability').GetRange()[0])\n"
         "import numpy as n; from vtk.util.numpy_support import vtk_to_numpy as a\n"
         "d = a(pd.GetArray('velocity')) - 24 * (a(g.GetPoints().GetData()) - "
         "a(pd.GetArray('previous_position')))\n"
         "print(abs(d).max(), abs(a(pd.GetArray('velocity'))).max())\n";
  const Result r = test_support::run_command("/usr/bin/python3 " + script.string() + " " +
                                             (out / "frames" / "frame_00002.vtu").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::istringstream in(r.output);
  long points, cells, max_material, ids, type, shared;
  double min_durability, velocity_error, fastest;
  in >> points >> cells >> max_material >> ids >> type >> shared >> min_durability >>
      velocity_error >> fastest;
  EXPECT_LT(velocity_error, 1e-9);  // velocity: the displacement times the frame rate, 24
  EXPECT_GT(fastest, 0.0);
  EXPECT_EQ(shared, points);
  EXPECT_EQ(min_durability, 1.0);  // the default, this scene not weathering
  EXPECT_EQ(points, rows[2]["vertices"].get<long>());
  EXPECT_EQ(cells, rows[2]["cells"].get<long>());
  EXPECT_EQ(max_material, 2);
  EXPECT_EQ(ids, points);
  EXPECT_EQ(type, 10);  // VTK_TETRA
}

namespace {

// Width and height of a PNG file from its IHDR chunk; {0, 0} when it is not a PNG.
std::pair<uint32_t, uint32_t> png_size(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(24, '\0');
  in.read(head.data(), head.size());
  if (!in || head.substr(1, 3) != "PNG" || head.substr(12, 4) != "IHDR") return {0, 0};
  auto be = [&](int at) {  // big-endian
    return (uint32_t(uint8_t(head[at])) << 24) | (uint32_t(uint8_t(head[at + 1])) << 16) |
           (uint32_t(uint8_t(head[at + 2])) << 8) | uint32_t(uint8_t(head[at + 3]));
  };
  return {be(16), be(20)};
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(Cli, PngFramesArePictures) {
  const fs::path d = temp_dir("png");
  std::ofstream(d / "scene.json") << kGoodScene;
  const Result r = run("run " + (d / "scene.json").string() + " --frames 1 --format png,obj " +
                       "--quiet --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"frame_00000.png", "frame_00001.png"})
    EXPECT_EQ(png_size(d / "out" / "png" / f), std::make_pair(960u, 720u)) << f;
  EXPECT_FALSE(fs::exists(d / "out" / "frames" / "frame_00000.ply"));  // only what was asked
  // The OBJ: as many faces as the metrics count, in one group per material, a normal a
  // vertex, indices (vertex//normal, the same) in range.
  std::ifstream obj(d / "out" / "frames" / "frame_00001.obj");
  ASSERT_TRUE(obj);
  long vertices = 0, normals = 0, faces = 0, groups = 0, max_index = 0, corners = 0;
  for (std::string line; std::getline(obj, line);) {
    if (line.rfind("v ", 0) == 0) ++vertices;
    if (line.rfind("vn ", 0) == 0) ++normals;
    if (line.rfind("g ", 0) == 0) ++groups;
    if (line.rfind("f ", 0) == 0) {
      ++faces;
      std::replace(line.begin(), line.end(), '/', ' ');
      std::istringstream in(line.substr(2));
      for (long i; in >> i; ++corners) max_index = std::max(max_index, i);
    }
  }
  EXPECT_EQ(normals, vertices);
  EXPECT_EQ(corners, 6 * faces);
  std::ifstream metrics(d / "out" / "metrics.jsonl");
  std::string line;
  std::getline(metrics, line);
  std::getline(metrics, line);
  const auto m = nlohmann::json::parse(line);
  EXPECT_EQ(faces,
            m["materials"]["1"]["faces"].get<long>() + m["materials"]["2"]["faces"].get<long>());
  EXPECT_EQ(groups, 2);
  EXPECT_LE(max_index, vertices);
}

// The pictures' size and the camera's direction: --png-size, and the scene's "view" (the
// eye's azimuth and elevation about the up axis, here y as CGAL's elephant has it), which
// run.json's camera (and so the Blender scene's) follows.
TEST(Cli, ThePicturesSizeAndViewCanBeSet) {
  const fs::path d = temp_dir("png_view");
  std::ofstream(d / "scene.json") << with(
      "\"seed\": 3", "\"seed\": 3, \"view\": {\"azimuth\": 0, \"elevation\": 0, \"up\": \"y\"}");
  const Result r =
      run("run " + (d / "scene.json").string() +
          " --frames 1 --format png --png-size 320x240 --quiet --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(png_size(d / "out" / "png" / "frame_00001.png"), std::make_pair(320u, 240u));
  const auto camera =
      nlohmann::json::parse(std::ifstream(d / "out" / "run.json"))["view"]["camera"];
  EXPECT_EQ(camera["width"], 320);
  const std::vector<double> forward = camera["forward"], up = camera["up"];
  EXPECT_NEAR(forward[0], -1, 1e-12);  // from +x, looking back along it
  EXPECT_NEAR(up[1], 1, 1e-12);        // y up
  const Result bad = run("run " + (d / "scene.json").string() + " --png-size 320 --quiet --out " +
                         (d / "bad").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("--png-size: must be WIDTHxHEIGHT"), std::string::npos) << bad.output;
}

// The built-in sphere, centered in its domain: its picture has the sphere in the middle (lit,
// in its color) and the gray background at the four corners.
TEST(Cli, APictureOfTheSphereHasItInTheMiddle) {
  const fs::path out = temp_dir("png_sphere") / "out";
  const Result r = run("run sphere --frames 0 --format png --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  int w = 0, h = 0;
  const auto rgb = ddmesh::read_png((out / "png" / "frame_00000.png").string(), w, h);
  ASSERT_EQ(std::make_pair(w, h), std::make_pair(960, 720));
  auto pixel = [&](int x, int y) {
    const uint8_t* p = &rgb[(size_t(y) * w + x) * 3];
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  const std::array<int, 3> background{235, 235, 235};
  for (auto [x, y] : {std::pair{0, 0}, {w - 1, 0}, {0, h - 1}, {w - 1, h - 1}})
    EXPECT_EQ(pixel(x, y), background) << x << ", " << y;
  EXPECT_NE(pixel(w / 2, h / 2), background);
}

TEST(Cli, CutawayPicturesShowTheTetrahedra) {
  const fs::path d = temp_dir("cutaway");
  std::ofstream(d / "scene.json") << kGoodScene;
  const std::string scene = (d / "scene.json").string();
  const Result no_png =
      run("run " + scene + " --frames 1 --cutaway --quiet --out " + (d / "nothing").string());
  EXPECT_EQ(no_png.code, 2);
  EXPECT_NE(no_png.output.find("--cutaway draws PNG pictures"), std::string::npos) << no_png.output;
  EXPECT_FALSE(fs::exists(d / "nothing"));
  for (const char* view : {"", " --cutaway"}) {
    const fs::path out = d / (view[0] ? "cut" : "whole");
    const Result r =
        run("run " + scene + " --frames 1 --format png --quiet" + view + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(png_size(out / "png" / "frame_00001.png"), std::make_pair(960u, 720u));
  }
  // The cut-away picture differs from the whole one and has the outlines' dark pixels.
  int w, h;
  const auto whole = ddmesh::read_png((d / "whole" / "png" / "frame_00001.png").string(), w, h);
  const auto cut = ddmesh::read_png((d / "cut" / "png" / "frame_00001.png").string(), w, h);
  size_t differ = 0, dark = 0, dark_whole = 0;
  for (size_t p = 0; p < cut.size(); p += 3) {
    differ += cut[p] != whole[p] || cut[p + 1] != whole[p + 1] || cut[p + 2] != whole[p + 2];
    dark += cut[p] + cut[p + 1] + cut[p + 2] < 90;
    dark_whole += whole[p] + whole[p + 1] + whole[p + 2] < 90;
  }
  EXPECT_GT(differ, cut.size() / 3 / 50);
  EXPECT_GT(dark, dark_whole + 500);
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(d / "cut" / "run.json"))["settings"]["cutaway"],
            true);
}

TEST(Cli, MovieMakesAContactSheetOfTheRunsPictures) {
  const fs::path d = temp_dir("movie");
  std::ofstream(d / "scene.json") << kGoodScene;
  ASSERT_EQ(run("run " + (d / "scene.json").string() + " --frames 2 --format png --quiet --out " +
                (d / "out").string())
                .code,
            0);
  const Result r = run("movie " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  // Three 960 x 720 frames shrunk by 3, four to a row: one row 1280 x 240.
  EXPECT_EQ(png_size(d / "out" / "contact_sheet.png"), std::make_pair(1280u, 240u));
  // The MP4, where ffmpeg is installed (scripts/setup.sh --data installs it): an ISO media
  // file, its first box "ftyp".
  if (std::system("command -v ffmpeg > /dev/null 2>&1") == 0) {
    EXPECT_NE(r.output.find("movie.mp4"), std::string::npos) << r.output;
    std::ifstream mp4(d / "out" / "movie.mp4", std::ios::binary);
    std::string head(8, '\0');
    mp4.read(head.data(), 8);
    EXPECT_EQ(head.substr(4, 4), "ftyp");
    EXPECT_GT(fs::file_size(d / "out" / "movie.mp4"), 1000u);
  } else {
    std::printf("ffmpeg is not installed: the MP4 is not checked (scripts/setup.sh --data)\n");
    EXPECT_NE(r.output.find("ffmpeg is not installed"), std::string::npos) << r.output;
  }
  EXPECT_EQ(run("movie " + d.string()).code, 2);  // no pictures there
  // Chosen frames: five of them make a second row.
  ASSERT_EQ(run("movie " + (d / "out").string() + " --frames 0,1,2,2,0").code, 0);
  EXPECT_EQ(png_size(d / "out" / "contact_sheet.png"), std::make_pair(1280u, 480u));
  const Result missing = run("movie " + (d / "out").string() + " --frames 0,7");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("frame_00007.png: no picture of that frame"), std::string::npos)
      << missing.output;
}

TEST(Cli, ReportScriptPlotsBenchmarksAndRuns) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-matplotlib is not installed (scripts/setup.sh --data installs it)";
  const fs::path d = temp_dir("report");
  std::ofstream(d / "scene.json") << kGoodScene;
  ASSERT_EQ(run("run " + (d / "scene.json").string() + " --frames 2 --quiet --out " +
                (d / "run").string())
                .code,
            0);
  ASSERT_EQ(run("run " + (d / "scene.json").string() + " --frames 2 --quiet --locator cgal --out " +
                (d / "run_cgal").string())
                .code,
            0);
  for (const char* cells : {"3000", "6000"})
    ASSERT_EQ(run(std::string("bench relabel --scene sphere --repeat 1 --warmup 1 --threads 1 ") +
                  "--locators cgal,walk --cells " + cells + " --json " +
                  (d / (std::string(cells) + ".json")).string())
                  .code,
              0);
  for (const char* cells : {"3000", "6000"})
    ASSERT_EQ(run(std::string("bench frame --scene sphere --frames 1 --threads 1 ") +
                  "--locators cgal,walk --cells " + cells + " --json " +
                  (d / (std::string("frame_") + cells + ".json")).string())
                  .code,
              0);
  const std::string script = std::string(DDMESH_SOURCE_DIR) + "/scripts/report.py";
  const Result r = test_support::run_command(
      "/usr/bin/python3 " + script + " --out " + (d / "report").string() + " --bench " +
      (d / "3000.json").string() + " " + (d / "6000.json").string() + " --frame " +
      (d / "frame_3000.json").string() + " " + (d / "frame_6000.json").string() + " --run " +
      (d / "run").string() + " " + (d / "run_cgal").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream md(d / "report" / "report.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| sphere |"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("every surface closed: yes"), std::string::npos) << text.str();
  // The two runs of one scene, region (the default) and cgal: a whole-run row against cgal.
  EXPECT_NE(text.str().find("| small | 2 | region | 1 |"), std::string::npos) << text.str();
  // Both frame benchmarks: a row each per locator, and the plot over their sizes.
  EXPECT_NE(text.str().find("relabel step s | rest of frame s"), std::string::npos) << text.str();
  for (const char* png : {"relabel_by_locator.png", "relabel_scaling_sphere.png", "run_run.png",
                          "whole_run_small.png", "frame_scaling_sphere.png"})
    EXPECT_TRUE(fs::exists(d / "report" / png)) << png;
  EXPECT_EQ(test_support::run_command("/usr/bin/python3 " + script + " --out " + d.string()).code,
            2);
  const Result wrong =
      test_support::run_command("/usr/bin/python3 " + script + " --out " + d.string() +
                                " --frame " + (d / "3000.json").string());
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.output.find("not the JSON of `ddmesh bench frame`"), std::string::npos)
      << wrong.output;
}

TEST(Cli, OutputsDoNotDependOnThreadsOrLocator) {
  const fs::path d = temp_dir("determinism");
  std::ofstream(d / "scene.json") << kGoodScene;
  const std::vector<std::string> variants = {
      "--threads 1 --locator walk",   "--threads 2 --locator walk",  "--threads 4 --locator walk",
      "--threads 3 --locator grid",   "--threads 4 --locator grid+", "--threads 2 --locator cgal",
      "--threads 1 --locator region", "--threads 3 --locator region"};
  for (size_t i = 0; i < variants.size(); ++i) {
    const Result r =
        run("run " + (d / "scene.json").string() + " --frames 2 --format ply,vtu --quiet " +
            variants[i] + " --out " + (d / std::to_string(i)).string());
    ASSERT_EQ(r.code, 0) << variants[i] << "\n" << r.output;
  }
  for (const char* f :
       {"frames/frame_00002.ply", "frames/frame_00002.vtu", "frames/frame_00001.ply"}) {
    const std::string first = file_bytes(d / "0" / f);
    ASSERT_FALSE(first.empty()) << f;
    for (size_t i = 1; i < variants.size(); ++i)
      EXPECT_TRUE(file_bytes(d / std::to_string(i) / f) == first) << f << " with " << variants[i];
  }
}

TEST(Cli, ABuiltInSceneNameWinsOverAFolderOfThatName) {
  const fs::path d = temp_dir("shadow");
  fs::create_directories(d / "sphere");
  const Result r = test_support::run_command("cd " + d.string() + " && " + DDMESH_EXE +
                                             " run sphere --frames 1 --quiet --out o");
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST(Cli, TheExampleUserMotionRuns) {
  const fs::path out = temp_dir("user_motion") / "run";
  const Result r =
      test_support::run_command(std::string(DDMESH_USER_MOTION_EXE) + " " + out.string() + " 6");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = metrics_of(out);
  ASSERT_EQ(rows.size(), 7u);
  const auto& first = rows.front()["materials"]["1"];
  const auto& last = rows.back()["materials"]["1"];
  EXPECT_TRUE(last["closed"].get<bool>());
  // A twist keeps the volume; the bar's surface does move.
  EXPECT_NEAR(last["volume"].get<double>(), first["volume"].get<double>(),
              0.02 * first["volume"].get<double>());
  EXPECT_NE(last["area"].get<double>(), first["area"].get<double>());
}

// The example's twist draws its rate from its own random generator: a run resumed from a
// checkpoint gives the same frames only if the checkpoint kept the generator's state.
TEST(Cli, AUserMotionsOwnStateIsResumed) {
  const fs::path d = temp_dir("user_motion_resume");
  const std::string exe = DDMESH_USER_MOTION_EXE;
  ASSERT_EQ(test_support::run_command(exe + " " + (d / "whole").string() + " 6").code, 0);
  ASSERT_EQ(test_support::run_command(exe + " " + (d / "parts").string() + " 3").code, 0);
  const double first_seconds = nlohmann::json::parse(std::ifstream(d / "parts" / "run.json"))
                                   .at("totals")
                                   .at("seconds")
                                   .get<double>();
  const auto resume_started = std::chrono::steady_clock::now();
  const Result r = test_support::run_command(exe + " " + (d / "parts").string() + " 6 --resume");
  const double resume_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - resume_started).count();
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"frame_00004.ply", "frame_00006.ply"}) {
    const std::string whole = file_bytes(d / "whole" / "frames" / f);
    EXPECT_FALSE(whole.empty()) << f;
    EXPECT_EQ(whole, file_bytes(d / "parts" / "frames" / f)) << f;
  }
  // And the run's wall time counts both parts: at least the timed steps of all its frames
  // (frames 0 to 3 timed by the first part), at most the first part's time and the second's.
  const auto run_json = nlohmann::json::parse(std::ifstream(d / "parts" / "run.json"));
  EXPECT_EQ(run_json["resumed_from_frame"], 3);
  const auto rows = metrics_of(d / "parts");
  ASSERT_EQ(rows.size(), 7u);
  double timed = 0;
  for (const auto& row : rows) timed += row.at("timings_s").at("total").get<double>();
  const double seconds = run_json.at("totals").at("seconds").get<double>();
  EXPECT_GE(seconds, timed);
  EXPECT_LE(seconds, first_seconds + resume_seconds);
}

// A full disk: the run stops with exit code 2 and one line naming the file, and leaves no
// temporary or truncated file. A small tmpfs where this user may mount one (root, as in CI);
// else a file size limit (RLIMIT_FSIZE), which fails writes the same way.
TEST(Cli, AFullDiskStopsTheRunCleanly) {
  const fs::path d = temp_dir("full_disk");
  std::ofstream(d / "scene.json") << kGoodScene;
  const fs::path disk = d / "disk";
  fs::create_directories(disk);
  const bool mounted =
      std::system(
          ("mount -t tmpfs -o size=160k ddmesh_full " + disk.string() + " 2>/dev/null").c_str()) ==
      0;
  const std::string limit = mounted ? "" : "trap '' XFSZ; ulimit -f 20; ";
  const Result r = test_support::run_command(
      "bash -c \"" + limit + DDMESH_EXE + " run " + (d / "scene.json").string() +
      " --frames 40 --format ply,vtu --quiet --out " + (disk / "out").string() + "\"");
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(disk / "out"))
    if (e.is_regular_file()) left.push_back(e.path().string());
  std::string metrics;
  if (fs::exists(disk / "out" / "metrics.jsonl"))
    metrics = file_bytes(disk / "out" / "metrics.jsonl");
  const std::string ply = file_bytes(disk / "out" / "frames" / "frame_00000.ply");
  if (mounted) std::system(("umount " + disk.string()).c_str());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(mounted ? "No space left on device" : "File too large"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("write failed"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  for (const auto& f : left) EXPECT_EQ(f.find(".tmp."), std::string::npos) << f;
  // Every line of the metrics is whole; the first frame's PLY is whole (the header's counts).
  EXPECT_TRUE(metrics.empty() || metrics.back() == '\n');
  std::istringstream lines(metrics);
  for (std::string line; std::getline(lines, line);)
    EXPECT_FALSE(nlohmann::json::parse(line, nullptr, false).is_discarded()) << line;
  EXPECT_FALSE(ply.empty());
}

TEST(Cli, CollisionMarksSharedPointsMagentaInThePly) {
  const fs::path dir = temp_dir("collision");
  write(dir / "scene.json", R"({
    "name": "collide", "spacing": 0.1, "frames": 12, "domain_margin": 0.4,
    "objects": [{"shape": "sphere", "radius": 0.5, "material": 1, "color": [1, 0.5, 0],
                 "transform": {"translate": [-0.6, 0, 0]}},
                {"shape": "sphere", "radius": 0.5, "material": 2, "color": [0, 0.5, 1],
                 "transform": {"translate": [0.6, 0, 0]}}],
    "motion": {"type": "collision", "resolve": "second",
               "velocities": [[0.03, 0, 0], [-0.03, 0, 0]]}})");
  const Result r = run("run " + (dir / "scene.json").string() + " --out " + (dir / "out").string() +
                       " --format ply,vtu --every 12");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = metrics_of(dir / "out");
  ASSERT_GT(rows.back()["shared"].get<long>(), 0);
  // Binary PLY: after the header, vertices as 3 floats, 3 color bytes and an int material.
  std::ifstream in(dir / "out" / "frames" / "frame_00012.ply", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const size_t body = text.find("end_header\n") + 11;
  std::string format;
  const long vertices = ply_header(dir / "out" / "frames" / "frame_00012.ply", &format)["vertex"];
  long magenta = 0;
  for (long v = 0; v < vertices; ++v) {
    const char* rgb = text.data() + body + v * 19 + 12;
    magenta += uint8_t(rgb[0]) == 255 && uint8_t(rgb[1]) == 0 && uint8_t(rgb[2]) == 255;
  }
  EXPECT_GT(magenta, 0);
}

TEST(Cli, WeatheringVersusOpenVdbReachesTheTargetBothWays) {
#ifndef DDMESH_VS_OPENVDB_EXE
  GTEST_SKIP() << "built without OpenVDB (scripts/setup.sh --bench installs libopenvdb-dev)";
#else
  const fs::path d = temp_dir("vs_openvdb");
  const Result r = test_support::run_command(std::string(DDMESH_VS_OPENVDB_EXE) +
                                             " --h 0.08 --threads 2 --target 0.93 --json " +
                                             (d / "vdb.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(std::ifstream(d / "vdb.json"));
  // openvdb once; ddmesh's two modes at the scene format's defaults and at the tuned setting.
  std::map<std::pair<std::string, std::string>, nlohmann::json> rows;
  for (const auto& x : j["results"]) rows[{x["method"], x.value("setting", "")}] = x;
  ASSERT_EQ(rows.size(), 5u) << r.output;
  ASSERT_EQ(j["results"].size(), 5u) << r.output;
  for (const auto& [key, x] : rows) {
    EXPECT_TRUE(x["reached"].get<bool>()) << key.first << " " << key.second;
    EXPECT_GE(x["steps"].get<int>(), 1) << key.first;
    EXPECT_TRUE(x["all_closed"].get<bool>()) << key.first;
  }
  const auto row = [&](const char* method, const char* setting) { return rows[{method, setting}]; };
  const auto defaults = row("ddmesh-normalize", "scene defaults");
  EXPECT_EQ(defaults["rate"].get<double>(), 0.2);
  EXPECT_EQ(defaults["lattice_spacing"].get<double>(), 3.0);
  EXPECT_EQ(row("ddmesh-erode", "tuned")["rate"].get<double>(), 0.5);
  // Mean-curvature flow shrinks the cube; normalize keeps its volume, erode loses some.
  EXPECT_LT(row("openvdb", "")["final_volume"].get<double>(), 0.95);
  for (const char* setting : {"scene defaults", "tuned"}) {
    EXPECT_NEAR(row("ddmesh-normalize", setting)["final_volume"].get<double>(), 1.0, 0.03);
    EXPECT_LT(row("ddmesh-erode", setting)["final_volume"].get<double>(), 0.98);
  }
#endif
}

namespace {

// A weathering scene whose frames take a while (tens of milliseconds), for the resume tests.
const char* kLongScene = R"({
  "name": "long", "spacing": 0.05, "domain_margin": 0.3, "frames": 30, "seed": 5,
  "objects": [{"shape": "box", "size": [1, 1, 1], "material": 1},
              {"shape": "sphere", "radius": 0.3, "material": 2,
               "transform": {"translate": [1.0, 0, 0]}}],
  "motion": {"type": "weathering", "mode": "normalize", "rate": 0.3,
             "durability": {"type": "noise", "scale": 0.4}}
})";

// Starts `command` (a run writing into `dir`), sends it SIG`signal` once `lines` frames are in
// its metrics, and prints "status N" with its exit status.
Result signal_run(const std::string& command, const fs::path& dir, int lines,
                  const std::string& signal) {
  return test_support::run_command(
      "sh -c '" + command + " & pid=$!; while [ \"$(wc -l < " + (dir / "metrics.jsonl").string() +
      " 2>/dev/null || echo 0)\" -lt " + std::to_string(lines) + " ]; do sleep 0.01; done; kill -" +
      signal + " $pid; wait $pid; echo status $?'");
}

// Every PLY and VTU frame of `a` is in `b`, byte for byte, and the other way round.
void expect_same_frames(const fs::path& a, const fs::path& b) {
  size_t compared = 0;
  for (const auto& e : fs::directory_iterator(a / "frames")) {
    const fs::path other = b / "frames" / e.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_TRUE(file_bytes(e.path()) == file_bytes(other)) << e.path().filename();
    ++compared;
  }
  EXPECT_EQ(compared, size_t(std::distance(fs::directory_iterator(b / "frames"), {})));
  EXPECT_EQ(compared, 2u * 31u);  // frames 0..30, PLY and VTU
}

}  // namespace

// `ddmesh --version` prints the version that run.json records, with the commit in a git
// checkout, and exits 0.
TEST(Cli, VersionIsPrintedAndRecordedInRunJson) {
  const Result v = run("--version");
  ASSERT_EQ(v.code, 0) << v.output;
  const fs::path d = temp_dir("version");
  write(d / "scene.json", kGoodScene);
  ASSERT_EQ(
      run("run " + (d / "scene.json").string() + " --quiet --out " + (d / "out").string()).code, 0);
  const std::string recorded =
      nlohmann::json::parse(std::ifstream(d / "out" / "run.json")).at("ddmesh_version");
  EXPECT_EQ(v.output, "ddmesh " + recorded + "\n");
  if (fs::exists(fs::path(DDMESH_SOURCE_DIR) / ".git"))
    EXPECT_NE(recorded.find(" (commit "), std::string::npos) << recorded;
}

TEST(Cli, AFolderHoldingARunIsRefusedUnlessForced) {
  const fs::path d = temp_dir("force");
  write(d / "scene.json", kGoodScene);
  const std::string args =
      "run " + (d / "scene.json").string() + " --quiet --out " + (d / "out").string();
  ASSERT_EQ(run(args).code, 0);
  const Result again = run(args);
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.output.find("holds a previous ddmesh run; --force overwrites it"),
            std::string::npos)
      << again.output;
  EXPECT_EQ(run(args + " --force").code, 0);
  EXPECT_EQ(run(args + " --force --resume").code, 2);
}

TEST(Cli, AKilledRunResumesToTheSameFrames) {
  const fs::path d = temp_dir("resume");
  write(d / "scene.json", kLongScene);
  const std::string base = std::string(DDMESH_EXE) + " run " + (d / "scene.json").string() +
                           " --quiet --format ply,vtu --checkpoint-every 3 --out ";
  ASSERT_EQ(test_support::run_command(base + (d / "whole").string()).code, 0);
  // SIGKILL once frame 7 is in the metrics: no chance to clean up.
  const fs::path killed = d / "killed";
  const Result k = signal_run(base + killed.string(), killed, 8, "KILL");
  ASSERT_NE(k.output.find("status 137"), std::string::npos) << k.output;
  ASSERT_EQ(nlohmann::json::parse(std::ifstream(killed / "run.json"))["status"], "running");
  const Result resumed = test_support::run_command(base + killed.string() + " --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  expect_same_frames(d / "whole", killed);
  EXPECT_EQ(metrics_of(killed).size(), 31u);
  // SIGTERM: the current frame is finished, a checkpoint written, exit 143.
  const fs::path stopped = d / "stopped";
  const Result t = signal_run(base + stopped.string(), stopped, 5, "TERM");
  ASSERT_NE(t.output.find("status 143"), std::string::npos) << t.output;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(stopped / "run.json"))["status"], "interrupted");
  const Result other = test_support::run_command(base + stopped.string() + " --resume --every 2");
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.output.find("made with --every 1, not 2"), std::string::npos) << other.output;
  ASSERT_EQ(test_support::run_command(base + stopped.string() + " --resume").code, 0);
  expect_same_frames(d / "whole", stopped);
}

// A resume takes the run's settings from its run.json. A run of 4 frames (PLY and OBJ every
// 2nd frame, the cgal locator) extended by `--resume --frames 6` alone equals a run of 6
// frames made in one go: a run that reached its last frame checkpoints it. An option given
// again that differs is refused, naming both values, and writes nothing.
TEST(Cli, AResumedRunKeepsItsSettings) {
  const fs::path d = temp_dir("resume_settings");
  write(d / "scene.json", kGoodScene);
  const std::string scene = "run " + (d / "scene.json").string() + " --quiet ";
  const std::string options = " --format ply,obj --every 2 --locator cgal --checkpoint-every 3";
  ASSERT_EQ(run(scene + options + " --frames 6 --out " + (d / "whole").string()).code, 0);
  const std::string part = " --out " + (d / "part").string();
  ASSERT_EQ(run(scene + options + " --frames 4" + part).code, 0);
  Result r = run(scene + "--resume" + part);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("complete at frame 4; --frames N, more than 4, extends it"),
            std::string::npos)
      << r.output;
  r = run(scene + "--resume --frames 6 --locator region" + part);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("made with --locator cgal, not region"), std::string::npos) << r.output;
  r = run(scene + "--resume --frames 6 --format ply" + part);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("made with --format ply,obj, not ply"), std::string::npos) << r.output;
  EXPECT_EQ(std::distance(fs::directory_iterator(d / "part" / "frames"), {}), 6);  // 0, 2, 4
  r = run(scene + "--resume --frames 6 --threads 2 --locator cgal" + part);
  ASSERT_EQ(r.code, 0) << r.output;
  size_t same = 0;
  for (const auto& e : fs::directory_iterator(d / "whole" / "frames"))
    same += file_bytes(e.path()) == file_bytes(d / "part" / "frames" / e.path().filename());
  EXPECT_EQ(same, 8u);  // frames 0, 2, 4 and 6, PLY and OBJ
  EXPECT_EQ(std::distance(fs::directory_iterator(d / "part" / "frames"), {}), 8);
  const auto j = nlohmann::json::parse(std::ifstream(d / "part" / "run.json"));
  EXPECT_EQ(j["resumed_from_frame"], 4);
  EXPECT_EQ(j["settings"]["frames"], 6);
  EXPECT_EQ(j["settings"]["threads"], 2);
  EXPECT_EQ(j["settings"]["locator"], "cgal");
  EXPECT_EQ(metrics_of(d / "part").size(), 7u);
}

// A resume removes the temporaries a killed run's writes left (NAME.tmp.PID), and nothing else.
TEST(Cli, AResumeRemovesTheTemporariesOfAKilledRunsWrites) {
  EXPECT_TRUE(ddmesh::is_atomic_temporary("frame_00003.ply.tmp.4242"));
  EXPECT_FALSE(ddmesh::is_atomic_temporary("frame_00003.ply"));
  EXPECT_FALSE(ddmesh::is_atomic_temporary("notes.tmp.txt"));
  EXPECT_FALSE(ddmesh::is_atomic_temporary("frame.tmp."));
  const fs::path d = temp_dir("stale_temporaries");
  write(d / "scene.json", kGoodScene);
  const std::string args = "run " + (d / "scene.json").string() +
                           " --quiet --checkpoint-every 1 --out " + (d / "out").string();
  ASSERT_EQ(run(args).code, 0);
  write(d / "out" / "frames" / "frame_00002.ply.tmp.4242", "half a frame");
  write(d / "out" / "run.json.tmp.17", "{");
  write(d / "out" / "frames" / "mine.txt", "a user's file");
  const Result r = run(args + " --resume --frames 3");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(d / "out" / "frames" / "frame_00002.ply.tmp.4242"));
  EXPECT_FALSE(fs::exists(d / "out" / "run.json.tmp.17"));
  EXPECT_TRUE(fs::exists(d / "out" / "frames" / "mine.txt"));
}

TEST(Cli, ACorruptOrForeignCheckpointIsRefused) {
  const fs::path d = temp_dir("bad_checkpoint");
  write(d / "scene.json", kGoodScene);
  const std::string args =
      "run " + (d / "scene.json").string() + " --quiet --out " + (d / "out").string();
  ASSERT_EQ(run(args + " --checkpoint-every 1").code, 0);
  const fs::path ck = d / "out" / "checkpoint.ddmc";
  const std::string good = file_bytes(ck);
  std::string bad = good;
  bad[bad.size() / 2] ^= 0x5a;
  write(ck, bad);
  Result r = run(args + " --resume");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("checksum mismatch"), std::string::npos) << r.output;
  write(ck, "not a checkpoint at all");
  r = run(args + " --resume");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("not a ddmesh checkpoint"), std::string::npos) << r.output;
  write(ck, good);
  write(d / "other.json", with("\"seed\": 3", "\"seed\": 4"));
  r = run("run " + (d / "other.json").string() + " --quiet --resume --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("was written by a run of another scene"), std::string::npos) << r.output;
  fs::remove(ck);
  r = run(args + " --resume");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("no checkpoint to resume from"), std::string::npos) << r.output;
  EXPECT_EQ(run(args + " --resume --out " + (d / "nothing").string()).code, 2);
}

TEST(Cli, EveryBadInputInTheCorpusIsRefusedCleanly) {
  const fs::path corpus = fs::path(DDMESH_SOURCE_DIR) / "tests" / "bad_inputs";
  std::ifstream list(corpus / "expected.tsv");
  ASSERT_TRUE(list) << corpus / "expected.tsv";
  std::set<std::string> listed;
  for (std::string line; std::getline(list, line);) {
    if (line.empty() || line[0] == '#') continue;
    const size_t tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    const std::string file = line.substr(0, tab), fragment = line.substr(tab + 1);
    listed.insert(file);
    const fs::path out = temp_dir("bad_input") / "out";
    const Result r = run("run " + (corpus / file).string() + " --quiet --out " + out.string());
    EXPECT_EQ(r.code, 2) << file << ": " << r.output;
    EXPECT_NE(r.output.find(fragment), std::string::npos) << file << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << file << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << file;
  }
  for (const auto& e : fs::directory_iterator(corpus))  // every scene there is listed
    if (e.path().extension() == ".json")
      EXPECT_TRUE(listed.count(e.path().filename().string())) << e.path();
}

// The soak of issue 7: 1000 frames of the built-in weathering cube. Every surface stays
// closed (one sphere-like piece), the sampling density stays within the resampling bound
// (25% of frame 0's), the point count does not grow, and neither does the memory: the last
// 250 frames' resident memory stays within that of frames 100-749. (The freed heap is kept
// for reuse, so the resident memory is the high-water mark of the frames before: it rises
// the first time a frame rebuilds, when its cavity grew too large, around frame 270 here;
// a leak would go on rising.)
TEST(Soak, AThousandFramesOfWeatheringStayBounded) {
  const fs::path out = temp_dir("soak") / "run";
  const Result r =
      run("run cube_weathering --frames 1000 --every 1000 --checkpoint-every 0 "
          "--threads 2 --quiet --out " +
          out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = metrics_of(out);
  ASSERT_EQ(rows.size(), 1001u);
  const auto& first = rows[0]["materials"]["1"];
  const double density0 = first["vertices"].get<double>() / first["area"].get<double>();
  // Resampling splits frame 0's longest edges (up to 2 h) above split_above h: the surface's
  // density settles up to (2 / split_above)^2 above frame 0's, and then stays.
  const double split = ddmesh::ResampleSettings{}.split_above, settled = (2 / split) * (2 / split);
  size_t early_points = 0, late_points = 0, early_memory = 0, late_memory = 0;
  for (int f = 0; f <= 1000; ++f) {
    const auto& m = rows[f]["materials"]["1"];
    ASSERT_TRUE(m["closed"].get<bool>()) << "frame " << f;
    ASSERT_EQ(m["components"], 1) << "frame " << f;
    ASSERT_EQ(m["euler_characteristic"], 2) << "frame " << f;
    const double density = m["vertices"].get<double>() / m["area"].get<double>();
    ASSERT_GT(density / density0, 0.75) << "frame " << f;
    ASSERT_LT(density / density0, 1.1 * settled) << "frame " << f;
    ASSERT_NEAR(m["volume"].get<double>(), first["volume"].get<double>(),
                0.05 * first["volume"].get<double>())
        << "frame " << f;
    const size_t points = rows[f]["vertices"], memory = rows[f]["resident_bytes"];
    if (f >= 100 && f <= 200) early_points = std::max(early_points, points);
    if (f >= 900) late_points = std::max(late_points, points);
    if (f >= 100 && f < 750) early_memory = std::max(early_memory, memory);
    if (f >= 750) late_memory = std::max(late_memory, memory);
  }
  EXPECT_LE(late_points, early_points * 105 / 100);
  EXPECT_GT(early_memory, 0u);
#if !defined(__SANITIZE_ADDRESS__)  // AddressSanitizer's quarantine grows the memory by design
  EXPECT_LE(late_memory, early_memory * 21 / 20 + (1 << 20));
#endif
  std::printf("soak: %zu points at frames 100-200, %zu at 900-1000; %.1f MiB (100-749), %.1f MiB\n",
              early_points, late_points, early_memory / 1048576.0, late_memory / 1048576.0);
}
