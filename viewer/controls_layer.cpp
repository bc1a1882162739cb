#include "viewer/controls_layer.h"

#define GL_GLEXT_PROTOTYPES  // libOpenGL exports the core functions: no loader needed for the few used here
#include <GL/glcorearb.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace brt {
namespace {

template <class T>
void append(std::vector<unsigned char>& out, const T* data, std::size_t count) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(data);
  out.insert(out.end(), bytes, bytes + count * sizeof(T));
}

// Everything ImGui's OpenGL backend draws from, as bytes: equal bytes draw equal pixels.
void serialize(const ImDrawData& data, int width, int height, std::vector<unsigned char>& out) {
  out.clear();
  const float frame[] = {float(width), float(height), data.DisplayPos.x, data.DisplayPos.y, data.DisplaySize.x,
                         data.DisplaySize.y, data.FramebufferScale.x, data.FramebufferScale.y};
  append(out, frame, 8);
  for (int i = 0; i < data.CmdListsCount; ++i) {
    const ImDrawList& list = *data.CmdLists[i];
    append(out, list.VtxBuffer.Data, list.VtxBuffer.Size);
    append(out, list.IdxBuffer.Data, list.IdxBuffer.Size);
    for (const ImDrawCmd& cmd : list.CmdBuffer) {
      append(out, &cmd.ClipRect, 1);
      append(out, &cmd.TextureId, 1);
      const unsigned int offsets[] = {cmd.VtxOffset, cmd.IdxOffset, cmd.ElemCount};
      append(out, offsets, 3);
    }
  }
}

}  // namespace

ControlsLayer::~ControlsLayer() {
  glDeleteFramebuffers(1, &framebuffer_);
  glDeleteTextures(1, &texture_);
}

bool ControlsLayer::draw(ImDrawData* data, int width, int height) {
  serialize(*data, width, height, next_);
  if (next_ == drawn_) return false;
  drawn_.swap(next_);
  if (width != width_ || height != height_) {
    if (!texture_) glGenTextures(1, &texture_), glGenFramebuffers(1, &framebuffer_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
    width_ = width, height_ = height;
  }
  // The controls' extent: the box around their vertices, in framebuffer pixels.
  float lo[2] = {float(width), float(height)}, hi[2] = {0, 0};
  for (int i = 0; i < data->CmdListsCount; ++i)
    for (const ImDrawVert& v : data->CmdLists[i]->VtxBuffer) {
      const float p[2] = {(v.pos.x - data->DisplayPos.x) * data->FramebufferScale.x,
                          (v.pos.y - data->DisplayPos.y) * data->FramebufferScale.y};
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    }
  x0_ = std::max(0, int(std::floor(lo[0]))), y0_ = std::max(0, int(std::floor(lo[1])));
  x1_ = std::min(width, int(std::ceil(hi[0]))), y1_ = std::min(height, int(std::ceil(hi[1])));
  if (x1_ <= x0_ || y1_ <= y0_) {  // nothing shown (the controls hidden)
    x0_ = y0_ = x1_ = y1_ = 0;
    return true;
  }
  // Drawn over transparent black with ImGui's own blending (its alpha factors are one and
  // one minus the source's), the layer holds colour premultiplied by coverage: laying it
  // over a frame is then one "over" per pixel, as if each triangle had been drawn there.
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, width, height);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(data);
  const int w = x1_ - x0_, h = y1_ - y0_;
  pixels_.resize(std::size_t(w) * h * 4);
  glReadPixels(x0_, height - y1_, w, h, GL_BGRA, GL_UNSIGNED_BYTE, pixels_.data());  // bottom row first
  for (int r = 0; r < h / 2; ++r)
    std::swap_ranges(pixels_.begin() + std::ptrdiff_t(r) * w * 4, pixels_.begin() + std::ptrdiff_t(r + 1) * w * 4,
                     pixels_.begin() + std::ptrdiff_t(h - 1 - r) * w * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return true;
}

void ControlsLayer::lay_over(unsigned char* bgra, int width) const {
  const int w = x1_ - x0_;
  for (int y = y0_; y < y1_; ++y) {
    const unsigned char* layer = pixels_.data() + std::size_t(y - y0_) * w * 4;
    unsigned char* out = bgra + (std::size_t(y) * width + x0_) * 4;
    for (int x = 0; x < w; ++x, layer += 4, out += 4) {
      const int keep = 255 - layer[3];  // what the controls let through of the frame
      for (int c = 0; c < 3; ++c) out[c] = static_cast<unsigned char>(std::min(255, layer[c] + (out[c] * keep + 127) / 255));
    }
  }
}

}  // namespace brt
