// brt-view's camera moves (orbit, pan, dolly) against their geometric invariants, and its
// --script reader against good and bad scripts.
#include <gtest/gtest.h>

#include <cmath>

#include "core/math/constants.h"
#include "core/util/error.h"
#include "tests/support/mesh_files.h"
#include "tests/support/temp_dir.h"
#include "viewer/view_script.h"
#include "viewer/view_state.h"

namespace brt {
namespace {

Camera camera() {
  Camera c;
  c.eye = {1, 2, 4}, c.look_at = {0.5, 0.25, -1}, c.up = {0, 1, 0}, c.fov_degrees = 40;
  return c;
}

double degrees_between(Vec3 a, Vec3 b) { return angle_between(normalized(a), normalized(b)) * 180 / kPi; }

void expect_near(Vec3 a, Vec3 b, double tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

TEST(ViewState, OrbitKeepsTheDistanceAndTurnsByTheAskedAngles) {
  Camera c = camera();
  const Vec3 before = c.eye - c.look_at;
  orbit(c, 90, 0);
  const Vec3 after = c.eye - c.look_at;
  EXPECT_NEAR(length(after), length(before), 1e-12);
  EXPECT_NEAR(after.y, before.y, 1e-12);  // a yaw about +y keeps the height
  // The horizontal parts turn by 90 degrees; counter-clockwise seen from above.
  const Vec3 h0{before.x, 0, before.z}, h1{after.x, 0, after.z};
  EXPECT_NEAR(degrees_between(h0, h1), 90, 1e-9);
  EXPECT_GT(cross(h0, h1).y, 0);
  // Pitch up by 10 degrees: 10 degrees nearer the up axis, look_at unchanged.
  const double from_up = degrees_between(after, c.up);
  orbit(c, 0, 10);
  EXPECT_NEAR(degrees_between(c.eye - c.look_at, c.up), from_up - 10, 1e-9);
  EXPECT_NEAR(length(c.eye - c.look_at), length(before), 1e-12);
  expect_near(c.look_at, camera().look_at, 0);
  // Four quarter turns come back.
  Camera round = camera();
  for (int i = 0; i < 4; ++i) orbit(round, 90, 0);
  expect_near(round.eye, camera().eye, 1e-12);
}

TEST(ViewState, PitchStopsShortOfThePoles) {
  Camera c = camera();
  orbit(c, 0, 500);
  EXPECT_NEAR(degrees_between(c.eye - c.look_at, c.up), 1, 1e-9);
  orbit(c, 0, -500);
  EXPECT_NEAR(degrees_between(c.eye - c.look_at, c.up), 179, 1e-9);
  EXPECT_NEAR(length(c.eye - c.look_at), length(camera().eye - camera().look_at), 1e-12);
}

TEST(ViewState, PanMovesEyeAndLookAtTogetherAcrossTheView) {
  Camera c = camera();
  const Vec3 view = c.look_at - c.eye;
  pan(c, 0.25, -0.5);
  const Vec3 moved = c.look_at - camera().look_at;
  expect_near(c.eye - camera().eye, moved, 1e-12);  // the view direction is kept
  EXPECT_NEAR(dot(moved, view), 0, 1e-12);          // across the view, not along it
  // By the fractions of the image height at the look_at distance: sqrt(0.25² + 0.5²) of it.
  const double height = 2 * length(view) * std::tan(20 * kPi / 180);
  EXPECT_NEAR(length(moved), std::sqrt(0.25 * 0.25 + 0.25) * height, 1e-12);
  EXPECT_LT(moved.y, 0);  // dy < 0: down
}

TEST(ViewState, DollyScalesTheDistanceAlongTheView) {
  Camera c = camera();
  const Vec3 before = c.eye - c.look_at;
  dolly(c, 0.5);
  expect_near(c.eye - c.look_at, 0.5 * before, 1e-12);
  ViewState a, b;
  a.camera = camera(), b.camera = c;
  EXPECT_FALSE(a.same_image(b));
  b.camera = camera();
  b.exposure = 4;  // the display's, not the image's
  EXPECT_TRUE(a.same_image(b));
}

TEST(ViewScript, ReadsEveryEvent) {
  test::TempDir dir;
  test::write_text(dir.path("s.txt"),
                   "# a session\n\norbit 30 -5\npan 0.1 0.2  # right and up\ndolly 0.8\nturn 45\nvotf off\naa on\n"
                   "mode path\nexposure 2\nframes 4\nsave out/a\nquit\ncontrols off\n");
  const std::vector<ViewEvent> e = read_view_script(dir.path("s.txt"));
  ASSERT_EQ(e.size(), 12u);
  using K = ViewEvent::Kind;
  EXPECT_EQ(e[0].kind, K::orbit);
  EXPECT_EQ(e[0].a, 30);
  EXPECT_EQ(e[0].b, -5);
  EXPECT_EQ(e[0].line, 3);
  EXPECT_EQ(e[1].b, 0.2);
  EXPECT_EQ(e[2].a, 0.8);
  EXPECT_EQ(e[3].a, 45);
  EXPECT_FALSE(e[4].on);
  EXPECT_TRUE(e[5].on);
  EXPECT_TRUE(e[6].on);  // path
  EXPECT_EQ(e[8].a, 4);
  EXPECT_EQ(e[9].name, "out/a");
  EXPECT_EQ(e[10].kind, K::quit);
  EXPECT_EQ(e[11].kind, K::controls);
  EXPECT_FALSE(e[11].on);
}

std::string error_of(const std::string& script) {
  test::TempDir dir;
  test::write_text(dir.path("s.txt"), script);
  try {
    read_view_script(dir.path("s.txt"));
  } catch (const Error& e) {
    const std::string m = e.what();
    return m.substr(m.find("s.txt"));
  }
  return "no error";
}

TEST(ViewScript, BadLinesAreRefusedNamingTheLineAndTheExpectation) {
  EXPECT_EQ(error_of("orbit 1 2\nspin 3\n"),
            "s.txt:2: unknown event 'spin' (expected one of aa, controls, dolly, exposure, frames, mode, orbit, pan, "
            "quit, save, turn, votf)");
  EXPECT_EQ(error_of("orbit 1\n"), "s.txt:1: 'orbit' expects yaw and pitch degrees");
  EXPECT_EQ(error_of("orbit 1 x\n"), "s.txt:1: 'orbit' expects yaw and pitch degrees");
  EXPECT_EQ(error_of("turn nan\n"), "s.txt:1: 'turn' expects the environment's turn in degrees");
  EXPECT_EQ(error_of("dolly -1\n"), "s.txt:1: 'dolly' expects a factor > 0 of the distance to look_at");
  EXPECT_EQ(error_of("frames 0\n"), "s.txt:1: 'frames' expects a whole number of frames >= 1");
  EXPECT_EQ(error_of("frames 2.5\n"), "s.txt:1: 'frames' expects a whole number of frames >= 1");
  EXPECT_EQ(error_of("votf maybe\n"), "s.txt:1: 'votf' expects on or off");
  EXPECT_EQ(error_of("save\n"), "s.txt:1: 'save' expects a file name without extension");
  EXPECT_EQ(error_of("quit now\n"), "s.txt:1: 'quit' expects nothing; 'now' is one word too many");
  EXPECT_NE(error_of("").find("no error"), std::string::npos);
}

}  // namespace
}  // namespace brt
