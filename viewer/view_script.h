#pragma once
// brt-view --script FILE: a session of input events, one per line, applied in order with
// a frame rendered and shown after each (what a user's hands would do, for headless tests
// and reproducible demos):
//   orbit YAW PITCH    turn the camera about look_at (degrees)
//   pan DX DY          move eye and look_at across the view (fractions of the image height)
//   dolly FACTOR       scale the eye's distance to look_at (> 0)
//   turn DEGREES       turn the environment about +y (relighting)
//   votf on|off        the VOTF (holes and silhouettes)
//   aa on|off          visibility anti-aliasing
//   mode brt|path      BRT frames, or bi-scale path tracing
//   exposure X         the display's scale (> 0)
//   controls on|off    the controls' overlay (the H key)
//   frames N           render N more frames of the current view (path mode: more samples)
//   save NAME          write the current frame as NAME.exr, NAME.png and NAME.json
//   quit               close the window
// '#' starts a comment; blank lines are skipped.
#include <string>
#include <vector>

namespace brt {

struct ViewEvent {
  enum class Kind { orbit, pan, dolly, turn, votf, aa, mode, exposure, controls, frames, save, quit };
  Kind kind = Kind::quit;
  double a = 0, b = 0;  // the numbers (orbit, pan: two; dolly, turn, exposure, frames: one)
  bool on = false;      // votf, aa, controls; mode: true for path
  std::string name;     // save
  int line = 0;         // in the script, for messages
};

// The events of a script; throws brt::Error naming the file, the line and what was expected.
std::vector<ViewEvent> read_view_script(const std::string& path);

}  // namespace brt
