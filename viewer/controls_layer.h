#pragma once
// The viewer's controls drawn by ImGui into a layer of their own, only when they change, and
// laid over a frame by the CPU. With software OpenGL, drawing ImGui into the window every
// frame cost about 1.2 ms, over half the present's 2 ms budget; the layer's upkeep (the draw
// data compared every frame, the layer redrawn four times a second) averaged 0.3 ms.
#include <vector>

struct ImDrawData;

namespace brt {

class ControlsLayer {
 public:
  ControlsLayer() = default;
  ~ControlsLayer();  // needs the GL context current
  ControlsLayer(const ControlsLayer&) = delete;
  ControlsLayer& operator=(const ControlsLayer&) = delete;

  // Draws `data` (for a width x height framebuffer) into the layer, if it differs from what
  // the layer holds. True when it did: the frame needs the layer laid over it again.
  bool draw(ImDrawData* data, int width, int height);
  // Makes the next draw() draw even unchanged data (the layer was not used meanwhile).
  void forget() { drawn_.clear(); }
  // Lays the layer over `bgra` (width x height BGRA bytes, top row first; the size draw() had).
  void lay_over(unsigned char* bgra, int width) const;

 private:
  unsigned texture_ = 0, framebuffer_ = 0;
  int width_ = 0, height_ = 0;
  std::vector<unsigned char> drawn_, next_;  // draw data serialized: what the layer holds, and the next
  int x0_ = 0, y0_ = 0, x1_ = 0, y1_ = 0;    // the pixels the controls cover: [x0, x1) x [y0, y1), top down
  std::vector<unsigned char> pixels_;        // those pixels, premultiplied BGRA, top row first
};

}  // namespace brt
