// The MJCF of a generated tactile skin (GeneratedSkin, sim.hpp): taxels on a
// flat patch or round a cylinder, and the finger finger-strokes drives. The
// flat 16 x 16 patch 1 cm apart is models/skin_patch.xml, byte for byte.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "bodyschema/sim.hpp"

namespace bodyschema {
namespace {

constexpr double kThickness = 0.005;  // m, half the flat patch's thickness

// printf into a std::string (the formats match the earlier Python
// generator's, so that the built-in patch is the same text).
template <typename... Values>
std::string Format(const char* format, Values... values) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, format, values...);
  return buffer;
}

double Arc(const GeneratedSkin& skin) { return skin.rows * skin.pitch / skin.radius; }

// One patch's geom `geom` and taxels first .. first + rows x cols - 1,
// shifted by `offset` along x, in the body being written.
std::string PatchContents(const GeneratedSkin& skin, const std::string& geom, double offset,
                          int first) {
  const double half_x = skin.cols * skin.pitch / 2 + (skin.patches > 1 ? 0.5 : 1.0) * skin.pitch;
  const double half_y = skin.rows * skin.pitch / 2 + skin.pitch;
  const bool curved = skin.radius > 0.0;
  // the cylinder's axis along x, its top where the flat patch's is
  const double axis_z = kThickness - skin.radius;
  std::string xml;
  if (curved) {
    xml += Format(
        "      <geom name=\"skin\" type=\"cylinder\" size=\"%g %g\" pos=\"0 0 %.6f\" "
        "quat=\"0.70710678 0 0.70710678 0\" rgba=\"0.8 0.7 0.6 1\"/>\n",
        skin.radius, half_x, axis_z);
  } else {  // shifted unless the patch is alone (skin_patch.xml's text)
    const std::string pos = offset == 0.0 ? "" : Format(" pos=\"%.4f 0 0\"", offset);
    xml += Format(
        "      <geom name=\"%s\" type=\"box\" size=\"%g %g %g\"%s rgba=\"0.8 0.7 0.6 1\"/>\n",
        geom.c_str(), half_x, half_y, kThickness, pos.c_str());
  }
  for (int r = 0; r < skin.rows; ++r) {
    for (int c = 0; c < skin.cols; ++c) {
      const double x = (c - (skin.cols - 1) / 2.0) * skin.pitch + offset;
      const double y = (r - (skin.rows - 1) / 2.0) * skin.pitch;
      const int k = first + r * skin.cols + c;
      if (!curved) {
        xml += Format(
            "      <site name=\"taxel%d\" type=\"box\" pos=\"%.4f %.4f %g\" size=\"%g %g %g\"/>\n",
            k, x, y, kThickness, skin.pitch / 2, skin.pitch / 2, kThickness);
        continue;
      }
      // on the surface at the angle y / radius from the top, turned with it
      // (a turn about x by -angle takes the site's z onto the normal)
      const double angle = y / skin.radius;
      xml += Format(
          "      <site name=\"taxel%d\" type=\"box\" pos=\"%.6f %.6f %.6f\" "
          "quat=\"%.8f %.8f 0 0\" size=\"%g %g %g\"/>\n",
          k, x, skin.radius * std::sin(angle), axis_z + skin.radius * std::cos(angle),
          std::cos(angle / 2), -std::sin(angle / 2), skin.pitch / 2, skin.pitch / 2, kThickness);
    }
  }
  return xml;
}

// The patches: "skin" fixed in the world; a second one, "skin2", its child
// on a slide joint along y (stiff servo, damped, so that the finger's
// friction moves it by a fraction of a millimetre).
std::string SkinBody(const GeneratedSkin& skin) {
  std::string xml = "    <body name=\"skin\" pos=\"0 0 0.05\">\n";
  if (skin.patches == 1) return xml + PatchContents(skin, "skin", 0.0, 0) + "    </body>\n";
  const double offset = (skin.cols + 1) * skin.pitch / 2;
  xml += PatchContents(skin, "skin", -offset, 0);
  xml += "      <body name=\"skin2\">\n";
  xml += "        <joint name=\"skin2_y\" type=\"slide\" axis=\"0 1 0\" damping=\"40\"/>\n";
  const std::string second = PatchContents(skin, "skin2", offset, skin.rows * skin.cols);
  for (size_t at = 0, end; (end = second.find('\n', at)) != std::string::npos; at = end + 1) {
    xml += "  " + second.substr(at, end + 1 - at);  // indented in the child body
  }
  return xml + "      </body>\n    </body>\n";
}

// The fingertip: a dome of radius 1.5 cm as spheres of 2.5 mm, rim higher,
// with soft contacts (4 N/m a sphere): the finger sinks a millimetre or two
// under the servo's push, so the spheres off the dome's centre touch too.
// With more fingers than one, theirs collide with the skin only (contype 2,
// conaffinity 1 against the skin's 1 and 1).
std::string FingerBody(const std::string& name, bool others) {
  std::string xml = "    <body name=\"" + name + "\" pos=\"0 0 0.08\">\n";
  const char* axes[3][2] = {{"x", "1 0 0"}, {"y", "0 1 0"}, {"z", "0 0 1"}};
  for (const auto& axis : axes) {
    xml += Format("      <joint name=\"%s_%s\" type=\"slide\" axis=\"%s\" damping=\"4\"/>\n",
                  name.c_str(), axis[0], axis[1]);
  }
  const char* filter = others ? " contype=\"2\" conaffinity=\"1\"" : "";
  const double radius = 0.015, sphere = 0.0025, dome = 0.06, pi = std::acos(-1.0);
  int k = 0;
  const auto add = [&](double x, double y) {
    const double lift = dome - std::sqrt(dome * dome - x * x - y * y);
    xml += Format(
        "      <geom name=\"%stip%d\" type=\"sphere\" size=\"%g\" pos=\"%.4f %.4f %.4f\" "
        "mass=\"0.002\" solref=\"-4 -1\"%s rgba=\"0.9 0.5 0.4 1\"/>\n",
        name.c_str(), k++, sphere, x, y, lift, filter);
  };
  add(0.0, 0.0);
  for (int ring = 1; ring <= 3; ++ring) {
    const double r = radius * ring / 3;
    const int count = 6 * ring;
    for (int j = 0; j < count; ++j) {
      add(r * std::cos(2 * pi * j / count), r * std::sin(2 * pi * j / count));
    }
  }
  return xml + "    </body>\n";
}

}  // namespace

std::string GeneratedSkinProblem(const GeneratedSkin& skin) {
  if (skin.rows < 1 || skin.cols < 1) return "rows and cols must be >= 1";
  const int64_t taxels = static_cast<int64_t>(skin.rows) * skin.cols * std::max(skin.patches, 1);
  if (taxels > kMaxSkinTaxels) {
    return std::string(skin.patches > 1 ? "rows x cols x patches" : "rows x cols") + " is " +
           std::to_string(taxels) + " taxels: at most " + std::to_string(kMaxSkinTaxels);
  }
  if (skin.patches < 1 || skin.patches > kMaxSkinPatches) {
    return "patches must be 1 or " + std::to_string(kMaxSkinPatches);
  }
  if (skin.patches > 1 && skin.radius > 0.0) return "two patches need a flat skin (radius 0)";
  if (skin.fingers < 1 || skin.fingers > kMaxSkinFingers) {
    return "fingers must be 1 to " + std::to_string(kMaxSkinFingers);
  }
  if (!(skin.pitch >= 0.001 && skin.pitch <= 0.1)) {
    return "pitch must be 0.001 to 0.1 m";
  }
  if (!(skin.radius == 0.0 || (skin.radius >= 0.01 && skin.radius <= 10.0))) {
    return "radius must be 0 (flat) or 0.01 to 10 m";
  }
  if (skin.radius > 0.0 && Arc(skin) > kMaxSkinArc) {
    return Format(
        "the rows span %.3g rad round the cylinder (rows x pitch / radius): at most "
        "%.3g (120 degrees, so that the finger pressing down meets the skin)",
        Arc(skin), kMaxSkinArc);
  }
  return "";
}

std::string GeneratedSkinModel(const GeneratedSkin& skin) {
  std::string xml = "<mujoco model=\"skin_patch\">\n";
  xml += Format("  <!-- generated by bodyschema: a skin of %d x %d taxels %g m apart", skin.rows,
                skin.cols, skin.pitch);
  if (skin.patches > 1) xml += Format(" (%d patches)", skin.patches);
  if (skin.fingers > 1) xml += Format(", %d fingers", skin.fingers);
  xml += skin.radius > 0.0 ? Format(" round a cylinder of radius %g m -->\n", skin.radius)
                           : std::string(", flat -->\n");
  xml += "  <option gravity=\"0 0 0\"/>\n";
  // MuJoCo's own buffers hold a hundred contacts: several fingers of 37
  // spheres each, pressed down at once, need more (room for 64 a finger,
  // each contact's pyramid up to 6 constraint rows); one finger keeps the
  // patch's text
  if (skin.fingers > 1) {
    xml +=
        Format("  <size nconmax=\"%d\" njmax=\"%d\"/>\n", 64 * skin.fingers, 6 * 64 * skin.fingers);
  }
  xml += "  <worldbody>\n";
  xml += "    <light pos=\"0 0 1\" dir=\"0 0 -1\"/>\n";
  const auto finger = [](int f) { return f == 0 ? std::string("finger") : Format("finger%d", f); };
  xml += SkinBody(skin);
  for (int f = 0; f < skin.fingers; ++f) xml += FingerBody(finger(f), skin.fingers > 1);
  xml += "  </worldbody>\n  <actuator>\n";
  const std::pair<const char*, int> servos[3] = {{"x", 200}, {"y", 200}, {"z", 100}};
  for (int f = 0; f < skin.fingers; ++f) {
    const std::string name = finger(f);
    for (const auto& [axis, kp] : servos) {
      xml += Format("    <position name=\"%s_%s\" joint=\"%s_%s\" kp=\"%d\"/>\n", name.c_str(),
                    axis, name.c_str(), axis, kp);
    }
  }
  if (skin.patches > 1) {
    xml += "    <position name=\"skin2_y\" joint=\"skin2_y\" kp=\"1000\"/>\n";
  }
  xml += "  </actuator>\n  <sensor>\n";
  for (int k = 0; k < skin.rows * skin.cols * skin.patches; ++k) {
    xml += Format("    <touch name=\"touch%d\" site=\"taxel%d\"/>\n", k, k);
  }
  return xml + "  </sensor>\n</mujoco>\n";
}

}  // namespace bodyschema
