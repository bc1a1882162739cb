#include "tests/support/mesh_files.h"

#include <cmath>
#include <fstream>

#include "core/math/constants.h"
#include "core/util/error.h"

namespace brt::test {

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw Error(path + ": cannot write");
}

void write_quad_obj(const std::string& path, double h, double y) {
  std::ofstream out(path);
  out << "v " << -h << " " << y << " " << -h << "\nv " << h << " " << y << " " << -h << "\n";
  out << "v " << h << " " << y << " " << h << "\nv " << -h << " " << y << " " << h << "\n";
  out << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 1 0\n";
  // Counter-clockwise seen from +y.
  out << "f 1/1/1 4/4/1 3/3/1 2/2/1\n";
}

void write_inward_box_obj(const std::string& path) {
  std::ofstream out(path);
  for (int i = 0; i < 8; ++i)
    out << "v " << (i & 1 ? 1 : -1) << " " << (i & 2 ? 1 : -1) << " " << (i & 4 ? 1 : -1) << "\n";
  // Each face listed counter-clockwise as seen from inside the box.
  out << "f 1 2 4 3\nf 5 7 8 6\n"   // z = -1, z = +1
      << "f 1 5 6 2\nf 3 4 8 7\n"   // y = -1, y = +1
      << "f 1 3 7 5\nf 2 6 8 4\n";  // x = -1, x = +1
}

void write_sphere_obj(const std::string& path, int segments, int rings) {
  std::ofstream out(path);
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= segments; ++s) {
      const double theta = kPi * r / rings, phi = 2 * kPi * s / segments;
      const double x = std::sin(theta) * std::cos(phi), y = std::cos(theta), z = std::sin(theta) * std::sin(phi);
      out << "v " << x << " " << y << " " << z << "\nvn " << x << " " << y << " " << z << "\n";
    }
  auto id = [&](int r, int s) { return r * (segments + 1) + s + 1; };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const int a = id(r, s), b = id(r + 1, s), c = id(r + 1, s + 1), d = id(r, s + 1);
      out << "f " << a << "//" << a << " " << d << "//" << d << " " << c << "//" << c << " " << b << "//" << b << "\n";
    }
}

}  // namespace brt::test
