/*
 * The bad-input matrix (issue 6): every library class and every app against degenerate
 * clouds, bad parameters and bad files. Data-driven: a library case is one row of
 * kClouds or kBadParams, an app is one row of apps(), a file case one row of
 * fileCases(). Each cell checks a defined result (the exit code or the return value), a
 * message naming the problem, and for the apps that a failure leaves no output behind
 * and does not clobber an existing output file.
 */
#include "app_common.h"
#include "loop_grasp_app.h"
#include "shapes.h"

#include <pcl_loops/delaunay_refine.h>
#include <pcl_loops/end_effector.h>
#include <pcl_loops/grasp_frame_estimator.h>
#include <pcl_loops/loop_grasp_pipeline.h>
#include <pcl_loops/loop_slice_volume.h>
#include <pcl_loops/short_loop_extractor.h>

#include <pcl/console/print.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;
using namespace pcl_loops;
using Pts = std::vector<std::array<double, 3>>;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

Pts
scaled(Pts p, double s)
{
  for (auto& q : p)
    for (double& c : q)
      c *= s;
  return p;
}

/** A torus with a handle of 10 cm: loops exist at d ~ 2.5 cm. */
Pts
ring()
{
  return test::sampleTorus(0.05, 0.015, 400, 7);
}

Cloud::Ptr
toCloud(const Pts& pts)
{
  auto c = pcl::make_shared<Cloud>();
  for (const auto& p : pts)
    c->push_back(pcl::PointXYZ(static_cast<float>(p[0]), static_cast<float>(p[1]),
                               static_cast<float>(p[2])));
  return c;
}

// ------------------------------------------------------------------ library: clouds

/** A degenerate cloud and what the library must do with it. */
struct CloudCase
{
  std::string name;
  std::function<Pts()> points;
  double d;            ///< d in the cloud's units
  bool refine_ok;      ///< DelaunayRefine::compute() succeeds
  int max_rank;        ///< rank H1 bound (-1: no bound)
  std::string message; ///< regex the failure message matches (refine_ok false)
};

const std::vector<CloudCase>&
cloudCases()
{
  static const std::vector<CloudCase> cases = {
      {"empty", [] { return Pts{}; }, 0.02, false, 0, "empty|no point"},
      {"one_point", [] { return Pts{{0.1, 0.2, 0.3}}; }, 0.02, true, 0, ""},
      {"two_points", [] { return Pts{{0, 0, 0}, {0.01, 0, 0}}; }, 0.02, true, 0, ""},
      {"three_points", [] { return Pts{{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}}; }, 0.02, true, 0, ""},
      {"all_nan", [] { return Pts(50, {kNaN, kNaN, kNaN}); }, 0.02, false, 0, "finite"},
      {"nan_and_inf_mixed",
       [] {
         Pts p = ring();
         for (std::size_t i = 0; i < p.size(); i += 3)
           p[i] = {kNaN, i % 2 ? kInf : 0.0, -kInf};
         return p;
       },
       0.03, true, -1, ""},
      {"exact_duplicates",
       [] {
         Pts p;
         for (int k = 0; k < 5; ++k)
           for (const auto& q : ring())
             p.push_back(q);
         return p;
       },
       0.025, true, -1, ""},
      {"single_point_repeated", [] { return Pts(200, {0.5, 0.5, 0.5}); }, 0.02, true, 0, ""},
      {"collinear",
       [] {
         Pts p;
         for (int i = 0; i < 100; ++i)
           p.push_back({0.001 * i, 0.002 * i, -0.001 * i});
         return p;
       },
       0.01, true, 0, ""},
      {"coplanar_annulus",
       [] {
         Pts p;
         for (int i = 0; i < 60; ++i)
           for (double r : {0.04, 0.045, 0.05}) {
             const double a = 2 * M_PI * i / 60;
             p.push_back({r * std::cos(a), r * std::sin(a), 0.0});
           }
         return p;
       },
       0.012, true, -1, ""},
      {"huge_coordinates_1e30", [] { return scaled(ring(), 1e30); }, 0.025e30, true, -1, ""},
      {"tiny_coordinates_1e-30", [] { return scaled(ring(), 1e-30); }, 0.025e-30, true, -1, ""},
      {"coordinates_3e38_overflow", [] { return scaled(ring(), 3e38 / 0.065); }, 1e38, false, 0,
       "overflow"},
  };
  return cases;
}

class LibraryCloudMatrix : public ::testing::TestWithParam<std::size_t>
{
protected:
  void
  SetUp() override
  {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
};

TEST_P(LibraryCloudMatrix, EveryStageGivesADefinedResult)
{
  const CloudCase& c = cloudCases()[GetParam()];
  SCOPED_TRACE(c.name);
  const auto cloud = toCloud(c.points());
  std::size_t finite = 0;
  for (const auto& p : *cloud)
    finite += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);

  DelaunayRefine<pcl::PointXYZ> refine;
  refine.setInputCloud(cloud);
  refine.setMaxEdgeLength(c.d);
  auto complex = std::make_shared<LoopComplex>();
  const bool refined = refine.compute(*complex);
  ASSERT_EQ(refined, c.refine_ok) << refine.getLastError();
  EXPECT_EQ(refine.getLastError().empty(), refined);
  EXPECT_LE(complex->numVertices(), finite);

  // The whole pipeline agrees with the stage-by-stage run on every cloud.
  LoopGraspPipeline<pcl::PointXYZ> pipeline;
  pipeline.setInputCloud(cloud);
  pipeline.setMaxEdgeLength(c.d);
  EndEffector hand;
  ASSERT_TRUE(endEffectorPreset("icub", hand));
  pipeline.addEndEffector(hand);
  LoopGraspResult result;
  const bool piped = pipeline.compute(result);
  EXPECT_EQ(piped, refined) << pipeline.getLastError();
  if (!refined) {
    EXPECT_TRUE(std::regex_search(refine.getLastError(), std::regex(c.message)))
        << refine.getLastError();
    EXPECT_EQ(complex->numVertices(), 0u);
    EXPECT_FALSE(pipeline.getLastError().empty());
    return;
  }

  ShortLoopExtractor<pcl::PointXYZ> extractor;
  extractor.setInputCloud(cloud);
  extractor.setInputComplex(complex);
  std::vector<Loop> loops;
  ASSERT_TRUE(extractor.compute(loops)) << extractor.getLastError();
  if (c.max_rank >= 0) {
    EXPECT_LE(extractor.getRank(), c.max_rank);
  }
  EXPECT_EQ(static_cast<int>(loops.size()) + extractor.getNumBelowMinDiameter(),
            extractor.getRank());
  EXPECT_EQ(result.rank, extractor.getRank());
  for (const auto& l : loops) {
    EXPECT_TRUE(std::isfinite(l.length) && l.length > 0);
    for (int i : l.point_indices) {
      ASSERT_GE(i, 0);
      ASSERT_LT(static_cast<std::size_t>(i), cloud->size());
      const auto& p = (*cloud)[static_cast<std::size_t>(i)];
      EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    }
  }

  LoopSliceVolume<pcl::PointXYZ> slicer;
  slicer.setInputCloud(cloud);
  slicer.setInputComplex(complex);
  slicer.setInputLoops(loops);
  slicer.setSliceWidth(hand.height);
  slicer.setExtentLimit(hand.phi);
  std::vector<LoopVolume> volumes;
  ASSERT_TRUE(slicer.compute(volumes)) << slicer.getLastError();
  GraspFrameEstimator<pcl::PointXYZ> frames;
  frames.setInputCloud(cloud);
  frames.setInputLoops(loops);
  frames.setInputVolumes(volumes);
  frames.setEndEffector(hand);
  std::vector<GraspFrame> accepted;
  ASSERT_TRUE(frames.compute(accepted)) << frames.getLastError();
  for (const auto& f : accepted) {
    EXPECT_TRUE(f.position.allFinite());
    EXPECT_TRUE(f.rotation.allFinite());
    EXPECT_NEAR((f.rotation.transpose() * f.rotation - Eigen::Matrix3d::Identity()).norm(), 0,
                1e-9);
  }
}

/** A gtest-safe name: letters, digits and '_' only ("1e-30" -> "1e_30"). */
std::string
safeName(std::string n)
{
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch)))
      ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Clouds, LibraryCloudMatrix,
                         ::testing::Range<std::size_t>(0, cloudCases().size()),
                         [](const auto& info) { return safeName(cloudCases()[info.param].name); });

// ------------------------------------------------------------------ library: parameters

/** A parameter of a stage set to a bad value: the stage returns false with a message. */
struct ParamCase
{
  std::string stage;     ///< which class
  std::string parameter; ///< its name (in the test name)
  double value;
};

std::vector<ParamCase>
paramCases()
{
  std::vector<ParamCase> cases;
  const std::vector<std::pair<std::string, double>> bad = {
      {"zero", 0.0}, {"negative", -0.01}, {"nan", kNaN}, {"inf", kInf}, {"minus_inf", -kInf}};
  for (const auto& stage_param : std::vector<std::pair<std::string, std::string>>{
           {"DelaunayRefine", "d"},
           {"ShortLoopExtractor", "min_loop_diameter"},
           {"LoopSliceVolume", "lambda"},
           {"LoopSliceVolume", "extent_limit_phi"},
           {"GraspFrameEstimator", "hand_lambda"},
           {"GraspFrameEstimator", "hand_radius"},
           {"GraspFrameEstimator", "hand_phi"},
           {"LoopGraspPipeline", "d"},
           {"LoopGraspPipeline", "min_loop_diameter"},
           {"LoopGraspPipeline", "hand_phi"}})
    for (const auto& b : bad) {
      // A minimum loop diameter of 0 is valid (keep every loop); an extent limit of 0
      // or +Inf means "no limit".
      if (stage_param.second.find("min_loop_diameter") != std::string::npos && b.second == 0)
        continue;
      if (stage_param.second == "extent_limit_phi" && (b.second == 0 || b.second == kInf))
        continue;
      cases.push_back({stage_param.first, stage_param.second + "_" + b.first, b.second});
    }
  return cases;
}

TEST(LibraryParamMatrix, EveryBadParameterIsRefusedWithAMessage)
{
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  const auto cloud = toCloud(ring());
  const double d = 0.025;
  DelaunayRefine<pcl::PointXYZ> good_refine;
  good_refine.setInputCloud(cloud);
  good_refine.setMaxEdgeLength(d);
  auto complex = std::make_shared<LoopComplex>();
  ASSERT_TRUE(good_refine.compute(*complex));
  ShortLoopExtractor<pcl::PointXYZ> good_loops;
  good_loops.setInputCloud(cloud);
  good_loops.setInputComplex(complex);
  std::vector<Loop> loops;
  ASSERT_TRUE(good_loops.compute(loops));
  ASSERT_FALSE(loops.empty()) << "the torus must have loops for the later stages to run";
  EndEffector icub;
  ASSERT_TRUE(endEffectorPreset("icub", icub));
  LoopSliceVolume<pcl::PointXYZ> good_slicer;
  good_slicer.setInputCloud(cloud);
  good_slicer.setInputComplex(complex);
  good_slicer.setInputLoops(loops);
  good_slicer.setSliceWidth(icub.height);
  std::vector<LoopVolume> volumes;
  ASSERT_TRUE(good_slicer.compute(volumes)) << good_slicer.getLastError();

  const auto cases = paramCases();
  for (const ParamCase& c : cases) {
    SCOPED_TRACE(c.stage + " " + c.parameter);
    const bool hand_param = c.parameter.rfind("hand_", 0) == 0;
    EndEffector hand = icub;
    if (c.parameter.rfind("hand_lambda", 0) == 0)
      hand.height = c.value;
    else if (c.parameter.rfind("hand_radius", 0) == 0)
      hand.radius = c.value;
    else if (c.parameter.rfind("hand_phi", 0) == 0)
      hand.phi = c.value;
    if (hand_param) {
      std::string why;
      EXPECT_FALSE(hand.validate(&why));
      EXPECT_FALSE(why.empty());
    }
    bool ok = true;
    std::string error;
    if (c.stage == "DelaunayRefine") {
      DelaunayRefine<pcl::PointXYZ> s;
      s.setInputCloud(cloud);
      s.setMaxEdgeLength(c.value);
      LoopComplex k;
      ok = s.compute(k);
      error = s.getLastError();
      EXPECT_EQ(k.numVertices(), 0u);
    }
    else if (c.stage == "ShortLoopExtractor") {
      ShortLoopExtractor<pcl::PointXYZ> s;
      s.setInputCloud(cloud);
      s.setInputComplex(complex);
      s.setMinLoopDiameter(c.value);
      std::vector<Loop> out;
      ok = s.compute(out);
      error = s.getLastError();
      EXPECT_TRUE(out.empty());
    }
    else if (c.stage == "LoopSliceVolume") {
      LoopSliceVolume<pcl::PointXYZ> s;
      s.setInputCloud(cloud);
      s.setInputComplex(complex);
      s.setInputLoops(loops);
      s.setSliceWidth(c.parameter.rfind("lambda", 0) == 0 ? c.value : icub.height);
      if (c.parameter.rfind("extent_limit_phi", 0) == 0)
        s.setExtentLimit(c.value);
      std::vector<LoopVolume> out;
      ok = s.compute(out);
      error = s.getLastError();
      EXPECT_TRUE(out.empty());
    }
    else if (c.stage == "GraspFrameEstimator") {
      GraspFrameEstimator<pcl::PointXYZ> s;
      s.setInputCloud(cloud);
      s.setInputLoops(loops);
      s.setInputVolumes(volumes);
      s.setEndEffector(hand);
      std::vector<GraspFrame> out;
      ok = s.compute(out);
      error = s.getLastError();
      EXPECT_TRUE(out.empty());
    }
    else {
      LoopGraspPipeline<pcl::PointXYZ> s;
      s.setInputCloud(cloud);
      s.setMaxEdgeLength(c.parameter.rfind("d_", 0) == 0 ? c.value : d);
      if (c.parameter.rfind("min_loop_diameter", 0) == 0)
        s.setMinLoopDiameter(c.value);
      s.addEndEffector(hand);
      LoopGraspResult out;
      ok = s.compute(out);
      error = s.getLastError();
      EXPECT_TRUE(out.loops.empty());
    }
    EXPECT_FALSE(ok) << "accepted";
    EXPECT_FALSE(error.empty()) << "refused without a message";
  }
  RecordProperty("cases", static_cast<int>(cases.size()));
}

// ------------------------------------------------------------------ apps

struct Result
{
  int code;
  std::string out, err;
};

std::string
readAll(const fs::path& p)
{
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void
writeFile(const fs::path& p, const std::string& data)
{
  std::ofstream(p, std::ios::binary) << data;
}

Result
runInProcess(int (*fn)(int, char**, std::ostream&, std::ostream&), const std::string& name,
             std::vector<std::string> args)
{
  args.insert(args.begin(), name);
  std::vector<char*> argv;
  for (auto& a : args)
    argv.push_back(a.data());
  std::ostringstream out, err;
  const int code = fn(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

std::string
shellQuote(const std::string& s)
{
  std::string q = "'";
  for (char c : s)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/** Runs an app executable of the build; stdout and stderr through files in \a dir. */
Result
runExecutable(const std::string& exe, const std::vector<std::string>& args, const fs::path& dir)
{
  std::string cmd = shellQuote(exe);
  for (const auto& a : args)
    cmd += " " + shellQuote(a);
  const fs::path o = dir / ".stdout", e = dir / ".stderr";
  cmd += " >" + shellQuote(o.string()) + " 2>" + shellQuote(e.string()) + " </dev/null";
  const int st = std::system(cmd.c_str());
  Result r{WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), readAll(o), readAll(e)};
  fs::remove(o);
  fs::remove(e);
  return r;
}

std::string
pcdAscii(const Pts& pts)
{
  std::ostringstream s;
  s << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
    << pts.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size()
    << "\nDATA ascii\n";
  s.precision(9);
  for (const auto& p : pts)
    s << p[0] << " " << p[1] << " " << p[2] << "\n";
  return s.str();
}

/** An OFF mesh of the tetrahedron with corner \a o and edge \a e, or of given content. */
std::string
offMesh(const Pts& v, const std::vector<std::array<int, 3>>& f)
{
  std::ostringstream s;
  s.precision(9);
  s << "OFF\n" << v.size() << " " << f.size() << " 0\n";
  for (const auto& p : v)
    s << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (const auto& t : f)
    s << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return s.str();
}

std::string
tetraOff(double scale)
{
  return offMesh({{0, 0, 0}, {scale, 0, 0}, {0, scale, 0}, {0, 0, scale}},
                 {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}});
}

/** One app of the matrix: how to run it, what input it reads, its valid command line. */
struct AppRow
{
  std::string name;
  /** Runs the app with these arguments (without argv[0]) in \a dir. */
  std::function<Result(const std::vector<std::string>&, const fs::path& dir)> run;
  std::string input_ext;  ///< extension of its input ("pcd", "off")
  std::string output_ext; ///< extension of its output file
  /** A small valid input (content) of the app's format. */
  std::function<std::string()> valid_input;
  /** The command line: input, output, extra arguments. */
  std::function<std::vector<std::string>(const std::string& in, const std::string& out,
                                         const std::vector<std::string>& extra)>
      args;
  /** Numeric parameters: option -> a value that must be refused with exit code 1. */
  std::vector<std::pair<std::string, std::string>> bad_params;
};

std::string
appPath(const std::string& name)
{
  return std::string(PCL_LOOPS_BINARY_DIR) + "/apps/" + name;
}

/** The apps. Add an app: one row. */
const std::vector<AppRow>&
apps()
{
  static const std::vector<AppRow> rows = {
      {"pcl_loop_grasp",
       [](const std::vector<std::string>& a, const fs::path&) {
         return runInProcess(&app::runLoopGrasp, "pcl_loop_grasp", a);
       },
       "pcd", "json", [] { return pcdAscii(ring()); },
       [](const std::string& in, const std::string& out, const std::vector<std::string>& extra) {
         std::vector<std::string> a = {in, "--json", out, "--quiet"};
         a.insert(a.end(), extra.begin(), extra.end());
         return a;
       },
       {{"-d", "0"}, {"-d", "-0.01"}, {"-d", "nan"}, {"-d", "inf"}, {"--d-factor", "0"},
        {"--d-factor", "nan"}, {"--min-loop-diameter", "-1"}, {"--min-loop-diameter", "nan"},
        {"--min-loop-diameter", "inf"}, {"--voxel", "0"}, {"--voxel", "-1"}, {"--voxel", "inf"},
        {"--loop-point-step", "-0.01"}, {"--loop-point-step", "nan"}, {"--sample", "0"},
        {"--roots", "0"}, {"--threads", "-1"}, {"--threads", "2.5"}, {"--threads", "nan"},
        {"--block-points", "-1"}, {"--slab-threads", "-1"}, {"--slab-threads", "inf"},
        {"--work-limit", "-1"}, {"--work-limit", "nan"}, {"--work-limit", "inf"},
        {"-d", "abc"}}},
      {"pcl_loop_sample",
       [](const std::vector<std::string>& a, const fs::path& dir) {
         return runExecutable(appPath("pcl_loop_sample"), a, dir);
       },
       "off", "pcd", [] { return tetraOff(0.1); },
       [](const std::string& in, const std::string& out, const std::vector<std::string>& extra) {
         // The app takes the first of repeated options: an -n under test replaces ours.
         std::vector<std::string> a = {in, out};
         if (std::find(extra.begin(), extra.end(), "-n") == extra.end())
           a.insert(a.end(), {"-n", "300"});
         a.insert(a.end(), extra.begin(), extra.end());
         return a;
       },
       {{"-n", "0"}, {"-n", "-5"}, {"-n", "nan"}, {"-n", "inf"}, {"-n", "1.5"}, {"--scale", "0"},
        {"--scale", "-1"}, {"--scale", "nan"}, {"--scale", "inf"}, {"--seed", "-1"}}},
  };
  return rows;
}

/** What a case writes as the app's input, and what it expects. */
struct FileCase
{
  std::string name;
  /** Prepares the input in \a dir for \a app; returns its path. */
  std::function<std::string(const AppRow& app, const fs::path& dir)> input;
  /** Where the output goes ("" = dir/out.<ext>). */
  std::function<std::string(const AppRow& app, const fs::path& dir)> output;
  /** Expected exit code per app name (an app not listed: the case does not apply). */
  std::map<std::string, int> code;
  std::string message;            ///< regex stderr matches (failures)
  std::vector<std::string> extra; ///< extra arguments of this case
};

std::string
inputOf(const AppRow& app, const fs::path& dir, const std::string& content)
{
  const fs::path p = dir / ("in." + app.input_ext);
  writeFile(p, content);
  return p.string();
}

const std::vector<FileCase>&
fileCases()
{
  using A = const AppRow&;
  using D = const fs::path&;
  auto valid = [](A a, D d) { return inputOf(a, d, a.valid_input()); };
  auto out_default = [](A a, D d) { return (d / ("out." + a.output_ext)).string(); };
  auto cloud = [](Pts pts) {
    return [pts](A a, D d) {
      if (a.input_ext != "pcd")
        return inputOf(a, d, "");
      return inputOf(a, d, pcdAscii(pts));
    };
  };
  auto mesh = [](std::string content) {
    return [content](A a, D d) { return inputOf(a, d, content); };
  };
  static const std::vector<FileCase> cases = {
      {"valid_input", valid, out_default, {{"pcl_loop_grasp", 0}, {"pcl_loop_sample", 0}}, ""},
      {"missing_file", [](A a, D d) { return (d / ("missing." + a.input_ext)).string(); },
       out_default, {{"pcl_loop_grasp", 2}, {"pcl_loop_sample", 2}}, "does not exist|not found|No such"},
      {"empty_file", [](A a, D d) { return inputOf(a, d, ""); }, out_default,
       {{"pcl_loop_grasp", 2}, {"pcl_loop_sample", 2}}, "empty"},
      {"truncated_file",
       [](A a, D d) {
         const std::string v = a.valid_input();
         return inputOf(a, d, v.substr(0, v.size() / 3 * 2 - 7));
       },
       out_default, {{"pcl_loop_grasp", 2}, {"pcl_loop_sample", 2}}, "truncat|cannot read|expected|missing|end of"},
      {"corrupt_file",
       [](A a, D d) {
         std::string v = a.valid_input();
         for (std::size_t i = v.size() / 4; i < v.size(); i += 5)
           v[i] = static_cast<char>(0x80 + i % 64);
         return inputOf(a, d, v);
       },
       out_default, {{"pcl_loop_grasp", 2}, {"pcl_loop_sample", 2}}, "."},
      {"wrong_format",
       [](A a, D d) {
         return inputOf(a, d, a.input_ext == "pcd" ? tetraOff(0.1) : pcdAscii(ring()));
       },
       out_default, {{"pcl_loop_grasp", 2}, {"pcl_loop_sample", 2}}, "."},
      {"directory_as_input",
       [](A a, D d) {
         const fs::path p = d / ("adir." + a.input_ext);
         fs::create_directories(p);
         return p.string();
       },
       out_default, {{"pcl_loop_grasp", 2}, {"pcl_loop_sample", 2}}, "directory"},
      {"output_dir_missing", valid, [](A a, D d) { return (d / "no/such/dir/out." ).string() + a.output_ext; },
       {{"pcl_loop_grasp", 4}, {"pcl_loop_sample", 4}}, "does not exist"},
      {"output_is_directory", valid,
       [](A a, D d) {
         const fs::path p = d / ("odir." + a.output_ext);
         fs::create_directories(p);
         return p.string();
       },
       {{"pcl_loop_grasp", 4}, {"pcl_loop_sample", 4}}, "directory"},
      {"output_under_a_file", valid,
       [](A a, D d) {
         writeFile(d / "plain", "x");
         return (d / "plain" / ("out." + a.output_ext)).string();
       },
       {{"pcl_loop_grasp", 4}, {"pcl_loop_sample", 4}}, "."},
      // Clouds (pcl_loop_grasp) and meshes (pcl_loop_sample) with degenerate content.
      {"cloud_no_points", cloud({}), out_default, {{"pcl_loop_grasp", 2}}, "empty"},
      {"cloud_value_not_a_number", // PCL alone reads "abc" as 0 without a word
       [](A a, D d) {
         std::string v = pcdAscii({{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}});
         v.replace(v.rfind("0.01"), 4, "abc");
         return inputOf(a, d, v);
       },
       out_default, {{"pcl_loop_grasp", 2}}, "not a number"},
      {"cloud_one_point", cloud({{0, 0, 0}}), out_default, {{"pcl_loop_grasp", 2}},
       "fewer than two distinct points"},
      {"cloud_two_points", cloud({{0, 0, 0}, {0.01, 0, 0}}), out_default, {{"pcl_loop_grasp", 0}}, ""},
      {"cloud_three_points", cloud({{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}}), out_default,
       {{"pcl_loop_grasp", 0}}, ""},
      {"cloud_all_nan", cloud(Pts(20, {kNaN, kNaN, kNaN})), out_default, {{"pcl_loop_grasp", 2}},
       "finite"},
      {"cloud_single_point_repeated", cloud(Pts(50, {1, 2, 3})), out_default,
       {{"pcl_loop_grasp", 2}}, "distinct"},
      {"cloud_duplicates",
       [](A a, D d) {
         Pts p = ring(), q = p;
         for (int k = 0; k < 3; ++k)
           p.insert(p.end(), q.begin(), q.end());
         return a.input_ext == "pcd" ? inputOf(a, d, pcdAscii(p)) : inputOf(a, d, "");
       },
       out_default, {{"pcl_loop_grasp", 0}}, ""},
      {"cloud_collinear",
       cloud([] {
         Pts p;
         for (int i = 0; i < 50; ++i)
           p.push_back({0.002 * i, 0, 0});
         return p;
       }()),
       out_default, {{"pcl_loop_grasp", 0}}, ""},
      {"cloud_coplanar",
       cloud([] {
         Pts p;
         for (int i = 0; i < 20; ++i)
           for (int j = 0; j < 20; ++j)
             p.push_back({0.005 * i, 0.005 * j, 0.1});
         return p;
       }()),
       out_default, {{"pcl_loop_grasp", 0}}, ""},
      {"cloud_1e30", cloud(scaled(ring(), 1e30)), out_default, {{"pcl_loop_grasp", 0}}, ""},
      {"cloud_3e38", cloud(scaled(ring(), 3e38 / 0.065)), out_default, {{"pcl_loop_grasp", 2}},
       "overflow"},
      {"cloud_1e-30", cloud(scaled(ring(), 1e-30)), out_default, {{"pcl_loop_grasp", 0}}, ""},
      {"mesh_zero_area", mesh(offMesh({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}})),
       out_default, {{"pcl_loop_sample", 2}}, "area"},
      {"mesh_no_faces", mesh("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), out_default,
       {{"pcl_loop_sample", 2}}, "face"},
      {"mesh_nan_vertex", mesh(offMesh({{0, 0, 0}, {kNaN, 0, 0}, {0, 1, 0}}, {{0, 1, 2}})),
       out_default, {{"pcl_loop_sample", 2}}, "finite|NaN|nan"},
      {"mesh_bad_index", mesh(offMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 7}})),
       out_default, {{"pcl_loop_sample", 2}}, "range|index"},
      {"mesh_1e30", mesh(tetraOff(1e30)), out_default, {{"pcl_loop_sample", 0}}, ""},
      {"mesh_1e-30", mesh(tetraOff(1e-30)), out_default, {{"pcl_loop_sample", 0}}, ""},
      {"mesh_1e30_scale_overflows_float", mesh(tetraOff(1e30)), out_default,
       {{"pcl_loop_sample", 1}}, "overflow", {"--scale", "1e10"}},
  };
  return cases;
}

/** The cells of the matrix: (app, case) pairs where the case applies to the app, plus
 *  (app, bad parameter) pairs. */
struct Cell
{
  std::size_t app;
  int file_case;  ///< index into fileCases(), or -1
  int bad_param;  ///< index into the app's bad_params, or -1
};

std::vector<Cell>
cells()
{
  std::vector<Cell> c;
  for (std::size_t a = 0; a < apps().size(); ++a) {
    for (std::size_t f = 0; f < fileCases().size(); ++f)
      if (fileCases()[f].code.count(apps()[a].name))
        c.push_back({a, static_cast<int>(f), -1});
    for (std::size_t p = 0; p < apps()[a].bad_params.size(); ++p)
      c.push_back({a, -1, static_cast<int>(p)});
  }
  return c;
}

std::string
cellName(const Cell& c)
{
  std::string n = apps()[c.app].name + "_";
  if (c.file_case >= 0)
    n += fileCases()[static_cast<std::size_t>(c.file_case)].name;
  else {
    const auto& p = apps()[c.app].bad_params[static_cast<std::size_t>(c.bad_param)];
    n += "param" + p.first + "_" + p.second;
  }
  return safeName(n) + "_" + std::to_string(c.app) + "_" + std::to_string(c.file_case + 1) + "_" +
         std::to_string(c.bad_param + 1);
}

class AppMatrix : public ::testing::TestWithParam<Cell>
{
protected:
  void
  SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("pcl_loops_matrix_" + std::to_string(::getpid()) + "_" +
                                        cellName(GetParam()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void
  TearDown() override
  {
    fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_P(AppMatrix, DefinedExitCodeMessageAndNoPartialOutput)
{
  const Cell& cell = GetParam();
  const AppRow& app = apps()[cell.app];
  if (app.name != "pcl_loop_grasp" && !fs::exists(appPath(app.name)))
    GTEST_SKIP() << appPath(app.name) << " is not built";
  std::string in, out, message;
  std::vector<std::string> extra;
  int expected = 0;
  if (cell.file_case >= 0) {
    const FileCase& fc = fileCases()[static_cast<std::size_t>(cell.file_case)];
    in = fc.input(app, dir_);
    out = fc.output(app, dir_);
    expected = fc.code.at(app.name);
    message = fc.message;
    extra = fc.extra;
  }
  else {
    const auto& p = app.bad_params[static_cast<std::size_t>(cell.bad_param)];
    in = inputOf(app, dir_, app.valid_input());
    out = (dir_ / ("out." + app.output_ext)).string();
    extra = {p.first, p.second};
    expected = app::kExitUsage;
    message = std::regex_replace(p.first, std::regex("^-+"), "");
  }
  // An existing output of an earlier run must survive a failed run untouched.
  const bool plain_output = fs::path(out).parent_path() == dir_ && !fs::is_directory(out);
  if (plain_output)
    writeFile(out, "precious earlier result");
  const Result r = app.run(app.args(in, out, extra), dir_);
  ASSERT_EQ(r.code, expected) << "stderr: " << r.err;
  if (expected == app::kExitOk) {
    EXPECT_NE(readAll(out), "precious earlier result") << "a successful run did not write";
    return;
  }
  EXPECT_TRUE(std::regex_search(r.err, std::regex(message, std::regex::icase)))
      << "expected /" << message << "/ in: " << r.err;
  EXPECT_NE(r.err.find(app.name + ":"), std::string::npos) << "message without the app name";
  if (plain_output) {
    EXPECT_EQ(readAll(out), "precious earlier result") << "a failed run clobbered the output";
  }
  for (const auto& e : fs::recursive_directory_iterator(dir_)) {
    const std::string f = e.path().filename().string();
    EXPECT_TRUE(f.rfind("in.", 0) == 0 || f.rfind("out.", 0) == 0 || f == "plain" ||
                f.rfind("adir", 0) == 0 || f.rfind("odir", 0) == 0)
        << "left behind: " << e.path();
  }
}

INSTANTIATE_TEST_SUITE_P(Apps, AppMatrix, ::testing::ValuesIn(cells()),
                         [](const auto& info) { return cellName(info.param); });

} // namespace
