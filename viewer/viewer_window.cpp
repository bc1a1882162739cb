#include "viewer/viewer_window.h"

#define GLFW_INCLUDE_NONE
#define GL_GLEXT_PROTOTYPES  // libOpenGL exports the core functions: no loader needed for the few used here
#include <GL/glcorearb.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>

#include "core/image/image_io.h"
#include "core/util/error.h"

namespace brt {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string glfw_message() {
  const char* text = nullptr;
  glfwGetError(&text);
  return text ? text : "no reason given";
}

// The window, its GL context and ImGui, released in reverse order.
class Window {
 public:
  Window(int width, int height) {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland))
      throw Error("no display: DISPLAY is not set (run brt-view on a desktop, over ssh -X, or under xvfb-run)");
    if (!glfwInit())
      throw Error(fmt::format("cannot open the display '{}': {}", display ? display : "", glfw_message()));
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    window_ = glfwCreateWindow(width, height, "brt-view", nullptr, nullptr);
    if (!window_) {
      const std::string why = glfw_message();
      glfwTerminate();
      throw Error("cannot open an OpenGL 3.3 window: " + why);
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(0);  // frames as fast as they render: the overlay's fps is BRT's
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's folder
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init("#version 330");
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glGenFramebuffers(1, &framebuffer_);
  }
  ~Window() {
    glDeleteFramebuffers(1, &framebuffer_);
    glDeleteTextures(1, &texture_);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* get() const { return window_; }
  // The frame as the PNG preview shows it (exposure, clamp, sRGB), into the texture.
  void upload(const Image& image, double exposure) {
    if (lut_exposure_ != exposure) {  // v in [0, 1] in 4096 steps: within one 8-bit level of the PNG's bytes
      for (int i = 0; i < kLut; ++i)
        lut_[i] = static_cast<unsigned char>(std::lround(255.0f * linear_to_srgb(float(i) / (kLut - 1))));
      lut_exposure_ = exposure;
    }
    bytes_.resize(std::size_t(image.width) * image.height * 4);
    const float scale = static_cast<float>(exposure) * (kLut - 1);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const std::size_t p = std::size_t(y) * image.width + x;
        for (int c = 0; c < 3; ++c) {
          const float v = image.rgb[3 * p + c] * scale;  // NaN fails both tests: black
          bytes_[4 * p + c] = lut_[v > 0 ? (v < kLut - 1 ? int(v + 0.5f) : kLut - 1) : 0];
        }
        bytes_[4 * p + 3] = 255;
      }
    glBindTexture(GL_TEXTURE_2D, texture_);
    if (width_ != image.width || height_ != image.height) {
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, bytes_.data());
      glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
      glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
      glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
      width_ = image.width, height_ = image.height;
    } else {
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE, bytes_.data());
    }
  }
  // The frame copied over the whole window (a blit: no blending, no shader), image row 0
  // at the top.
  void draw_frame(int width, int height) const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, width_, height_, 0, height, width, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  }

 private:
  static constexpr int kLut = 4096;
  GLFWwindow* window_ = nullptr;
  GLuint texture_ = 0, framebuffer_ = 0;
  int width_ = 0, height_ = 0;
  std::vector<unsigned char> bytes_;
  unsigned char lut_[kLut] = {};
  double lut_exposure_ = -1;
};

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

void controls(ViewState& state, const ViewFrame& frame, double fps, double present_ms, const Breakdown& breakdown,
              Hands& hands) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_Once);
  ImGui::SetNextWindowBgAlpha(0.6f);
  ImGui::Begin("brt-view", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::Text("%.1f fps: render %.1f ms, relight %.1f ms, present %.2f ms", fps, 1e3 * frame.render_seconds,
              1e3 * frame.relight_seconds, present_ms);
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
  double present_ms = 0, fps = 0;
  std::size_t next_event = 0;
  int frames_left = 0, saved = 0;
  bool quit = false;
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
    if (more) window.upload(*frame.image, state.exposure);
    more ? glfwPollEvents() : glfwWaitEventsTimeout(0.1);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (!hands.hide) controls(state, frame, fps, present_ms, breakdown, hands);
    ImGui::Render();
    int w, h;
    glfwGetFramebufferSize(window.get(), &w, &h);
    glViewport(0, 0, w, h);
    window.draw_frame(w, h);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glfwSwapBuffers(window.get());
    present_ms = 1e3 * seconds_since(present_start);
    if (more) times.present_seconds += present_ms / 1e3;
    fps = 1 / std::max(1e-9, seconds_since(loop_start));
    const double exposure_before = state.exposure;
    quit = apply_hands(window.get(), hands, state, cam.height);
    if (state.exposure != exposure_before) window.upload(*frame.image, state.exposure);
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
      if (e.kind == ViewEvent::Kind::exposure) window.upload(*frame.image, state.exposure);
    } else if (session.scripted) {
      quit = true;
    }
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
