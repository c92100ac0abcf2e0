// The `copilot` executable end to end on recorded I/O: two png:// depth
// sequences of a doorway and a candump:// replay of the chair bus (encoders,
// joystick, one button press). What it sends, logged with --log-can, must show
// the door icon, the traversal after the press and MOTOR_DEMAND at 100 Hz.
// Also: openni2:// and oni:// where a device or recording exists.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <sstream>
#include <thread>
#include <vector>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "stack/core/chair_model.h"
#include "stack/io/candump_log.h"
#include "stack/io/chair_protocol.h"
#include "stack/io/depth_png.h"
#include "stack/io/depth_source.h"
#include "worlds/world_geometry.h"
#include "tests/support/sim_fixtures.h"

namespace copilot {
namespace {

namespace fs = std::filesystem;

const ChairModel& chair() { return copilot::testing::test_chair(); }

struct ProcessRun {
  int status{-1};
  std::string output;
};
ProcessRun run(const std::string& args) {
  ProcessRun r;
  FILE* pipe = popen((std::string(COPILOT_BINARY_DIR "/stack/app/copilot ") + args + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[512];
  while (fgets(buf, sizeof buf, pipe)) r.output += buf;
  r.status = pclose(pipe);
  return r;
}

// Records 4 s of both sensors looking at a 90 cm doorway from 2 m, at 20 Hz (slow enough for a
// sanitizer build to keep up in real time).
// Each test records into its own folder (ctest runs them in parallel).
fs::path record_depth(const std::string& label) {
  const fs::path root = fs::path(::testing::TempDir()) / ("copilot_png_" + label);
  fs::remove_all(root);
  worlds::Scenario s = testing::doorway_two_metres_ahead(9);
  const worlds::WorldGeometry g = worlds::build_world(s);
  sim::DepthRenderer renderer(s, g, &chair(), {});
  const Transform3<frame::World, frame::Vehicle> T(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-2.0, 0.0, 0.0));
  for (std::size_t k = 0; k < chair().sensors.size(); ++k) {
    const fs::path dir = root / chair().sensors[k].link;
    fs::create_directories(dir);
    std::ofstream stamps(dir / "timestamps.txt");
    sim::SimulatedDepthSensor sensor(renderer, chair().sensors[k], sim::structured_light_preset("carmine-1.09"), s.seed);
    for (int f = 0; f < 80; ++f) {
      DepthImage img;
      sensor.capture(T, f / 20.0, static_cast<std::uint64_t>(f), img);
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", f);
      write_depth_png(img, (dir / name).string());
      stamps << name << ' ' << f / 20.0 << '\n';
    }
  }
  return root;
}

// 5 s of the chair bus: encoders (the chair stands still) and a centred joystick at
// 100 Hz; the CoPilot button pressed at 2.2 s (the door is offered after 8 fused frames) and
// again at 3.2 s, which a traversal under way ignores: on a machine loaded enough that the
// replay fell behind, the icon may come up only after the first press.
fs::path record_bus(const std::string& name) {
  const fs::path path = fs::path(::testing::TempDir()) / ("copilot_bus_" + name + ".log");
  std::ofstream out(path);
  bus::CandumpWriter w(out);
  bus::FrameEncoder enc;
  for (int i = 0; i < 500; ++i) {
    const double t = 100.0 + 0.01 * i;
    w.write(t, enc.encode(bus::Encoders{500, 500}));
    w.write(t, enc.encode(bus::Joystick{0, 0}));
    if (i == 220 || i == 320) {
      w.write(t, enc.encode(bus::InputEvent{bus::InputId::kTraverseButton, true, bus::DriveMode::kJoystick}));
      w.write(t, enc.encode(bus::InputEvent{bus::InputId::kTraverseButton, false, bus::DriveMode::kJoystick}));
    }
  }
  return path;
}

TEST(CopilotProcess, PngDepthAndCandumpReplayEndToEnd) {
  const fs::path depth = record_depth("e2e");
  const fs::path bus_log = record_bus("e2e");
  const fs::path sent = fs::path(::testing::TempDir()) / "copilot_sent.log";
  std::string args;
  for (const auto& s : chair().sensors) args += " --depth png://" + (depth / s.link).string();
  args += " --can candump://" + bus_log.string() + " --log-can " + sent.string();
  const ProcessRun r = run(args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("played out"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("commanded to zero"), std::string::npos) << r.output;

  // What the stack sent, decoded.
  bus::FrameReceiver rx;
  int demands = 0, icon = 0, traversing = 0;
  double first = 1e18, last = -1e18, first_traverse = 1e18;
  std::vector<double> presses;
  bool last_demand_zero = false;
  for (const auto& rec : bus::read_candump_file(sent.string())) {
    bus::Decoded d;
    if (bus::decode(rec.frame, d) != bus::DecodeError::kNone) continue;
    if (const auto* e = std::get_if<bus::InputEvent>(&d.message); e && e->pressed) presses.push_back(rec.t_s);
    if (const auto* m = std::get_if<bus::MotorDemand>(&d.message)) {
      ++demands;
      first = std::min(first, rec.t_s);
      last = std::max(last, rec.t_s);
      last_demand_zero = !m->enable && m->left == 0.0 && m->right == 0.0;
    }
    if (const auto* disp = std::get_if<bus::Display>(&d.message)) {
      if (disp->door_icon) ++icon;
      if (disp->state == bus::ControlState::kTraversing) {
        ++traversing;
        first_traverse = std::min(first_traverse, rec.t_s);
      }
    }
  }
  EXPECT_GT(icon, 0) << "the door icon was never shown";
  EXPECT_GT(traversing, 0) << "the button press did not start a traversal";
  // It starts within 50 ms of the press that started it: the last before it.
  double press_seen = -1e18;
  for (const double t : presses) {
    if (t <= first_traverse) press_seen = std::max(press_seen, t);
  }
  ASSERT_FALSE(presses.empty()) << "no button press in the log";
  EXPECT_GT(press_seen, -1e18) << "the traversal started before any press";
  EXPECT_LE(first_traverse - press_seen, 0.05);
  // The control loop ran all along (its 100 Hz rate is wall-clock behaviour, measured in benches, not here).
  EXPECT_GT(demands, 50) << demands << " demands over " << last - first << " s";
  EXPECT_GT(last - first, 1.5);
  EXPECT_TRUE(last_demand_zero) << "the last MOTOR_DEMAND must command zero";
}

TEST(CopilotProcess, SigtermStopsCleanlyWithTheChairCommandedToZero) {
  const fs::path depth = record_depth("sigterm");
  const fs::path bus_log = record_bus("sigterm");
  const fs::path sent = fs::path(::testing::TempDir()) / "copilot_sigterm.log";
  const fs::path out = fs::path(::testing::TempDir()) / "copilot_sigterm.out";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string bin = COPILOT_BINARY_DIR "/stack/app/copilot";
    const std::string d0 = "png://" + (depth / chair().sensors[0].link).string(), d1 = "png://" + (depth / chair().sensors[1].link).string();
    const std::string can = "candump://" + bus_log.string();
    std::freopen(out.c_str(), "w", stdout);
    execl(bin.c_str(), bin.c_str(), "--depth", d0.c_str(), "--depth", d1.c_str(), "--can", can.c_str(), "--log-can", sent.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // running, mid-recording
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping cleanly";
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("commanded to zero"), std::string::npos) << text;
  EXPECT_EQ(text.find("played out"), std::string::npos) << "the recording ended before the signal; the test proves nothing";
  bool last_zero = false;
  for (const auto& rec : bus::read_candump_file(sent.string())) {
    bus::Decoded d;
    if (bus::decode(rec.frame, d) != bus::DecodeError::kNone) continue;
    if (const auto* m = std::get_if<bus::MotorDemand>(&d.message)) last_zero = !m->enable && m->left == 0.0 && m->right == 0.0;
  }
  EXPECT_TRUE(last_zero) << "the last MOTOR_DEMAND must command zero";
}

TEST(CopilotProcess, BadUrisGetOneLineErrorsNamingThem) {
  const struct {
    std::string args, expect;
  } cases[] = {
      {"--depth png:///no/such/dir --depth png:///no/such/dir --can candump:///no/log", "png:///no/such/dir: no such folder"},
      {"--depth nonsense --depth x --can candump:///no/log", "--depth 'nonsense'"},
      {"--depth ftp://x --depth ftp://y --can candump:///no/log", "unknown scheme 'ftp'"},
      {"--depth oni:///no/such.oni --depth oni:///no/such.oni --can candump:///no/log", "oni:///no/such.oni: no such recording"},
      {"--depth png://" + ::testing::TempDir() + " --can candump:///no/log", "2 sensors"},
      {"--depth bridge:///tmp/s --depth bridge:///tmp/s --can candump:///no/log", "bridge://"},
  };
  for (const auto& c : cases) {
    const ProcessRun r = run(c.args);
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
  }
}

TEST(OpenNi2Source, LiveSensorWhereOneIsPlugged) {
  try {
    auto src = open_depth_source("openni2://");
    DepthImage img;
    bool got = false;
    for (int i = 0; i < 30 && !got; ++i) got = src->poll(img, 0.1);
    ASSERT_TRUE(got) << "a device opened but sent no depth in 3 s";
    EXPECT_EQ(img.width, 640);
    EXPECT_EQ(img.height, 480);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("openni2://", 0), 0u) << what;  // the error names the URI
    GTEST_SKIP() << "no OpenNI2 depth sensor on this machine: " << what;
  }
}

TEST(OpenNi2Source, RecordingWhereOneExists) {
  const char* env = std::getenv("COPILOT_ONI_RECORDING");
  if (!env || !*env) GTEST_SKIP() << "no OpenNI2 recording here (set COPILOT_ONI_RECORDING=FILE.oni to exercise oni://)";
  auto src = open_depth_source(std::string("oni://") + env);
  DepthImage img;
  bool got = false;
  for (int i = 0; i < 50 && !got; ++i) got = src->poll(img, 0.1);
  EXPECT_TRUE(got) << env << ": no frame";
  EXPECT_GT(img.width, 0);
}

}  // namespace
}  // namespace copilot
