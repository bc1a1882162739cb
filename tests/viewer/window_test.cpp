// brt-view's window, run under Xvfb (Mesa's software OpenGL): the frame as the PNG preview
// shows it with its top row at the top, and the controls laid over it by the CPU equal to
// ImGui drawing them into the window, through every change of frame and controls.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>
#include <cstdlib>

#include "core/image/image.h"
#include "core/image/image_io.h"
#include "viewer/window.h"

namespace brt {
namespace {

constexpr int kWidth = 320, kHeight = 240;

// The window's picture at 1 / scale of its size: every 2 x 2 square of the window has a colour
// of its own (red across, green down, blue a checker), so a half-size frame scaled up by
// two is pixel for pixel the full-size one.
Image blocks(int scale) {
  Image image(kWidth / scale, kHeight / scale);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const int bx = x * scale / 2, by = y * scale / 2;
      float* p = &image.rgb[image.index(x, y)];
      p[0] = (bx + 0.5f) / (kWidth / 2), p[1] = (by + 0.5f) / (kHeight / 2), p[2] = (bx + by) % 2 ? 0.8f : 0.05f;
    }
  return image;
}

// ImGui's next frame: a panel like brt-view's, or nothing.
ImDrawData* controls(const Window& window, const char* text) {
  window.begin_controls();
  if (text) {
    ImGui::SetNextWindowPos(ImVec2(8, 8));
    ImGui::SetNextWindowBgAlpha(0.6f);
    ImGui::Begin("brt-view", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    ImGui::Text("%s", text);
    static bool on = true;
    ImGui::Checkbox("VOTF (V)", &on);
    static float turn = 30;
    ImGui::SliderFloat("environment turn", &turn, -180, 180, "%.1f deg");
    ImGui::End();
  }
  ImGui::Render();
  return ImGui::GetDrawData();
}

// A panel's draw data once ImGui has sized it (an auto-resized window shows on its second frame).
ImDrawData* settled_controls(const Window& window, const char* text) {
  for (int i = 0; i < 2; ++i) controls(window, text);
  return controls(window, text);
}

int most_difference(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  int most = 0;
  for (std::size_t i = 0; i < a.size(); ++i) most = std::max(most, std::abs(int(a[i]) - int(b[i])));
  return most;
}

int pixels_differing(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.size(); i += 3) n += a[i] != b[i] || a[i + 1] != b[i + 1] || a[i + 2] != b[i + 2];
  return n;
}

TEST(ViewerWindow, ShowsTheFrameAsThePngPreviewTopRowAtTheTop) {
  Window window(kWidth, kHeight);
  const Image frame = blocks(1);
  for (const double exposure : {1.0, 0.5}) {
    window.show(&frame, exposure, controls(window, nullptr));
    const std::vector<unsigned char> shown = window.read_back();
    ASSERT_EQ(shown.size(), frame.rgb.size());
    int most = 0;
    for (std::size_t i = 0; i < shown.size(); ++i) {
      const long expected = std::lround(255 * linear_to_srgb(std::min(1.0f, float(exposure * frame.rgb[i]))));
      most = std::max(most, int(std::abs(shown[i] - expected)));
    }
    EXPECT_LE(most, 1) << "exposure " << exposure;  // the tone map's table has 4096 steps
    window.swap();
  }
}

// The window at the frame's size lays the controls over the frame's bytes; a window showing
// a frame of half its size (scaled up, pixel for pixel the same picture) has ImGui draw them
// into it. The two must agree.
TEST(ViewerWindow, ControlsLaidOverTheFrameEqualImGuiDrawingThemIntoTheWindow) {
  Window window(kWidth, kHeight);
  const Image full = blocks(1), half = blocks(2);
  window.show(&full, 1, controls(window, nullptr));
  const std::vector<unsigned char> bare = window.read_back();
  ImDrawData* panel = settled_controls(window, "40.0 fps: render 23.0 ms, present 1.70 ms");
  window.show(&full, 1, panel);
  const std::vector<unsigned char> laid = window.read_back();
  window.show(&half, 1, panel);
  const std::vector<unsigned char> drawn = window.read_back();
  EXPECT_GT(pixels_differing(laid, bare), 10000) << "the controls are not in the window";
  // One "over" per pixel against one per triangle: each rounds to 8 bits on its own.
  EXPECT_LE(most_difference(laid, drawn), 1);
}

// Controls that change while the frame stays are laid over the same frame again; unchanged
// controls leave the window as it was; hidden controls leave the bare frame.
TEST(ViewerWindow, ControlsChangingOverAStillFrameAreShownAsTheyAre) {
  Window window(kWidth, kHeight);
  const Image full = blocks(1);
  window.show(&full, 1, controls(window, nullptr));
  const std::vector<unsigned char> bare = window.read_back();
  window.show(&full, 1, settled_controls(window, "first"));
  const std::vector<unsigned char> first = window.read_back();
  window.show(nullptr, 1, settled_controls(window, "second, longer"));
  const std::vector<unsigned char> second = window.read_back();
  EXPECT_GT(pixels_differing(first, second), 100);
  window.show(nullptr, 1, settled_controls(window, "first"));
  EXPECT_EQ(window.read_back(), first);
  window.show(nullptr, 1, controls(window, "first"));  // unchanged: the layer is not drawn again
  EXPECT_EQ(window.read_back(), first);
  window.show(nullptr, 1, controls(window, nullptr));
  EXPECT_EQ(window.read_back(), bare);
}

}  // namespace
}  // namespace brt
