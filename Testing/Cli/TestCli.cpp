// End-to-end tests of the radgather program: exit codes, messages and output files.
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace {
struct CliRun { int code; std::string out; };

CliRun run(const std::string& args) {
  std::string cmd = std::string(RG_CLI) + " " + args + " 2>&1";
  CliRun r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

std::string writeFile(const std::string& name, const std::string& text) {
  std::string path = rgtest::tempPath(name);
  std::ofstream(path) << text;
  return path;
}

const char* kBoxObj =
    "mtllib box.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "usemtl white\n"
    "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
} // namespace

TEST(Cli, SolvesTheCornellBox) {
  std::string out = rgtest::tempPath("cornell_elements.vtp");
  std::string stats = rgtest::tempPath("cornell_stats.json");
  std::remove(out.c_str());
  CliRun r = run("solve " RG_DATA_DIR "/cornell_box.obj --quiet --out " + out + " --stats " + stats);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("patches"), std::string::npos);
  EXPECT_NE(r.out.find("links"), std::string::npos);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_EQ(j["mesh"]["input_faces"].get<int>(), 16);
  EXPECT_GT(j["radiosity"]["elements"].get<int>(), j["mesh"]["patches"].get<int>());
  EXPECT_GT(j["radiosity"]["links"].get<int>(), 100);
  EXPECT_GT(j["radiosity"]["shadow_rays"].get<double>(), 0);
  EXPECT_TRUE(j["radiosity"]["converged"].get<bool>());
  EXPECT_TRUE(j["radiosity"]["has_emitter"].get<bool>());
  std::ifstream vtp(out);
  std::stringstream ss;
  ss << vtp.rdbuf();
  for (const char* name : {"Radiosity", "Radiance", "Reflectance", "Emission", "PatchId", "Level"})
    EXPECT_NE(ss.str().find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
}

TEST(Cli, NoEmitterIsValidAndSaysSo) {
  writeFile("box.mtl", "newmtl white\nKd 0.5 0.5 0.5\n");
  std::string obj = writeFile("box.obj", kBoxObj);
  CliRun r = run("solve " + obj + " --quiet --out ''");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("no emitter"), std::string::npos) << r.out;
}

// Each bad input: a clear message and a non-zero exit, never a crash (exit >= 128).
TEST(Cli, BadInputsFailCleanly) {
  struct Case { std::string obj, mtl, expect; };
  const std::string v = "v 0 0 0\nv 1 0 0\nv 1 1 0\n";
  std::vector<Case> cases = {
      {"", "", "cannot open"},
      {"mtllib bad.mtl\n" + v + "usemtl m\nf 1 2 3\nx 1 2\n", "newmtl m\nKd 0.5 0.5 0.5\n", ":7"},
      {"mtllib bad.mtl\nv 0 nan 0\nv 1 0 0\nv 1 1 0\nusemtl m\nf 1 2 3\n", "newmtl m\nKd 0.5 0.5 0.5\n", "finite"},
      {"mtllib bad.mtl\nv 0 inf 0\nv 1 0 0\nv 1 1 0\nusemtl m\nf 1 2 3\n", "newmtl m\nKd 0.5 0.5 0.5\n", "finite"},
      {"mtllib bad.mtl\n" + v + "usemtl m\nf 1 2 3\n", "newmtl m\nKd 1.0 0.5 0.5\n", "m"},
      {"mtllib bad.mtl\n" + v + "usemtl m\nf 1 2 3\n", "newmtl m\nKd 0.5 0.5 0.5\nKe -1 0 0\n", "m"},
      {"mtllib bad.mtl\n" + v, "newmtl m\nKd 0.5 0.5 0.5\n", "empty"},
      {"mtllib bad.mtl\nv 0 0 0\nv 1 0 0\nv 2 0 0\nusemtl m\nf 1 2 3\n", "newmtl m\nKd 0.5 0.5 0.5\n", "degenerate"},
  };
  int i = 0;
  for (const auto& c : cases) {
    std::string path;
    if (c.obj.empty()) {
      path = rgtest::tempPath("does_not_exist.obj");
      std::remove(path.c_str());
    } else {
      writeFile("bad.mtl", c.mtl);
      path = writeFile("bad" + std::to_string(i) + ".obj", c.obj);
    }
    CliRun r = run("solve " + path + " --quiet --out ''");
    EXPECT_EQ(r.code, c.obj.empty() ? 2 : 1) << "case " << i << ": " << r.out;  // a missing file is I/O
    EXPECT_NE(r.out.find("error"), std::string::npos) << "case " << i << ": " << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << "case " << i << ": " << r.out;
    ++i;
  }
  // Bad option values are refused by the parser: bad input, status 1.
  CliRun r = run("solve " RG_DATA_DIR "/cornell_box.obj --eps -1");
  EXPECT_EQ(r.code, 1) << r.out;
}

// A solve whose links and elements would pass --memory-limit stops with an I/O error (exit 2)
// that names the limit and how far it got, and writes nothing; the default limit (three
// quarters of the machine's memory) solves the same scene. The Cornell box's refinement holds
// about 40 k links (32 bytes) and 1 k elements (248 bytes): about 1.5 MiB, so 1 MiB stops it.
TEST(Cli, MemoryLimitStopsTheSolveCleanly) {
  std::string out = rgtest::tempPath("memory_limit.vtp");
  std::remove(out.c_str());
  CliRun r = run("solve " RG_DATA_DIR "/cornell_box.obj --quiet --memory-limit 0.0009765625 --out " + out);
  EXPECT_EQ(r.code, 2) << r.out;
  for (const char* part : {"I/O error", "memory limit of 0.000977 GiB", "links", "elements", "raise --eps"})
    EXPECT_NE(r.out.find(part), std::string::npos) << part << " not in: " << r.out;
  EXPECT_FALSE(std::ifstream(out).good());
  r = run("solve " RG_DATA_DIR "/cornell_box.obj --quiet --out " + out);
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(Cli, RendersTheCornellBox) {
  std::string exr = rgtest::tempPath("cornell_render.exr");
  std::string png = rgtest::tempPath("cornell_render.png");
  std::string stats = rgtest::tempPath("cornell_render.json");
  std::remove(exr.c_str());
  std::remove(png.c_str());
  CliRun r = run("render " RG_DATA_DIR "/cornell_box.obj --quiet --size 32 24 --spp 4 --out " + exr +
                 " --stats " + stats);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Mrays/s"), std::string::npos) << r.out;
  nlohmann::json j = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_EQ(j["gather"]["width"].get<int>(), 32);
  EXPECT_EQ(j["gather"]["height"].get<int>(), 24);
  EXPECT_EQ(j["gather"]["rays"]["camera"].get<uint64_t>(), 32u * 24u * 4u);
  EXPECT_GT(j["gather"]["rays"]["shadow"].get<uint64_t>(), 0u);
  EXPECT_GT(j["gather"]["mrays_per_s"].get<double>(), 0.0);
  EXPECT_GT(j["gather"]["mean_std_error"].get<double>(), 0.0);
  EXPECT_GT(j["time_s"]["render"].get<double>(), 0.0);
  auto mean = j["gather"]["mean_radiance"];
  // The Cornell box is warm-white lit (Ke 17:12:4): red > green > blue on average.
  EXPECT_GT(mean[0].get<double>(), mean[1].get<double>());
  EXPECT_GT(mean[1].get<double>(), mean[2].get<double>());
  EXPECT_TRUE(std::ifstream(exr).good());
  EXPECT_TRUE(std::ifstream(png).good());
}

TEST(Cli, RenderBadOptionsFailCleanly) {
  const std::string scene = RG_DATA_DIR "/cornell_box.obj";
  const std::string out = " --quiet --size 8 8 --spp 1 --out " + rgtest::tempPath("bad.exr");
  struct Case { std::string args, expect; };
  std::vector<Case> cases = {
      {"render " + scene + out + " --method E", "method"},
      {"render " + scene + out + " --estimator magic", "estimator"},
      {"render " + scene + out + " --colour rainbow", "colour"},
      {"render " + scene + out + " --camera 0 0 0 0 0 0 0 1 0 40", "camera"},
      {"render " + scene + out + " --camera 0 0 0 0 0 1 0 1 0 180", "field of view"},
      // Inside the tall block, and behind the back wall: only back sides are seen.
      {"render " + scene + out + " --camera 185 80 169 0 0 0 0 1 0 40", "inside an object or behind a wall"},
      {"render " + scene + out + " --camera 278 273 2000 278 273 0 0 1 0 40", "inside an object or behind a wall"},
      {"render " + scene + " --quiet --size 8 8 --out /nonexistent-dir/x.exr", "x.exr"},
  };
  for (const auto& c : cases) {
    CliRun r = run(c.args);
    const bool io = c.args.find("/nonexistent-dir/") != std::string::npos;
    EXPECT_EQ(r.code, io ? 2 : 1) << c.args << "\n" << r.out;  // an unwritable output is I/O
    if (io) EXPECT_NE(r.out.find("I/O error"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
  }
  // A scene without a camera needs --camera.
  writeFile("box.mtl", "newmtl white\nKd 0.5 0.5 0.5\nKe 1 1 1\n");
  std::string obj = writeFile("box.obj", kBoxObj);
  CliRun r = run("render " + obj + out);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no camera"), std::string::npos) << r.out;
  // Parser-level errors (missing --out, bad --size) exit non-zero without a crash.
  for (const std::string& a : {"render " + scene, "render " + scene + " --out x.exr --size 8"}) {
    CliRun p = run(a);
    EXPECT_EQ(p.code, 1) << a << "\n" << p.out;
  }
}

// End to end, solve + gather: the same seed gives byte-identical EXR files with 1 and 2
// threads (each link and each pixel has its own random stream), and another seed does not.
TEST(Cli, RenderIsDeterministicAcrossThreads) {
  auto render = [&](int threads, int seed) {
    std::string exr = rgtest::tempPath("det_" + std::to_string(threads) + "_" + std::to_string(seed) + ".exr");
    CliRun r = run("render " RG_DATA_DIR "/cornell_box.obj --quiet --size 24 16 --spp 4 --hit-samples 2 --png none"
                   " --threads " + std::to_string(threads) + " --seed " + std::to_string(seed) + " --out " + exr);
    EXPECT_EQ(r.code, 0) << r.out;
    std::ifstream f(exr, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  };
  const std::string a = render(1, 5), b = render(2, 5), c = render(2, 6);
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// The solve's outputs too: the same seed gives byte-identical elements, hierarchy and links .vtp
// files with 1 and 2 threads, and another seed different links (their visibility rays).
TEST(Cli, SolveIsDeterministicAcrossThreads) {
  auto slurp = [](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  };
  struct Files { std::string elements, hierarchy, links; };
  auto solve = [&](int threads, int seed) {
    const std::string stem = rgtest::tempPath("detsolve_" + std::to_string(threads) + "_" + std::to_string(seed));
    CliRun r = run("solve " RG_DATA_DIR "/cornell_box.obj --quiet --threads " +
                   std::to_string(threads) + " --seed " + std::to_string(seed) + " --out " + stem +
                   "_el.vtp --solution " + stem + ".vtm");
    EXPECT_EQ(r.code, 0) << r.out;
    return Files{slurp(stem + "_el.vtp"), slurp(stem + "_hierarchy.vtp"), slurp(stem + "_links.vtp")};
  };
  const Files a = solve(1, 5), b = solve(2, 5), c = solve(2, 6);
  ASSERT_GT(a.elements.size(), 1000u);
  ASSERT_GT(a.links.size(), 1000u);
  EXPECT_TRUE(a.elements == b.elements) << "elements .vtp differ between 1 and 2 threads";
  EXPECT_TRUE(a.hierarchy == b.hierarchy) << "hierarchy .vtp differ between 1 and 2 threads";
  EXPECT_TRUE(a.links == b.links) << "links .vtp differ between 1 and 2 threads";
  EXPECT_FALSE(a.links == c.links) << "another seed gave the same links";
}

// SIGINT and SIGTERM stop a long render at its next progress report: a message, no output
// file, and the shell's status for the signal (128 + signal number).
TEST(Cli, SignalAbortsCleanly) {
  for (const char* sig : {"INT", "TERM"}) {
    const std::string exr = rgtest::tempPath(std::string("aborted_") + sig + ".exr");
    std::remove(exr.c_str());
    // 16 x 4096 pixels at 4096 spp take minutes in rows of tiles of a fraction of a second (the
    // gather checks between rows); the signal comes after the solve, during the gather.
    const std::string cmd = std::string("sh -c '") + RG_CLI + " render " RG_DATA_DIR
                            "/cornell_box.obj --size 16 4096 --spp 4096 --out " + exr +
                            " 2>&1 & pid=$!; sleep 1.5; kill -" + sig + " $pid; wait $pid; echo status=$?'";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string out;
    std::array<char, 4096> buf;
    size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
    pclose(p);
    const std::string expect = std::string("status=") + (std::string(sig) == "INT" ? "130" : "143");
    EXPECT_NE(out.find(expect), std::string::npos) << out;
    EXPECT_NE(out.find("aborted"), std::string::npos) << out;
    EXPECT_FALSE(std::ifstream(exr).good()) << sig;
  }
}
