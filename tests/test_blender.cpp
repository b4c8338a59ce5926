// `ddmesh blender`: a run as a Blender scene, rendered with Cycles; its refusals. The tests
// that need Blender skip without it (scripts/setup.sh --blender installs it; CI has it).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "ddmesh/io/png.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

using test_support::Result;
using test_support::run;
using test_support::run_command;
using test_support::temp_dir;

bool have_blender() { return run_command("command -v blender").code == 0; }

#define SKIP_WITHOUT_BLENDER()                                                             \
  if (!have_blender())                                                                     \
  GTEST_SKIP() << "Blender is not installed (scripts/setup.sh --blender: apt-get install " \
                  "blender)"

// Two materials, a sphere and a box, turning: a few hundred faces a frame.
const char* kScene = R"({
  "name": "small", "spacing": 0.12, "domain_margin": 0.3, "frames": 4, "seed": 3,
  "objects": [{"shape": "sphere", "radius": 0.5, "material": 1, "color": [0.9, 0.5, 0.2]},
              {"shape": "box", "size": [0.6, 0.6, 0.6], "material": 2,
               "color": [0.2, 0.5, 0.9], "transform": {"translate": [1.3, 0, 0]}}],
  "motion": {"type": "rigid", "rotate_deg_per_frame": [0, 0, 5], "jitter": 0.1}
})";

// A run of kScene into DIR/out with `args`; returns DIR/out.
fs::path small_run(const fs::path& dir, const std::string& args) {
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json") << kScene;
  const Result r = run("run " + (dir / "scene.json").string() + " --quiet --out " +
                       (dir / "out").string() + " " + args);
  EXPECT_EQ(r.code, 0) << r.output;
  return dir / "out";
}

// A PLY frame as ddmesh writes it: its counts and the materials on its vertices.
struct PlyFrame {
  long vertices = 0, faces = 0;
  std::set<int> materials;
  double id_sum = 0;  // of the vertices' point ids
};

PlyFrame read_ply_frame(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  const size_t body = text.find("end_header\n") + 11;
  PlyFrame f;
  std::istringstream header(text.substr(0, body));
  const std::map<std::string, long> sizes = {{"float", 4}, {"uchar", 1}, {"int", 4}, {"uint", 4}};
  long stride = 0, material = -1, id = -1;  // the vertex record's size, offsets in it
  bool in_vertex = false;
  for (std::string line; std::getline(header, line);) {
    std::istringstream words(line);
    std::string keyword, kind, name;
    words >> keyword >> kind >> name;
    if (keyword == "element") {
      in_vertex = kind == "vertex";
      (in_vertex ? f.vertices : f.faces) = std::stol(name);
    }
    if (keyword == "property" && in_vertex) {
      if (name == "material") material = stride;
      if (name == "id") id = stride;
      stride += sizes.at(kind);
    }
  }
  EXPECT_GE(material, 0) << path;
  EXPECT_GE(id, 0) << path;
  for (long v = 0; v < f.vertices && material >= 0 && id >= 0; ++v) {
    int32_t m;
    uint32_t i;
    std::memcpy(&m, text.data() + body + v * stride + material, 4);
    std::memcpy(&i, text.data() + body + v * stride + id, 4);
    f.materials.insert(m);
    f.id_sum += i;
  }
  return f;
}

// Every file and folder under `dir`.
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) out.insert(e.path().string());
  return out;
}

}  // namespace

TEST(Blender, TheSceneShowsExactlyEachWrittenFramesMeshOnItsFrames) {
  SKIP_WITHOUT_BLENDER();
  const fs::path d = temp_dir("blender_scene");
  const fs::path out = small_run(d, "--every 2");  // frames 0, 2 and 4
  const Result r = run("blender " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out / "scene.blend"));
  for (const auto& f : listing(out)) EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;
  const Result check = run_command(
      "blender -b --factory-startup " + (out / "scene.blend").string() +
      " -P " DDMESH_SOURCE_DIR "/tests/blender_check.py -- " + (d / "check.json").string());
  ASSERT_EQ(check.code, 0) << check.output;
  const auto j = nlohmann::json::parse(std::ifstream(d / "check.json"));
  EXPECT_EQ(j["frame_start"], 0);
  EXPECT_EQ(j["frame_end"], 4);
  const auto run_json = nlohmann::json::parse(std::ifstream(out / "run.json"));
  const auto& camera = run_json["view"]["camera"];
  EXPECT_EQ(j["camera"]["type"], "ORTHO");
  EXPECT_NEAR(j["camera"]["ortho_scale"].get<double>(), 2 * camera["half_width"].get<double>(),
              1e-4);
  EXPECT_EQ(j["render"]["x"], 960);
  EXPECT_EQ(j["render"]["y"], 720);
  // Frames 0 and 1 show frame 0's mesh, 2 and 3 frame 2's, 4 frame 4's: one mesh a frame.
  for (int frame = 0; frame <= 4; ++frame) {
    SCOPED_TRACE(frame);
    const int written = frame - frame % 2;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d", written);
    const auto& shown = j["frames"][std::to_string(frame)];
    ASSERT_EQ(shown.size(), 1u) << shown.dump();
    const auto& mesh = shown[0];
    EXPECT_EQ(mesh["name"], name);
    const PlyFrame ply = read_ply_frame(out / "frames" / (std::string(name) + ".ply"));
    EXPECT_GT(ply.faces, 100);
    EXPECT_EQ(mesh["vertices"].get<long>(), ply.vertices);
    EXPECT_EQ(mesh["faces"].get<long>(), ply.faces);
    EXPECT_EQ(mesh["materials"], nlohmann::json::array({"ddmesh material 1", "ddmesh material 2"}));
    EXPECT_EQ(mesh["face_materials"].get<std::set<int>>(), ply.materials);
    EXPECT_EQ(mesh["slot_of_face_material"],
              nlohmann::json::parse(R"({"1": [0], "2": [1]})"));  // slot k: material k + 1
    EXPECT_EQ(mesh["color_attributes"], nlohmann::json::array({"Col"}));
    EXPECT_EQ(mesh["id_sum"].get<double>(), ply.id_sum);
    EXPECT_EQ(mesh["point_attributes"],
              nlohmann::json::parse(R"({"id": "INT", "velocity": "FLOAT_VECTOR"})"));
  }
  EXPECT_NEAR(j["fps"].get<double>(), 24.0, 1e-9);  // the scene's frame_rate, 24 by default
}

TEST(Blender, ARenderShowsTheObjectsWhereThePngPictureDoes) {
  SKIP_WITHOUT_BLENDER();
  const fs::path d = temp_dir("blender_render");
  const fs::path out = small_run(d, "--frames 1 --format ply,png");
  const Result r = run("blender " + out.string() + " --render --frames 1 --samples 4 --percent 25");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out / "blender" / "frame_00000.png"));  // only the frame asked for
  int w, h, pw, ph;
  const auto cycles = ddmesh::read_png((out / "blender" / "frame_00001.png").string(), w, h);
  const auto png = ddmesh::read_png((out / "png" / "frame_00001.png").string(), pw, ph);
  ASSERT_EQ(w * 4, pw);
  ASSERT_EQ(h * 4, ph);
  // The render's background: a gray, that of its corner.
  const uint8_t* bg = cycles.data();
  EXPECT_NEAR(bg[0], bg[1], 2);
  EXPECT_NEAR(bg[1], bg[2], 2);
  auto differs = [&](const uint8_t* p) {
    return std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) > 30;
  };
  // Each render pixel covers 4 by 4 pixels of the PNG picture (gray 235 around the objects):
  // where all 16 show an object, the render should too; where none does, it should not.
  long object = 0, object_seen = 0, background = 0, background_seen = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int covered = 0;
      for (int dy = 0; dy < 4; ++dy)
        for (int dx = 0; dx < 4; ++dx) {
          const uint8_t* p = &png[(size_t(4 * y + dy) * pw + 4 * x + dx) * 3];
          covered += !(p[0] == 235 && p[1] == 235 && p[2] == 235);
        }
      const bool seen = differs(&cycles[(size_t(y) * w + x) * 3]);
      if (covered == 16) object++, object_seen += seen;
      if (covered == 0) background++, background_seen += seen;
    }
  ASSERT_GT(object, 1000);
  EXPECT_GT(object_seen, 0.97 * object) << object_seen << " of " << object;
  EXPECT_LT(background_seen, 0.01 * background) << background_seen << " of " << background;
}

// `ddmesh blender` refuses with exit code 2, one line saying what is wrong, nothing written.
TEST(Blender, BadFoldersAndNoBlenderAreRefusedWithNothingWritten) {
  const fs::path d = temp_dir("blender_refused");
  const fs::path ply_run = small_run(d / "ply", "--frames 1");
  const fs::path png_run = small_run(d / "png", "--frames 1 --format png");
  fs::create_directories(d / "other");
  std::ofstream(d / "other" / "notes.txt") << "not a run\n";
  // A run folder whose run.json has no "view" (the colors and camera ddmesh decides).
  const fs::path no_view = d / "no_view";
  fs::copy(ply_run, no_view, fs::copy_options::recursive);
  {
    auto run_json = nlohmann::json::parse(std::ifstream(no_view / "run.json"));
    run_json.erase("view");
    std::ofstream(no_view / "run.json") << run_json.dump();
  }
  struct Case {
    std::string args, fragment;
  } cases[] = {
      {"blender " + (d / "nowhere").string(), "no such folder"},
      {"blender " + (d / "other").string(), "not a ddmesh run (no run.json)"},
      {"blender " + png_run.string(), "no PLY frames"},
      {"blender " + ply_run.string() + " --frames 1",
       "--frames chooses the frames to render: add --render"},
  };
  const std::set<std::string> before = listing(d);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(c.fragment), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
  const Result absent = run_command("PATH=/nonexistent " DDMESH_EXE " blender " + ply_run.string());
  EXPECT_EQ(absent.code, 2) << absent.output;
  EXPECT_NE(absent.output.find("apt-get install blender"), std::string::npos) << absent.output;
  EXPECT_EQ(std::count(absent.output.begin(), absent.output.end(), '\n'), 1) << absent.output;
  if (have_blender()) {  // refused by the script: a frame the run did not write, no view
    for (const Case& c : {Case{"blender " + ply_run.string() + " --render --frames 7",
                               "frame 7 is not among the run's written frames"},
                          Case{"blender " + no_view.string(), "no \"view\" (colors, camera"}}) {
      SCOPED_TRACE(c.args);
      const Result r = run(c.args);
      EXPECT_EQ(r.code, 2) << r.output;
      EXPECT_NE(r.output.find(c.fragment), std::string::npos) << r.output;
      EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    }
  }
  EXPECT_EQ(listing(d), before);
}

#ifdef DDMESH_HAVE_OPENVDB
// A frame's level sets (--format vdb) open in Blender as a volume with one float grid a
// material, named after it (issue 28).
TEST(Blender, ItsVolumeImportLoadsTheLevelSets) {
  SKIP_WITHOUT_BLENDER();
  const fs::path d = temp_dir("blender_vdb");
  const fs::path out = small_run(d, "--frames 1 --format vdb");
  const fs::path vdb = out / "frames" / "frame_00001.vdb";
  ASSERT_TRUE(fs::exists(vdb));
  const Result r = run_command(
      "blender -b --factory-startup -noaudio --python-exit-code 1 --python-expr \""
      "import bpy\n"
      "bpy.ops.object.volume_import(filepath='" +
      vdb.string() +
      "', use_sequence_detection=False)\n"
      "v = bpy.context.selected_objects[0].data\n"
      "v.grids.load()\n"
      "print('GRIDS', sorted((g.name, g.data_type) for g in v.grids))\n\"");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("GRIDS [('material_1', 'FLOAT'), ('material_2', 'FLOAT')]"),
            std::string::npos)
      << r.output;
}
#endif
