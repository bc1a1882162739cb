#pragma once
// A brt-view session: input (mouse, keys, the controls' widgets, or a --script's events)
// changes the view state; every loop renders the next frame of it (frame_source.h) and
// shows it with the controls in the window (window.h).
#include <string>
#include <vector>

#include "viewer/frame_source.h"
#include "viewer/view_script.h"
#include "viewer/view_state.h"

namespace brt {

struct ViewerSession {
  ViewState start;                        // the first view
  std::vector<ViewEvent> script;          // applied one per frame; empty: interactive
  bool scripted = false;                  // --script given (quits at its end even without `quit`)
  std::string save_prefix = "brt-view-";  // the S key's frames: PREFIX000, PREFIX001, ...
};

// What a session measured, printed when it ends.
struct SessionTimes {
  int frames = 0;
  double seconds = 0, render_seconds = 0, present_seconds = 0;
  double build_seconds = 0;  // loading scenes (the first frame of each combination of switches)
};

// Opens the window and runs until it is closed (or the script quits). Throws brt::Error
// when there is no display or no OpenGL 3.3, naming what failed.
SessionTimes run_viewer(FrameSource& frames, const ViewerSession& session);

}  // namespace brt
