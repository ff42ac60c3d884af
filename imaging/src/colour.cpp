#include "pb/imaging/colour.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <utility>

#include "pb/core/error.hpp"

namespace pb::imaging {
namespace {

const std::vector<std::pair<std::string, Rgb>>& named_colours() {
  static const std::vector<std::pair<std::string, Rgb>> table = {
      {"white", {255, 255, 255}}, {"black", {0, 0, 0}},       {"red", {255, 0, 0}},       {"green", {0, 160, 0}},
      {"blue", {0, 0, 255}},      {"yellow", {255, 255, 0}},  {"cyan", {0, 255, 255}},    {"magenta", {255, 0, 255}},
      {"orange", {255, 140, 0}},  {"purple", {128, 0, 128}},  {"pink", {255, 150, 200}},  {"brown", {140, 80, 30}},
      {"grey", {128, 128, 128}},  {"gray", {128, 128, 128}},
  };
  return table;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

double srgb_to_linear(std::uint8_t v) {
  const double c = v / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double lab_f(double t) {  // CIE 1976 companding
  constexpr double d = 6.0 / 29.0;
  return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
}

}  // namespace

std::string colour_names() {
  std::string s;
  for (const auto& [name, c] : named_colours()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

Rgb parse_colour(const std::string& text_in, const std::string& what) {
  std::string text = text_in;
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const auto& [name, c] : named_colours())
    if (name == text) return c;
  std::string hex = text.starts_with('#') ? text.substr(1) : text;
  if (hex.size() == 6 && std::all_of(hex.begin(), hex.end(), [](char c) { return hex_digit(c) >= 0; })) {
    auto byte = [&](int i) { return static_cast<std::uint8_t>(16 * hex_digit(hex[i]) + hex_digit(hex[i + 1])); };
    return {byte(0), byte(2), byte(4)};
  }
  throw Error(fmt::format("{}: unknown colour '{}' (use #rrggbb or one of: {})", what, text_in, colour_names()));
}

std::string to_hex(Rgb c) { return fmt::format("#{:02x}{:02x}{:02x}", c.r, c.g, c.b); }

std::vector<PaletteEntry> parse_palette(const std::string& text, const std::string& what) {
  std::vector<PaletteEntry> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw Error(fmt::format("{}: '{}' is not NAME=colour (e.g. BP=#f2f2f2,TAED=blue)", what, item));
    PaletteEntry e{item.substr(0, eq), parse_colour(item.substr(eq + 1), what)};
    for (const auto& o : out)
      if (o.name == e.name) throw Error(fmt::format("{}: material '{}' is listed twice", what, e.name));
    out.push_back(std::move(e));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.empty()) throw Error(fmt::format("{}: no colours given", what));
  return out;
}

std::array<double, 3> linear_rgb(Rgb c) { return {srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b)}; }

std::array<double, 3> srgb_to_lab(Rgb c) { return linear_to_lab(linear_rgb(c)); }

std::array<double, 3> linear_to_lab(const std::array<double, 3>& rgb) {
  const auto [r, g, b] = rgb;
  // sRGB → XYZ (D65), normalised by the white point.
  const double x = (0.4124564 * r + 0.3575761 * g + 0.1804375 * b) / 0.95047;
  const double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
  const double z = (0.0193339 * r + 0.1191920 * g + 0.9503041 * b) / 1.08883;
  const double fx = lab_f(x), fy = lab_f(y), fz = lab_f(z);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

double delta_e(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace pb::imaging
