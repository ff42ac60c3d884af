#pragma once
/// Colours: parsing (#rrggbb or a name), palettes `NAME=colour,…`, and CIE L*a*b* distance.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pb::imaging {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

/// "#rrggbb", "rrggbb" or a name (white, black, blue, …). Throws pb::Error naming `what`.
Rgb parse_colour(const std::string& text, const std::string& what);

/// "#rrggbb".
std::string to_hex(Rgb c);

/// One material's reference colour.
struct PaletteEntry {
  std::string name;
  Rgb colour;
};

/// "BP=#f2f2f2,TAED=blue" → entries in the given order. Throws on an empty list, a
/// missing '=', a repeated name or an unknown colour, naming `what` (the option).
std::vector<PaletteEntry> parse_palette(const std::string& text, const std::string& what);

/// CIE L*a*b* (D65) of an sRGB colour.
std::array<double, 3> srgb_to_lab(Rgb c);

/// Linear-light RGB in [0, 1] of an sRGB colour (IEC 61966-2-1 decoding).
std::array<double, 3> linear_rgb(Rgb c);

/// CIE L*a*b* (D65) of a linear-light RGB colour.
std::array<double, 3> linear_to_lab(const std::array<double, 3>& rgb);

/// CIE76 colour difference ΔE*ab.
double delta_e(const std::array<double, 3>& a, const std::array<double, 3>& b);

/// The names parse_colour() knows, comma separated (for error messages and --help).
std::string colour_names();

}  // namespace pb::imaging
