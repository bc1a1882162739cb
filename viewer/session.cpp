#include "viewer/session.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/image/image_io.h"
#include "viewer/window.h"

namespace brt {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Mouse: left drag orbits, right (or shift + left) drag pans, ctrl + left drag turns the
// environment, the wheel dollies. Keys: V the VOTF, A anti-aliasing, P BRT / path
// tracing, S save, B measure the frame's parts, H hide the controls, + and - exposure,
// Q or Esc quit.
struct Hands {
  double last_x = 0, last_y = 0;
  bool dragging = false;
  double scroll = 0;
  bool save = false, measure = false, hide = false;
  bool down[GLFW_KEY_LAST + 1] = {};  // the keys held at the last look, for presses
};

// A key that went down since the last look (ImGui 1.86 names only a few keys).
bool pressed(GLFWwindow* w, Hands& hands, int key) {
  const bool now = glfwGetKey(w, key) == GLFW_PRESS, was = hands.down[key];
  hands.down[key] = now;
  return now && !was;
}

void scroll_callback(GLFWwindow* w, double, double dy) {
  static_cast<Hands*>(glfwGetWindowUserPointer(w))->scroll += dy;
}

bool apply_hands(GLFWwindow* w, Hands& hands, ViewState& state, int height) {
  const ImGuiIO& io = ImGui::GetIO();
  double x, y;
  glfwGetCursorPos(w, &x, &y);
  const bool left = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS,
             right = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  const bool shift =
                 glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS,
             ctrl = glfwGetKey(w, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS ||
                    glfwGetKey(w, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
  if ((left || right) && !io.WantCaptureMouse) {
    if (hands.dragging) {
      const double dx = x - hands.last_x, dy = y - hands.last_y;
      if (left && ctrl)
        state.turn_degrees += 0.5 * dx;
      else if (right || shift)
        pan(state.camera, -dx / height, dy / height);
      else
        orbit(state.camera, -0.3 * dx, 0.3 * dy);
    }
    hands.dragging = true;
  } else {
    hands.dragging = false;
  }
  hands.last_x = x, hands.last_y = y;
  if (hands.scroll != 0 && !io.WantCaptureMouse) dolly(state.camera, std::pow(0.9, hands.scroll));
  hands.scroll = 0;
  if (io.WantCaptureKeyboard) return false;
  if (pressed(w, hands, GLFW_KEY_V)) state.votf = !state.votf;
  if (pressed(w, hands, GLFW_KEY_A)) state.visibility_aa = !state.visibility_aa;
  if (pressed(w, hands, GLFW_KEY_P)) state.mode = state.mode == ViewMode::brt ? ViewMode::path : ViewMode::brt;
  if (pressed(w, hands, GLFW_KEY_S)) hands.save = true;
  if (pressed(w, hands, GLFW_KEY_B)) hands.measure = true;
  if (pressed(w, hands, GLFW_KEY_H)) hands.hide = !hands.hide;
  if (pressed(w, hands, GLFW_KEY_KP_ADD) || pressed(w, hands, GLFW_KEY_EQUAL)) state.exposure *= 1.25;
  if (pressed(w, hands, GLFW_KEY_KP_SUBTRACT) || pressed(w, hands, GLFW_KEY_MINUS)) state.exposure /= 1.25;
  const bool quit = pressed(w, hands, GLFW_KEY_Q);
  return pressed(w, hands, GLFW_KEY_ESCAPE) || quit;
}

// The last measurement of the frame's parts (B), for the frame time it was taken at.
struct Breakdown {
  bool measured = false;
  FrameParts parts;
  double render_seconds = 0;
};

// The overlay's figures: means over the last quarter second, which can be read (a new figure
// every frame cannot), and which let the controls' layer be redrawn four times a second
// rather than every frame (controls_layer.h).
class Readout {
 public:
  void add(double loop_seconds, bool new_frame, const ViewFrame& frame, double present_seconds) {
    ++loops_, seconds_ += loop_seconds, present_ += present_seconds;
    if (new_frame) ++frames_, render_ += frame.render_seconds, relight_ += frame.relight_seconds;
    if (seconds_ < kPeriod && fps > 0) return;
    fps = loops_ / seconds_, present_ms = 1e3 * present_ / loops_;
    if (frames_ > 0) render_ms = 1e3 * render_ / frames_, relight_ms = 1e3 * relight_ / frames_;
    loops_ = frames_ = 0, seconds_ = present_ = render_ = relight_ = 0;
  }
  double fps = 0, render_ms = 0, relight_ms = 0, present_ms = 0;  // as shown

 private:
  static constexpr double kPeriod = 0.25;
  int loops_ = 0, frames_ = 0;
  double seconds_ = 0, present_ = 0, render_ = 0, relight_ = 0;  // summed since last shown
};

void controls(ViewState& state, const ViewFrame& frame, const Readout& shown, const Breakdown& breakdown,
              Hands& hands) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_Once);
  ImGui::SetNextWindowBgAlpha(0.6f);
  ImGui::Begin("brt-view", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::Text("%.1f fps: render %.1f ms, relight %.1f ms, present %.2f ms", shown.fps, shown.render_ms,
              shown.relight_ms, shown.present_ms);
  if (breakdown.measured) {
    const FrameParts& p = breakdown.parts;
    ImGui::Text("camera rays %.1f ms (Embree %.1f), VOTF %.1f ms, shading and the rest %.1f ms",
                1e3 * (p.traversal + p.records), 1e3 * p.traversal, 1e3 * p.votf,
                1e3 * (breakdown.render_seconds - p.traversal - p.records - p.votf));
  }
  if (state.mode == ViewMode::brt && ImGui::Button("measure the frame's parts (B)")) hands.measure = true;
  int mode = state.mode == ViewMode::path ? 1 : 0;
  ImGui::RadioButton("BRT", &mode, 0);
  ImGui::SameLine();
  ImGui::RadioButton("bi-scale path tracing", &mode, 1);
  state.mode = mode == 1 ? ViewMode::path : ViewMode::brt;
  if (state.mode == ViewMode::path) ImGui::Text("%d samples per pixel", frame.spp);
  ImGui::Checkbox("VOTF (V)", &state.votf);
  ImGui::SameLine();
  ImGui::Checkbox("visibility anti-aliasing (A)", &state.visibility_aa);
  float turn = static_cast<float>(state.turn_degrees), stops = static_cast<float>(std::log2(state.exposure));
  if (ImGui::SliderFloat("environment turn", &turn, -180, 180, "%.1f deg")) state.turn_degrees = turn;
  if (ImGui::SliderFloat("exposure (+/-)", &stops, -10, 10, "%.2f stops")) state.exposure = std::exp2(double(stops));
  if (ImGui::Button("save frame (S)")) hands.save = true;
  ImGui::End();
}

// A script event applied to the state; `save` and `quit` are the caller's.
void apply_event(const ViewEvent& e, ViewState& state) {
  using Kind = ViewEvent::Kind;
  switch (e.kind) {
    case Kind::orbit:
      orbit(state.camera, e.a, e.b);
      break;
    case Kind::pan:
      pan(state.camera, e.a, e.b);
      break;
    case Kind::dolly:
      dolly(state.camera, e.a);
      break;
    case Kind::turn:
      state.turn_degrees += e.a;
      break;
    case Kind::votf:
      state.votf = e.on;
      break;
    case Kind::aa:
      state.visibility_aa = e.on;
      break;
    case Kind::mode:
      state.mode = e.on ? ViewMode::path : ViewMode::brt;
      break;
    case Kind::exposure:
      state.exposure = e.a;
      break;
    case Kind::controls:
    case Kind::frames:
    case Kind::save:
    case Kind::quit:
      break;
  }
}

}  // namespace

SessionTimes run_viewer(FrameSource& frames, const ViewerSession& session) {
  ViewState state = session.start;
  const Camera& cam = frames.scene_camera();
  Window window(cam.width, cam.height);
  Hands hands;
  glfwSetWindowUserPointer(window.get(), &hands);
  glfwSetScrollCallback(window.get(), scroll_callback);
  SessionTimes times;
  const auto start = Clock::now();
  ViewFrame frame;
  Readout shown;
  std::size_t next_event = 0;
  int frames_left = 0, saved = 0;
  bool quit = false, retone = false;  // retone: the exposure changed, the frame is shown again
  Breakdown breakdown;
  while (!quit && !glfwWindowShouldClose(window.get())) {
    const auto loop_start = Clock::now();
    const bool more = frames.has_more(state) || !frame.image;
    if (more) {
      frame = frames.render(state);
      if (times.frames == 0 && !(state.exposure > 0)) state.exposure = auto_exposure(*frame.image);
      ++times.frames;
      times.render_seconds += frame.render_seconds + frame.relight_seconds;
      times.build_seconds += frame.build_seconds;
    }
    const auto present_start = Clock::now();
    more ? glfwPollEvents() : glfwWaitEventsTimeout(0.1);
    window.begin_controls();
    if (!hands.hide) controls(state, frame, shown, breakdown, hands);
    ImGui::Render();
    window.show(more || retone ? frame.image : nullptr, state.exposure, ImGui::GetDrawData());
    window.swap();
    retone = false;
    const double present_seconds = seconds_since(present_start);
    if (more) times.present_seconds += present_seconds;
    shown.add(seconds_since(loop_start), more, frame, present_seconds);
    const double exposure_before = state.exposure;
    quit = apply_hands(window.get(), hands, state, cam.height);
    // A script's next event, once the frames it asked for are shown.
    if (frames_left > 0) {
      --frames_left;
    } else if (next_event < session.script.size()) {
      const ViewEvent& e = session.script[next_event++];
      apply_event(e, state);
      if (e.kind == ViewEvent::Kind::frames) frames_left = int(e.a) - 1;
      if (e.kind == ViewEvent::Kind::save)
        frames.save(e.name, state.exposure), fmt::print("brt-view: saved {}.exr\n", e.name);
      if (e.kind == ViewEvent::Kind::quit) quit = true;
      if (e.kind == ViewEvent::Kind::controls) hands.hide = !e.on;
    } else if (session.scripted) {
      quit = true;
    }
    retone = state.exposure != exposure_before;
    if (hands.measure && state.mode == ViewMode::brt) {
      breakdown = {true, frames.measure_parts(), frame.render_seconds};
      hands.measure = false;
    }
    if (hands.save) {
      const std::string name = fmt::format("{}{:03d}", session.save_prefix, saved++);
      frames.save(name, state.exposure);
      fmt::print("brt-view: saved {}.exr\n", name);
      hands.save = false;
    }
  }
  times.seconds = seconds_since(start);
  return times;
}

}  // namespace brt
