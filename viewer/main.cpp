// brt-view: BRT frames of a scene in a window, rendered by brt-render's host and the
// brt_shading plugin, with the camera, the environment's turn and the switches under the
// mouse, keys and widgets (or a --script of the same events); frames saved as brt-render
// writes them, with the brt-render command that renders the same image.
#include <omp.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <filesystem>

#include "core/util/finite_options.h"
#include "core/util/interrupt.h"
#include "core/util/program.h"
#include "core/util/progress.h"
#include "renderer/plugin_host/plugin_host.h"
#include "viewer/frame_source.h"
#include "viewer/session.h"


int main(int argc, char** argv) {
  CLI::App app{
      "brt-view: BRT frames of a scene with bi_scale materials in a window (GLFW, OpenGL 3.3, Dear ImGui).\n"
      "Mouse: left drag orbits about look_at, right (or shift + left) drag pans, the wheel dollies,\n"
      "ctrl + left drag turns the environment. Keys: V the VOTF, A visibility anti-aliasing, P BRT or\n"
      "bi-scale path tracing (accumulating while the view rests), + and - exposure, S saves the frame\n"
      "(PREFIX000.exr, .png, .json, as brt-render writes them), B measures the frame's parts (camera\n"
      "rays, VOTF, shading), H hides the controls, Q or Esc quits."};
  brt::ViewerInputs inputs;
  brt::ViewerSession session;
  std::string script, mode = "brt";
  bool no_votf = false, visibility_aa = false;
  double exposure = 0;
  int threads = 0;
  app.add_option("scene", inputs.scene, "scene file (JSON) with bi_scale materials")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--transfer", inputs.brt.transfer, "the scene's transfer asset (default: the scene's \"brt\" key)")
      ->check(CLI::ExistingFile);
  app.add_option("--lighting", inputs.brt.lighting,
                 "the environment's SRBF lighting asset (default: the scene's \"brt\" key)")
      ->check(CLI::ExistingFile);
  app.add_option("--sharp-lights", inputs.brt.sharp_lights, "as brt-render's: sharp lights shaded with traced shadows")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  app.add_option("--indirect-transfer", inputs.brt.indirect_transfer, "as brt-render's: the sharp lights' bounce light")
      ->check(CLI::ExistingFile);
  app.add_option("--mode", mode, "the first frames: brt, or path (bi-scale path tracing)")
      ->check(CLI::IsMember({"brt", "path"}))
      ->capture_default_str();
  app.add_flag("--no-votf", no_votf, "start without the VOTF (V toggles it)");
  app.add_flag("--visibility-aa", visibility_aa, "start with visibility anti-aliasing (A toggles it)");
  app.add_option("--exposure", exposure, "display scale (default: the first frame's log-average to 0.18)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-spp", inputs.max_spp, "bi-scale path tracing accumulates up to this many samples per pixel")
      ->check(CLI::Range(1, 1 << 16))
      ->capture_default_str();
  app.add_option("--script", script,
                 "a file of input events, one per line (orbit YAW PITCH, pan DX DY, dolly F, turn DEG, votf on|off, "
                 "aa on|off, mode brt|path, exposure X, controls on|off, frames N, save NAME, quit), applied one per "
                 "frame; the viewer closes at its end")
      ->check(CLI::ExistingFile);
  app.add_option("--save-prefix", session.save_prefix, "the S key's frames: PREFIX000, PREFIX001, ...")
      ->capture_default_str();
  app.add_option("--plugin-path", inputs.plugin_path, "folder to look for NAME.so plugins in (repeatable)");
  app.add_option("--threads", threads, "render threads (default: all cores)")->check(CLI::Range(1, 1024));
  app.set_version_flag("--version", std::string("brt-view ") + BRT_VERSION);
  brt::refuse_non_finite_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  brt::Progress::set_enabled(false);  // the window shows progress; a progress line would interleave
  brt::install_interrupt_cleanup("brt-view");
  if (threads > 0) omp_set_num_threads(threads);
  if (inputs.plugin_path.empty()) {  // a host's defaults, and beside brt-render in the build tree
    inputs.plugin_path = brt::default_plugin_path();
    inputs.plugin_path.insert(inputs.plugin_path.begin() + 1,
                              (std::filesystem::path(brt::executable_dir()).parent_path() / "renderer").string());
  }
  return brt::run_program("brt-view", [&] {
    if (!script.empty()) session.script = brt::read_view_script(script), session.scripted = true;
    brt::FrameSource frames(inputs);
    session.start.camera = frames.scene_camera();
    session.start.mode = mode == "path" ? brt::ViewMode::path : brt::ViewMode::brt;
    session.start.votf = !no_votf;
    session.start.visibility_aa = visibility_aa;
    session.start.exposure = exposure;  // 0: the first frame's
    const brt::SessionTimes t = brt::run_viewer(frames, session);
    const double shown = t.seconds - t.build_seconds;  // without the scene loads
    if (t.frames > 0 && shown > 0)
      fmt::print(
          "brt-view: {} frames, {:.1f} fps (render {:.1f} ms, present {:.2f} ms a frame; {:.1f} s loading scenes "
          "not counted)\n",
          t.frames, t.frames / shown, 1e3 * t.render_seconds / t.frames, 1e3 * t.present_seconds / t.frames,
          t.build_seconds);
    return 0;
  });
}
