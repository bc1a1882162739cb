#include "viewer/window.h"

#define GLFW_INCLUDE_NONE
#define GL_GLEXT_PROTOTYPES  // libOpenGL exports the core functions: no loader needed for the few used here
#include <GL/glcorearb.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "core/image/image.h"
#include "core/image/image_io.h"
#include "core/util/error.h"
#include "viewer/controls_layer.h"

namespace brt {
namespace {

std::string glfw_message() {
  const char* text = nullptr;
  glfwGetError(&text);
  return text ? text : "no reason given";
}

}  // namespace

Window::Window(int width, int height) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((!display || !*display) && (!wayland || !*wayland))
    throw Error("no display: DISPLAY is not set (run brt-view on a desktop, over ssh -X, or under xvfb-run)");
  if (!glfwInit()) throw Error(fmt::format("cannot open the display '{}': {}", display ? display : "", glfw_message()));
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
  controls_ = std::make_unique<ControlsLayer>();
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glGenFramebuffers(1, &framebuffer_);
}

Window::~Window() {
  glDeleteFramebuffers(1, &framebuffer_);
  glDeleteTextures(1, &texture_);
  controls_.reset();  // while the context is there
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void Window::begin_controls() const {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void Window::tone_map(const Image& image, double exposure) {
  if (lut_exposure_ != exposure) {  // v in [0, 1] in 4096 steps: within one 8-bit level of the PNG's bytes
    for (int i = 0; i < kLut; ++i)
      lut_[i] = static_cast<unsigned char>(std::lround(255.0f * linear_to_srgb(float(i) / (kLut - 1))));
    lut_exposure_ = exposure;
  }
  frame_.resize(std::size_t(image.width) * image.height * 4);
  const float scale = static_cast<float>(exposure) * (kLut - 1);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::size_t p = std::size_t(y) * image.width + x;
      for (int c = 0; c < 3; ++c) {
        const float v = image.rgb[3 * p + c] * scale;  // NaN fails both tests: black
        frame_[4 * p + 2 - c] = lut_[v > 0 ? (v < kLut - 1 ? int(v + 0.5f) : kLut - 1) : 0];
      }
      frame_[4 * p + 3] = 255;
    }
  if (width_ != image.width || height_ != image.height) {
    // Unsized GL_RGBA with BGRA bytes: Mesa stores the texture as BGRA, the window's own
    // layout, so the blit below is a copy of rows (llvmpipe: 0.14 ms instead of 1.1 ms).
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, image.width, image.height, 0, GL_BGRA, GL_UNSIGNED_BYTE, nullptr);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
    glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    width_ = image.width, height_ = image.height;
  }
}

void Window::upload(bool with_controls) {
  const unsigned char* bytes = frame_.data();
  if (with_controls) {
    bytes_ = frame_;
    controls_->lay_over(bytes_.data(), width_);
    bytes = bytes_.data();
  }
  in_texture_ = with_controls;
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, GL_BGRA, GL_UNSIGNED_BYTE, bytes);
}

void Window::show(const Image* image, double exposure, ImDrawData* controls) {
  if (image) tone_map(*image, exposure);
  int w, h;
  glfwGetFramebufferSize(window_, &w, &h);
  // The layer lies in the frame's pixels while the window has the frame's size; a resized
  // (scaled) window gets the controls drawn into it instead.
  const bool layered = w == width_ && h == height_;
  const bool controls_changed = layered ? controls_->draw(controls, w, h) : (controls_->forget(), in_texture_);
  if (image || controls_changed) upload(layered);
  // Texture row 0 (the image's top row) to the window's top: the rows of both lie top
  // first in memory, so this flip in GL's coordinates is a copy.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glViewport(0, 0, w, h);
  glBlitFramebuffer(0, 0, width_, height_, 0, h, w, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  if (!layered) ImGui_ImplOpenGL3_RenderDrawData(controls);
}

std::vector<unsigned char> Window::read_back() const {
  int w, h;
  glfwGetFramebufferSize(window_, &w, &h);
  std::vector<unsigned char> bottom_up(std::size_t(w) * h * 3), rgb(bottom_up.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  for (int y = 0; y < h; ++y)
    std::memcpy(rgb.data() + std::size_t(y) * w * 3, bottom_up.data() + std::size_t(h - 1 - y) * w * 3, std::size_t(w) * 3);
  return rgb;
}

void Window::swap() const { glfwSwapBuffers(window_); }

}  // namespace brt
