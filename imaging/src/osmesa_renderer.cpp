// OSMesa off-screen rendering of ray-cast sphere impostors: one instanced quad per sphere,
// the fragment shader keeps pixels whose centre lies inside the projected disc and writes
// the exact depth of the sphere's front surface there. This is the only OpenGL TU; it links
// libOSMesa alone (libGL before libOSMesa would break the context).
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <fmt/format.h>

#include <memory>
#include <string>

#include "osmesa_renderer.hpp"
#include "pb/core/error.hpp"

namespace pb::imaging::detail {
namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 corner;
layout(location = 1) in vec4 sphere;   // x, y, depth, radius in pixels
layout(location = 2) in vec4 colour;
uniform vec2 viewport;
flat out vec4 v_sphere;
flat out vec4 v_colour;
void main() {
  vec2 p = sphere.xy + corner * (sphere.w + 1.0);
  gl_Position = vec4(p / viewport * 2.0 - 1.0, 0.0, 1.0);
  v_sphere = sphere;
  v_colour = colour;
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
flat in vec4 v_sphere;
flat in vec4 v_colour;
uniform float depth_range;
uniform int shaded;
out vec4 frag;
void main() {
  vec2 d = gl_FragCoord.xy - v_sphere.xy;
  float r2 = v_sphere.w * v_sphere.w;
  float d2 = dot(d, d);
  if (d2 > r2) discard;               // pixel centre outside the projected disc
  float h = sqrt(r2 - d2);            // height of the front surface above the disc
  gl_FragDepth = clamp((v_sphere.z - h) / depth_range, 0.0, 1.0);
  if (shaded == 0) { frag = v_colour; return; }
  vec3 n = vec3(d.x, d.y, h) / v_sphere.w;
  vec3 l = normalize(vec3(-0.4, 0.5, 0.77));
  float diffuse = max(dot(n, l), 0.0);
  float spec = pow(max(dot(reflect(-l, n), vec3(0.0, 0.0, 1.0)), 0.0), 24.0);
  frag = vec4(v_colour.rgb * (0.28 + 0.72 * diffuse) + vec3(0.25 * spec), 1.0);
}
)";

GLuint compile(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw Error(fmt::format("render: shader compilation failed: {}", log));
  }
  return s;
}

struct ContextDeleter {
  void operator()(osmesa_context* c) const { OSMesaDestroyContext(c); }
};

}  // namespace

Image draw_impostors(const ImpostorBatch& b) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  std::unique_ptr<osmesa_context, ContextDeleter> ctx(OSMesaCreateContextAttribs(attribs, nullptr));
  if (!ctx) throw Error("render: cannot create an OSMesa OpenGL 3.3 core context (is libosmesa6 installed?)");
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(b.width) * b.height * 4);
  if (!OSMesaMakeCurrent(ctx.get(), buffer.data(), GL_UNSIGNED_BYTE, b.width, b.height))
    throw Error(fmt::format("render: OSMesa cannot make a {}×{} image current", b.width, b.height));

  const GLuint program = glCreateProgram();
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  GLint linked = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (!linked) throw Error("render: shader program failed to link");
  glUseProgram(program);
  glUniform2f(glGetUniformLocation(program, "viewport"), float(b.width), float(b.height));
  glUniform1f(glGetUniformLocation(program, "depth_range"), b.depth_range);
  glUniform1i(glGetUniformLocation(program, "shaded"), b.shaded ? 1 : 0);

  GLuint vao = 0, vbo[2] = {};
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(2, vbo);
  const float corners[] = {-1, -1, 1, -1, -1, 1, 1, 1};
  glBindBuffer(GL_ARRAY_BUFFER, vbo[0]);
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(0);

  const std::size_t n = b.spheres.size() / 4;
  const std::size_t sphere_bytes = b.spheres.size() * sizeof(float);
  glBindBuffer(GL_ARRAY_BUFFER, vbo[1]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(sphere_bytes + b.colours.size()), nullptr, GL_STATIC_DRAW);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(sphere_bytes), b.spheres.data());
  glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(sphere_bytes), static_cast<GLsizeiptr>(b.colours.size()),
                  b.colours.data());
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribDivisor(1, 1);
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, 0, reinterpret_cast<const void*>(sphere_bytes));
  glEnableVertexAttribArray(2);
  glVertexAttribDivisor(2, 1);

  glViewport(0, 0, b.width, b.height);
  glDisable(GL_DITHER);
  glDisable(GL_BLEND);
  glDisable(GL_MULTISAMPLE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClearColor(b.background.r / 255.0f, b.background.g / 255.0f, b.background.b / 255.0f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (n > 0) glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(n));
  glFinish();
  if (const GLenum err = glGetError(); err != GL_NO_ERROR)
    throw Error(fmt::format("render: OpenGL error 0x{:x} while drawing {} spheres", err, n));

  std::vector<std::uint8_t> pixels(buffer.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, b.width, b.height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  glDeleteBuffers(2, vbo);
  glDeleteVertexArrays(1, &vao);
  glDeleteProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);

  Image img(b.width, b.height);
  for (int y = 0; y < b.height; ++y) {
    const std::uint8_t* src = &pixels[static_cast<std::size_t>(b.height - 1 - y) * b.width * 4];
    std::uint8_t* dst = &img.rgb[static_cast<std::size_t>(y) * b.width * 3];
    for (int x = 0; x < b.width; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return img;
}

}  // namespace pb::imaging::detail
