// brt-compress sky: writes the procedural default environment.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include <algorithm>

#include "compressor/commands.h"
#include "compressor/sky/sky_model.h"
#include "core/image/image_io.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace brt {

Command add_sky_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "sky", "write a procedural HDR sky (Preetham clear sky, sun disc of radiance 1e5) as a lat-long map");
  struct Args {
    std::string output;
    SkyOptions sky;
    std::vector<int> size{1024, 512};
    std::vector<double> lamps;  // 4 numbers per --lamp
  };
  auto args = std::make_shared<Args>();
  app->add_option(
         "-o,--output", args->output,
         "output image, e.g. sky.exr: float EXR, or any format OpenImageIO writes by the extension (.hdr keeps floats)")
      ->required();
  app->add_option("--sun-elevation", args->sky.sun_elevation_deg, "sun elevation above the horizon, degrees (0..90)")
      ->capture_default_str();
  app->add_option("--sun-azimuth", args->sky.sun_azimuth_deg, "sun azimuth phi, degrees (lat-long convention)")
      ->capture_default_str();
  app->add_option("--turbidity", args->sky.turbidity, "atmospheric turbidity (1.7..10)")->capture_default_str();
  app->add_option("--sun-radius", args->sky.sun_radius_deg, "angular radius of the sun disc, degrees")
      ->capture_default_str();
  app->add_flag("--overcast", args->sky.overcast,
                "the CIE standard overcast sky instead: no sun, L = L_z (1 + 2 cos theta) / 3 above the horizon");
  app->add_option("--zenith", args->sky.overcast_zenith, "--overcast: zenith luminance, kcd/m^2")
      ->capture_default_str();
  app->add_option("--lamp", args->lamps,
                  "a further small disc: ELEVATION AZIMUTH RADIUS RADIANCE (degrees, degrees, degrees, peak "
                  "channel); repeatable")
      ->expected(4)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app->add_option("--size", args->size, "width and height in pixels (W = 2 H)")->expected(2)->capture_default_str();
  return {app, [args] {
            check_image_format(args->output);
            check_output_paths({}, {args->output});
            args->sky.width = args->size[0];
            args->sky.height = args->size[1];
            if (args->lamps.size() % 4 != 0)
              throw Error(fmt::format("--lamp: expected 4 numbers each (ELEVATION AZIMUTH RADIUS RADIANCE), got {} in all",
                                      args->lamps.size()));
            for (std::size_t i = 0; i + 3 < args->lamps.size(); i += 4)
              args->sky.lamps.push_back({args->lamps[i], args->lamps[i + 1], args->lamps[i + 2], args->lamps[i + 3]});
            const Image sky = make_sky(args->sky);
            write_image(sky, args->output);
            const Vec3 sun = sun_direction(args->sky);
            const float peak = *std::max_element(sky.rgb.begin(), sky.rgb.end());
            if (args->sky.overcast)
              fmt::print("wrote {} ({} x {}): overcast, {} lamp(s), peak radiance {:.4g}\n", args->output, sky.width,
                         sky.height, args->sky.lamps.size(), peak);
            else
              fmt::print("wrote {} ({} x {}): sun at ({:.4f}, {:.4f}, {:.4f}), {} lamp(s), peak radiance {:.4g}\n",
                         args->output, sky.width, sky.height, sun.x, sun.y, sun.z, args->sky.lamps.size(), peak);
          }};
}

}  // namespace brt
