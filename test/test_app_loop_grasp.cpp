/*
 * pcl_loop_grasp end to end (through runLoopGrasp, the app's main): the JSON report,
 * the PNG, the exit codes on bad input, and that failures leave no output behind.
 */
#include "app_common.h"
#include "loop_grasp_app.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <fstream>
#include <limits>
#include <sstream>

namespace fs = std::filesystem;
using pcl_loops::app::runLoopGrasp;

namespace {

const std::string kSample = std::string(PCL_LOOPS_SOURCE_DIR) + "/samples/ycb_mug_4000.pcd";

struct Result
{
  int code;
  std::string out, err;
};

Result
run(std::vector<std::string> args)
{
  args.insert(args.begin(), "pcl_loop_grasp");
  std::vector<char*> argv;
  for (auto& a : args)
    argv.push_back(a.data());
  std::ostringstream out, err;
  const int code = runLoopGrasp(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

std::string
readAll(const fs::path& p)
{
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class AppTest : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    dir_ = fs::temp_directory_path() /
           ("pcl_loops_app_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void
  TearDown() override
  {
    fs::remove_all(dir_);
  }
  std::string
  path(const std::string& name) const
  {
    return (dir_ / name).string();
  }
  void
  write(const std::string& name, const std::string& data) const
  {
    std::ofstream(path(name), std::ios::binary) << data;
  }
  /** Only the expected files exist in the directory (no temporaries left). */
  std::vector<std::string>
  files() const
  {
    std::vector<std::string> f;
    for (const auto& e : fs::directory_iterator(dir_))
      f.push_back(e.path().filename().string());
    std::sort(f.begin(), f.end());
    return f;
  }
  fs::path dir_;
};

/** Width and height from a PNG's IHDR chunk; false if not a PNG. */
bool
pngSize(const std::string& data, int& w, int& h)
{
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (data.size() < 33 || std::memcmp(data.data(), sig, 8) != 0 ||
      data.compare(12, 4, "IHDR") != 0)
    return false;
  auto be32 = [&](std::size_t o) {
    return (static_cast<unsigned char>(data[o]) << 24) | (static_cast<unsigned char>(data[o + 1]) << 16) |
           (static_cast<unsigned char>(data[o + 2]) << 8) | static_cast<unsigned char>(data[o + 3]);
  };
  w = static_cast<int>(be32(16));
  h = static_cast<int>(be32(20));
  return data.compare(data.size() - 8, 4, "IEND") == 0;
}

} // namespace

TEST_F(AppTest, SampleMugReportAndPicture)
{
  const Result r = run({kSample, "--json", path("r.json"), "--render", path("r.png"),
                        "--render-size", "900x400"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(readAll(path("r.json")));
  ASSERT_TRUE(j.contains("parameters"));
  EXPECT_GT(j["parameters"]["d"].get<double>(), 0.0);
  EXPECT_TRUE(j["parameters"]["exact"].get<bool>());
  EXPECT_EQ(j["input"]["points"].get<int>(), 4000);
  ASSERT_TRUE(j["loops"].is_array());
  // The mug's handle loop, and nothing else above the default minimum diameter.
  ASSERT_EQ(j["loops"].size(), 1u);
  const auto& loop = j["loops"][0];
  for (const char* key : {"length", "diameter", "center", "point_indices"})
    EXPECT_TRUE(loop.contains(key)) << key;
  EXPECT_GT(loop["length"].get<double>(), 0.09);
  EXPECT_LT(loop["length"].get<double>(), 0.14);
  EXPECT_EQ(loop["center"].size(), 3u);
  for (const auto& i : loop["point_indices"]) {
    EXPECT_GE(i.get<int>(), 0);
    EXPECT_LT(i.get<int>(), 4000);
  }
  EXPECT_GE(j["rank_h1"].get<int>(), 1);
  EXPECT_EQ(j["rank_h1"].get<int>(),
            static_cast<int>(j["loops"].size()) + j["loops_below_min_diameter"].get<int>());
  for (const char* key : {"load", "delaunay", "loops", "total"})
    EXPECT_GE(j["timings_ms"][key].get<double>(), 0.0) << key;
  EXPECT_GE(j["timings_ms"]["total"].get<double>(), j["timings_ms"]["delaunay"].get<double>());
  int w = 0, h = 0;
  ASSERT_TRUE(pngSize(readAll(path("r.png")), w, h));
  EXPECT_EQ(w, 900);
  EXPECT_EQ(h, 400);
  EXPECT_NE(r.out.find("loop 0"), std::string::npos);
  EXPECT_EQ(files(), (std::vector<std::string>{"r.json", "r.png"}));
}

TEST_F(AppTest, JsonToStdoutAndExplicitD)
{
  const Result r = run({kSample, "-d", "0.012", "--min-loop-diameter", "0", "--json", "-"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out); // stdout holds only the JSON
  EXPECT_DOUBLE_EQ(j["parameters"]["d"].get<double>(), 0.012);
  EXPECT_EQ(j["loops"].size(), static_cast<std::size_t>(j["rank_h1"].get<int>()));
}

TEST_F(AppTest, MeshInputWithSample)
{
  const std::string mesh = std::string(PCL_LOOPS_SHARED_DATA_DIR) + "/meshes/torus.obj";
  if (!fs::exists(mesh))
    GTEST_SKIP() << "shared data absent: " << mesh;
  Result r = run({mesh, "--json", path("t.json")});
  EXPECT_EQ(r.code, 1 + 1) << "a mesh without --sample is an input error";
  EXPECT_NE(r.err.find("--sample"), std::string::npos) << r.err;
  r = run({mesh, "--sample", "3000", "--min-loop-diameter", "0.1", "--json", path("t.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(readAll(path("t.json")));
  EXPECT_EQ(j["rank_h1"].get<int>(), 2);
  EXPECT_EQ(j["loops"].size(), 2u);
  EXPECT_TRUE(j["input"]["sampled_from_mesh"].get<bool>());
}

TEST_F(AppTest, BadCommandLines)
{
  struct Case
  {
    std::vector<std::string> args;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{}, "no input file"},
      {{kSample, kSample}, "exactly one input"},
      {{kSample, "--frobnicate"}, "unknown option"},
      {{kSample, "-d"}, "needs a value"},
      {{kSample, "-d", "abc"}, "expects a number"},
      {{kSample, "-d", "0"}, "-d must be"},
      {{kSample, "-d", "-0.01"}, "-d must be"},
      {{kSample, "-d", "nan"}, "-d must be"},
      {{kSample, "-d", "inf"}, "-d must be"},
      {{kSample, "--min-loop-diameter", "-1"}, "--min-loop-diameter"},
      {{kSample, "--min-loop-diameter", "inf"}, "--min-loop-diameter"},
      {{kSample, "--d-factor", "0"}, "--d-factor"},
      {{kSample, "--sample", "2.5"}, "--sample"},
      {{kSample, "--render", "x.jpg"}, ".png"},
      {{kSample, "--render-size", "10x10", "--render", "a.png"}, "--render-size"},
      {{kSample, "--crop-box", "1,2,3"}, "--crop-box"},
      {{kSample, "--crop-box", "0,0,0,-1,1,1"}, "--crop-box"},
      {{kSample, "--voxel", "0"}, "--voxel"},
      {{kSample, "--voxel", "nan"}, "--voxel"},
      {{kSample, "--sor", "0,1"}, "--sor"},
      {{kSample, "--sor", "8"}, "--sor"},
  };
  for (const auto& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 1) << c.needle;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << "expected '" << c.needle << "' in: " << r.err;
  }
  EXPECT_EQ(run({"--help"}).code, 0);
}

TEST_F(AppTest, BadInputFilesAndNoPartialOutput)
{
  write("old.json", "precious");
  write("empty.pcd", "");
  write("garbage.pcd", "this is not a point cloud\n\x01\x02\x03");
  write("truncated.pcd",
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
        "WIDTH 100\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100\nDATA binary\n\x01\x02");
  write("nan.pcd",
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
        "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\nnan nan nan\nnan 1 2\n3 nan 4\n");
  write("nopoints.pcd",
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
        "WIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n");
  write("noxyz.pcd",
        "# .PCD v0.7\nVERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\n"
        "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2\n3 4\n");
  write("cloud.xyz", "1 2 3\n");
  write("trunc.ply", std::string("ply\nformat binary_little_endian 1.0\nelement vertex 1000\n"
                                 "property float x\nproperty float y\nproperty float z\n"
                                 "end_header\n") + std::string(120, '\1'));
  write("huge.ply", std::string("ply\nformat binary_little_endian 1.0\nelement vertex "
                                "1000000000000\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\n") + std::string(100, '\0'));
  write("notply.ply", "hello world\n");
  fs::create_directories(path("adir.pcd"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {path("missing.pcd"), "does not exist"}, {path("adir.pcd"), "directory"},
      {path("empty.pcd"), "empty"},            {path("garbage.pcd"), "cannot read"},
      {path("truncated.pcd"), "cannot read"},  {path("nan.pcd"), "finite"},
      {path("nopoints.pcd"), "empty"},         {path("noxyz.pcd"), "x, y, z"},
      {path("cloud.xyz"), "unsupported"},      {path("trunc.ply"), "truncated"},
      {path("huge.ply"), "truncated"},         {path("notply.ply"), "magic"},
  };
  for (const auto& c : cases) {
    const Result r = run({c.first, "--json", path("old.json"), "--render", path("new.png")});
    EXPECT_EQ(r.code, 2) << c.first << ": " << r.err;
    EXPECT_NE(r.err.find(c.second), std::string::npos) << "expected '" << c.second << "' in: " << r.err;
    EXPECT_EQ(readAll(path("old.json")), "precious") << "an existing output was clobbered";
    EXPECT_FALSE(fs::exists(path("new.png")));
  }
  for (const auto& f : files())
    EXPECT_EQ(f.find(".tmp"), std::string::npos) << "temporary left behind: " << f;
}

TEST_F(AppTest, UnwritableOutputs)
{
  Result r = run({kSample, "--json", path("no/such/dir/r.json")});
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  fs::create_directories(path("out.json"));
  r = run({kSample, "--json", path("out.json")});
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  if (::geteuid() != 0) { // root may write anywhere
    fs::create_directories(path("ro"));
    fs::permissions(path("ro"), fs::perms::owner_read | fs::perms::owner_exec);
    r = run({kSample, "--json", path("ro/r.json")});
    EXPECT_EQ(r.code, 4);
    fs::permissions(path("ro"), fs::perms::owner_all);
  }
  r = run({kSample, "--json", kSample});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is the input"), std::string::npos) << r.err;
}

TEST_F(AppTest, GraspsPerHand)
{
  const Result r = run({kSample, "--hand", "franka_panda", "--hand", "icub", "--json",
                        path("g.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(readAll(path("g.json")));
  ASSERT_EQ(j["parameters"]["hands"].size(), 2u);
  EXPECT_EQ(j["parameters"]["hands"][0]["name"], "franka_panda");
  int panda = 0, icub = 0;
  for (const auto& g : j["grasps"]) {
    for (const char* key : {"hand", "loop", "position", "quaternion_xyzw", "matrix", "extent", "rotated"})
      ASSERT_TRUE(g.contains(key)) << key;
    (g["hand"] == "franka_panda" ? panda : icub) += 1;
    EXPECT_EQ(g["loop"].get<int>(), 0); // the handle loop is the only loop
    // The quaternion is a unit quaternion and the matrix is a rigid transform whose
    // rotation it is, with the position as translation.
    const auto& q = g["quaternion_xyzw"];
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    EXPECT_NEAR(x * x + y * y + z * z + w * w, 1.0, 1e-9);
    const auto& m = g["matrix"];
    const double r00 = 1 - 2 * (y * y + z * z), r01 = 2 * (x * y - z * w), r02 = 2 * (x * z + y * w);
    const double r20 = 2 * (x * z - y * w), r21 = 2 * (y * z + x * w), r22 = 1 - 2 * (x * x + y * y);
    EXPECT_NEAR(m[0][0].get<double>(), r00, 1e-9);
    EXPECT_NEAR(m[0][1].get<double>(), r01, 1e-9);
    EXPECT_NEAR(m[0][2].get<double>(), r02, 1e-9);
    EXPECT_NEAR(m[2][0].get<double>(), r20, 1e-9);
    EXPECT_NEAR(m[2][1].get<double>(), r21, 1e-9);
    EXPECT_NEAR(m[2][2].get<double>(), r22, 1e-9);
    for (int k = 0; k < 3; ++k)
      EXPECT_DOUBLE_EQ(m[k][3].get<double>(), g["position"][k].get<double>());
    EXPECT_EQ(m[3][3].get<double>(), 1.0);
    EXPECT_LE(g["extent"].get<double>(), 0.0819 + 1e-9);
  }
  EXPECT_GT(panda, 0) << "the Panda hand grasps the mug handle";
  EXPECT_EQ(icub, 0) << "the iCub hand is too large for every slice of the handle";
  for (const auto& rj : j["rejected"])
    EXPECT_FALSE(rj["reason"].get<std::string>().empty());
  EXPECT_EQ(j["parameters"]["hands"][1]["accepted"].get<int>(), 0);
  EXPECT_NE(r.out.find("hand franka_panda"), std::string::npos);
}

TEST_F(AppTest, HandOptionErrors)
{
  Result r = run({kSample, "--hand", "no_such_hand"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("franka_panda"), std::string::npos) << "lists the presets: " << r.err;
  write("bad_hand.json", "{\"name\": \"x\", \"height\": -1, \"radius\": 0.02}");
  r = run({kSample, "--hand", path("bad_hand.json")});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("height"), std::string::npos) << r.err;
  r = run({kSample, "--no-grasps", "--hand", "icub"});
  EXPECT_EQ(r.code, 1);
  r = run({kSample, "--render-hand", "icub", "--hand", "franka_panda"});
  EXPECT_EQ(r.code, 1);
  r = run({kSample, "--loop-point-step", "-1"});
  EXPECT_EQ(r.code, 1);
  write("good_hand.yaml", "name: my_gripper\nheight: 0.02\nradius: 0.04\nsymmetric: true\n");
  r = run({kSample, "--hand", path("good_hand.yaml"), "--json", path("h.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(readAll(path("h.json")));
  EXPECT_EQ(j["parameters"]["hands"][0]["name"], "my_gripper");
  EXPECT_NEAR(j["parameters"]["hands"][0]["phi"].get<double>(), std::sqrt(0.02 * 0.02 + 0.08 * 0.08), 1e-12);
  r = run({kSample, "--no-grasps", "--json", path("n.json")});
  ASSERT_EQ(r.code, 0);
  EXPECT_TRUE(nlohmann::json::parse(readAll(path("n.json")))["grasps"].empty());
}

TEST_F(AppTest, ViewWithoutDisplayIsSkippedWithAMessage)
{
  // No display in the test environment: the run succeeds and says why there is no window.
  const std::string display = std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "";
  const std::string wayland = std::getenv("WAYLAND_DISPLAY") ? std::getenv("WAYLAND_DISPLAY") : "";
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  const Result r = run({kSample, "--view", "--no-grasps", "--json", path("v.json")});
  if (!display.empty())
    ::setenv("DISPLAY", display.c_str(), 1);
  if (!wayland.empty())
    ::setenv("WAYLAND_DISPLAY", wayland.c_str(), 1);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("no display"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(path("v.json")));
}

TEST_F(AppTest, NoiseFilters)
{
  const Result r = run({kSample, "--crop-box", "-1,-1,-1,1,1,1", "--voxel", "0.002", "--sor",
                        "8,2", "--json", path("f.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(readAll(path("f.json")));
  const auto& f = j["parameters"]["filters"];
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0]["filter"], "crop_box");
  EXPECT_EQ(f[1]["filter"], "voxel_grid");
  EXPECT_EQ(f[2]["filter"], "statistical_outlier_removal");
  EXPECT_EQ(f[0]["points_out"].get<int>(), 4000); // the box holds the whole mug
  EXPECT_LT(f[1]["points_out"].get<int>(), 4000);
  EXPECT_LE(f[2]["points_out"].get<int>(), f[1]["points_out"].get<int>());
  EXPECT_EQ(j["input"]["points_after_filters"].get<int>(), f[2]["points_out"].get<int>());
  // The handle loop survives the filters.
  ASSERT_GE(j["loops"].size(), 1u);
  bool handle = false;
  for (const auto& l : j["loops"])
    handle = handle || (l["length"].get<double>() > 0.09 && l["length"].get<double>() < 0.14);
  EXPECT_TRUE(handle);
  // A box that holds nothing: a clear error.
  const Result e = run({kSample, "--crop-box", "5,5,5,6,6,6"});
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("no point is left"), std::string::npos) << e.err;
}

TEST_F(AppTest, NoLoopMessageSaysWhy)
{
  // A sphere-like blob of points: no loop at all.
  std::ostringstream pcd;
  pcd << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH 500\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 500\nDATA ascii\n";
  for (int i = 0; i < 500; ++i) {
    const double z = -1 + 2 * (i + 0.5) / 500, a = i * 2.399963;
    const double r = std::sqrt(1 - z * z);
    pcd << r * std::cos(a) << " " << r * std::sin(a) << " " << z << "\n";
  }
  write("sphere.pcd", pcd.str());
  Result r = run({path("sphere.pcd"), "--json", path("s.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("No loop"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(readAll(path("s.json")));
  EXPECT_TRUE(j["loops"].empty());
  // Tiny d: sampling gaps only, all below the diameter threshold.
  r = run({kSample, "--d-factor", "2", "--min-loop-diameter", "0.2"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("below the minimum diameter"), std::string::npos) << r.out;
}

namespace {
const std::string kYcb = std::string(PCL_LOOPS_SHARED_DATA_DIR) + "/ycb/";

nlohmann::json
runObject(const std::string& object, const std::string& json)
{
  const Result r = run({kYcb + object, "--sample", "4000", "--json", json});
  EXPECT_EQ(r.code, 0) << object << ": " << r.err;
  return nlohmann::json::parse(readAll(json));
}
} // namespace

TEST_F(AppTest, SharedObjectsWithDefaultFlags)
{
  if (!fs::exists(kYcb + "025_mug.ply"))
    GTEST_SKIP() << "shared data absent: " << kYcb;
  // Objects without a hole: no loop, no grasp.
  for (const char* object : {"024_bowl.ply", "021_bleach_cleanser.ply", "029_plate.ply"}) {
    const auto j = runObject(object, path("neg.json"));
    EXPECT_TRUE(j["loops"].empty()) << object;
    EXPECT_TRUE(j["grasps"].empty()) << object;
  }
  // Mug and pitcher: grasps, all on the handle loop, from the parallel grippers (which
  // fit the handles); the mug's slices are too wide or fill the hole for the paper's hands.
  for (const char* object : {"025_mug.ply", "019_pitcher_base.ply"}) {
    const auto j = runObject(object, path("pos.json"));
    ASSERT_EQ(j["loops"].size(), 1u) << object << ": the handle loop only";
    std::map<std::string, int> per_hand;
    for (const auto& g : j["grasps"]) {
      EXPECT_EQ(g["loop"].get<int>(), 0);
      ++per_hand[g["hand"].get<std::string>()];
    }
    EXPECT_GT(per_hand["franka_panda"], 0) << object;
    EXPECT_GT(per_hand["robotiq_2f85"], 0) << object;
    if (std::string(object) == "025_mug.ply")
      for (const char* big : {"schunk_sdh", "armar3", "dlr1", "icub"})
        EXPECT_EQ(per_hand[big], 0) << big << " on the mug";
  }
  // Scissors: both finger loops are found as loops (the smaller is 0.034 m across), as two
  // long-lived classes of the barcode.
  {
    const auto j = runObject("037_scissors.ply", path("sc.json"));
    ASSERT_EQ(j["loops"].size(), 2u);
    for (const auto& l : j["loops"]) {
      EXPECT_GT(l["diameter"].get<double>(), 0.03);
      EXPECT_LT(l["diameter"].get<double>(), 0.07);
    }
    EXPECT_EQ(j["parameters"]["auto_d"]["long_lived"].get<int>(), 2);
  }
}

// Auto d (the default): the report says what was chosen and why, the barcode of the whole
// filtration is in it and consistent with the rank at d, every loop has its class's
// persistence, and --barcode writes the plot.
TEST_F(AppTest, AutoDReportAndBarcode)
{
  const Result r = run({kSample, "--no-grasps", "--min-loop-diameter", "0", "--json",
                        path("a.json"), "--barcode", path("b.png")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(readAll(path("a.json")));
  const double d = j["parameters"]["d"].get<double>();
  const double s = j["parameters"]["mean_spacing"].get<double>();
  EXPECT_EQ(j["parameters"]["d_source"], "auto (H1 persistence)");
  const auto& a = j["parameters"]["auto_d"];
  EXPECT_DOUBLE_EQ(a["d"].get<double>(), d);
  EXPECT_GE(d, 2 * s * 0.99);
  EXPECT_LE(d, 16 * s * 1.01);
  EXPECT_FALSE(a["reason"].get<std::string>().empty());
  EXPECT_NE(r.out.find("auto d: "), std::string::npos);
  // Bars alive at d: the rank of H1(K_d).
  int alive = 0;
  for (const auto& b : j["barcode"]["h1"]) {
    ASSERT_FALSE(b[1].is_null()) << "the whole Delaunay complex kills every class";
    alive += b[0].get<double>() < d && d <= b[1].get<double>();
  }
  EXPECT_EQ(alive, j["rank_h1"].get<int>());
  EXPECT_EQ(j["barcode"]["components_at_d"].get<int>(), j["complex"]["components"].get<int>());
  // The default minimum persistence with auto d keeps the long-lived classes only.
  EXPECT_DOUBLE_EQ(j["parameters"]["min_persistence"].get<double>(), 6.0);
  ASSERT_GE(j["loops"].size(), 1u);
  bool handle = false;
  for (const auto& l : j["loops"]) {
    const auto& p = l["persistence"];
    EXPECT_LT(p["birth"].get<double>(), d);
    EXPECT_GE(p["death"].get<double>(), d);
    EXPECT_GE(p["death"].get<double>() - p["birth"].get<double>(), 6 * s * (1 - 1e-9));
    handle = handle || l["diameter"].get<double>() > 0.04;
  }
  EXPECT_TRUE(handle);
  EXPECT_EQ(j["rank_h1"].get<int>(), static_cast<int>(j["loops"].size()) +
                                         j["loops_below_min_diameter"].get<int>() +
                                         j["loops_short_lived"].get<int>());
  int w = 0, h = 0;
  ASSERT_TRUE(pngSize(readAll(path("b.png")), w, h));
  EXPECT_EQ(w, 1200);
  EXPECT_EQ(h, 700);

  // With a fixed small d and --persistence: many loops, fewer with --min-persistence.
  Result r2 = run({kSample, "--d-factor", "3", "--persistence", "--no-grasps",
                   "--min-loop-diameter", "0", "--json", path("p.json")});
  ASSERT_EQ(r2.code, 0) << r2.err;
  const auto j2 = nlohmann::json::parse(readAll(path("p.json")));
  EXPECT_FALSE(j2["parameters"].contains("auto_d"));
  EXPECT_GT(j2["loops"].size(), 20u);
  r2 = run({kSample, "--d-factor", "3", "--min-persistence", "6", "--no-grasps",
            "--min-loop-diameter", "0", "--json", path("q.json")});
  ASSERT_EQ(r2.code, 0) << r2.err;
  const auto j3 = nlohmann::json::parse(readAll(path("q.json")));
  EXPECT_LT(j3["loops"].size(), 5u);
  EXPECT_GT(j3["loops_short_lived"].get<int>(), 20);
}

TEST_F(AppTest, AutoDAndMemoryOptionErrors)
{
  for (const auto& args : std::vector<std::vector<std::string>>{
           {kSample, "--auto-d", "-d", "0.01"},
           {kSample, "--auto-d", "--d-factor", "8"},
           {kSample, "-d", "0.01", "--d-factor", "8"},
           {kSample, "--min-persistence", "-1"},
           {kSample, "--min-persistence", "nan"},
           {kSample, "--max-memory", "0"},
           {kSample, "--barcode", path("b.jpg")},
           {kSample, "--barcode", ""}}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 1) << args[1] << " " << args[2] << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
  }
  // A memory budget too small for the cloud: refused before the work, exit 2, nothing
  // written, the message says how much and what to do.
  const Result r = run({kSample, "--max-memory", "1", "--json", path("m.json")});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("memory limit"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("voxel"), std::string::npos) << r.err;
  EXPECT_TRUE(files().empty());
}

TEST_F(AppTest, BlockPointsGiveTheSameReport)
{
  // Slabs change how K_d is built, not what it is: the same complex and loops.
  for (const auto& bad : {"-5", "1.5", "nan", "many"}) {
    const Result r = run({kSample, "-d", "0.012", "--block-points", bad});
    EXPECT_EQ(r.code, 1) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--block-points"), std::string::npos) << r.err;
  }
  const Result a = run({kSample, "-d", "0.012", "--no-grasps", "--no-timings", "--json", path("a.json")});
  ASSERT_EQ(a.code, 0) << a.err;
  const Result b = run({kSample, "-d", "0.012", "--no-grasps", "--no-timings", "--block-points", "1000",
                        "--json", path("b.json")});
  ASSERT_EQ(b.code, 0) << b.err;
  auto ja = nlohmann::json::parse(readAll(path("a.json")));
  auto jb = nlohmann::json::parse(readAll(path("b.json")));
  EXPECT_EQ(ja["parameters"]["block_points"], 0);
  EXPECT_EQ(jb["parameters"]["block_points"], 1000);
  EXPECT_EQ(ja["complex"]["slabs"], 0);
  EXPECT_GE(jb["complex"]["slabs"].get<int>(), 2);
  EXPECT_EQ(ja["complex"]["slab_points"], 0);
  EXPECT_EQ(jb["complex"]["slab_points"], 1000);
  // The summary says so (and nothing about slabs without them).
  EXPECT_NE(b.out.find("triangulated in " + std::to_string(jb["complex"]["slabs"].get<int>()) +
                       " slabs of about 1000 points"),
            std::string::npos)
      << b.out;
  EXPECT_EQ(a.out.find("slabs"), std::string::npos) << a.out;
  // One slab at a time (--slab-threads 1), the loop search on two threads: the same
  // report; bad values refused.
  for (const auto& bad : {"-1", "2.5", "nan", "1025"}) {
    const Result r = run({kSample, "-d", "0.012", "--block-points", "1000", "--slab-threads", bad});
    EXPECT_EQ(r.code, 1) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--slab-threads"), std::string::npos) << r.err;
  }
  const Result c = run({kSample, "-d", "0.012", "--no-grasps", "--no-timings", "--block-points", "1000",
                        "--slab-threads", "1", "--threads", "2", "--json", path("c.json")});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("slabs of about 1000 points, 1 at a time"), std::string::npos) << c.out;
  auto jc = nlohmann::json::parse(readAll(path("c.json")));
  EXPECT_EQ(jc["parameters"]["slab_threads"], 1);
  EXPECT_EQ(jc["parameters"]["threads"], 2);
  EXPECT_EQ(jc["complex"], jb["complex"]);
  EXPECT_EQ(jc["loops"], jb["loops"]);
  for (auto* j : {&ja, &jb}) {
    (*j)["parameters"].erase("block_points");
    (*j)["complex"].erase("slabs");
    (*j)["complex"].erase("slab_points");
  }
  EXPECT_EQ(ja["complex"], jb["complex"]);
  EXPECT_EQ(ja["loops"], jb["loops"]);
  EXPECT_FALSE(ja["loops"].empty());
}

TEST_F(AppTest, WorkLimitSaysTheLoopsAreNotExact)
{
  // A work limit that every component passes with its first tree: the report keeps a
  // basis (as many loops as rank H1) and says that it is not exact; without it, exact.
  for (const auto& bad : {"-1", "nan", "inf", "x"}) {
    const Result r = run({kSample, "-d", "0.012", "--work-limit", bad});
    EXPECT_EQ(r.code, 1) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--work-limit"), std::string::npos) << r.err;
  }
  const Result a = run({kSample, "-d", "0.012", "--min-loop-diameter", "0", "--no-grasps", "--json", path("a.json")});
  ASSERT_EQ(a.code, 0) << a.err;
  const Result b = run({kSample, "-d", "0.012", "--min-loop-diameter", "0", "--no-grasps", "--work-limit", "0.5",
                        "--json", path("b.json")});
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = nlohmann::json::parse(readAll(path("a.json")));
  const auto jb = nlohmann::json::parse(readAll(path("b.json")));
  EXPECT_TRUE(ja["parameters"]["exact"].get<bool>());
  EXPECT_EQ(ja["parameters"]["work_limit"].get<double>(), 0.0);
  EXPECT_FALSE(jb["parameters"]["exact"].get<bool>());
  EXPECT_EQ(jb["parameters"]["work_limit"].get<double>(), 0.5);
  EXPECT_EQ(jb["rank_h1"], ja["rank_h1"]);
  ASSERT_EQ(jb["loops"].size(), static_cast<std::size_t>(jb["rank_h1"].get<int>()));
  double ta = 0, tb = 0;
  for (const auto& l : ja["loops"]) {
    ta += l["length"].get<double>();
    EXPECT_TRUE(l["certified"].get<bool>());
  }
  std::size_t uncertified = 0;
  for (const auto& l : jb["loops"]) {
    tb += l["length"].get<double>();
    uncertified += !l["certified"].get<bool>();
  }
  EXPECT_GE(tb, ta * (1 - 1e-9));
  EXPECT_GE(uncertified, 1u); // the loops it did not prove say so
  EXPECT_NE(b.out.find("not certified shortest"), std::string::npos) << b.out;
  // It bounds the exact search only: with --approximate it is refused.
  const Result c = run({kSample, "-d", "0.012", "--approximate", "--work-limit", "2", "--json", path("c.json")});
  EXPECT_EQ(c.code, 1) << c.err;
  EXPECT_NE(c.err.find("--work-limit"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("--approximate"), std::string::npos) << c.err;
  EXPECT_FALSE(std::filesystem::exists(path("c.json")));
}
