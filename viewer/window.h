#pragma once
// brt-view's window: GLFW with an OpenGL 3.3 context and Dear ImGui, showing a frame with
// the controls over it.
//
// With software OpenGL (Mesa's llvmpipe, the headless case and many remote desktops) the
// present costs what the CPU spends on it, on the cores BRT renders on. So the frame goes
// to the window as a plain copy (a texture in the window's own pixel layout: no shader, no
// conversion), and ImGui draws the controls into a layer of their own only when they
// change; the CPU lays that layer over the frame as it converts it (controls_layer.h).
#include <memory>
#include <vector>

struct GLFWwindow;
struct ImDrawData;

namespace brt {

struct Image;
class ControlsLayer;

class Window {
 public:
  // Throws brt::Error when there is no display or no OpenGL 3.3, naming what failed.
  Window(int width, int height);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* get() const { return window_; }
  // Starts ImGui's frame: the controls are built between this and show().
  void begin_controls() const;
  // Draws into the back buffer: `image` (a new frame or a new exposure; null: the last one
  // again) as the PNG preview shows it (exposure, clamp, sRGB), and `controls` over it.
  void show(const Image* image, double exposure, ImDrawData* controls);
  // The back buffer as show() left it: RGB bytes, top row first (for tests).
  std::vector<unsigned char> read_back() const;
  void swap() const;

 private:
  void tone_map(const Image& image, double exposure);
  void upload(bool with_controls);

  static constexpr int kLut = 4096;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<ControlsLayer> controls_;
  unsigned texture_ = 0, framebuffer_ = 0;
  int width_ = 0, height_ = 0;       // the frame's, and its texture's, size
  std::vector<unsigned char> frame_;  // the last frame tone-mapped, BGRA, top row first
  std::vector<unsigned char> bytes_;  // what the texture holds: frame_ with the controls over it
  bool in_texture_ = false;           // the controls are in the texture (not drawn into the window)
  unsigned char lut_[kLut] = {};
  double lut_exposure_ = -1;
};

}  // namespace brt
