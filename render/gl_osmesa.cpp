// The only file that includes GL and OSMesa: context, shaders, framebuffers, draw and read back.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include "render/gl_osmesa.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

#include "render/errors.hpp"

namespace upanel::render {
namespace {

// Core-profile versions asked for, best first. llvmpipe in Mesa 22 gives 4.5; older Mesa
// releases stop at 3.3 or 4.1, which the shaders (GLSL 330) still run on.
constexpr std::pair<int, int> kProfiles[] = {{4, 5}, {4, 3}, {4, 1}, {3, 3}};

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_colour;
layout(location = 3) in vec3 a_edge;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_normal;
out vec3 v_view_position;
out vec4 v_colour;
out vec3 v_edge;
void main() {
  vec4 p = u_view * vec4(a_position, 1.0);
  v_view_position = p.xyz;
  v_normal = mat3(u_view) * a_normal;
  v_colour = a_colour;
  v_edge = a_edge;
  gl_Position = u_projection * p;
}
)";

// Headlight-style key light from above left of the camera plus ambient, two-sided (wakes
// are seen from both sides), a faint specular so curvature reads without hiding the colours.
constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec3 v_view_position;
in vec4 v_colour;
in vec3 v_edge;
uniform int u_mode;          // 0 opaque, 1 translucent, 2 edges only
uniform int u_edges;
uniform float u_edge_half_width;
uniform vec3 u_edge_tint;
uniform float u_edge_tint_amount;
uniform float u_edge_alpha;
layout(location = 0) out vec4 out_colour;
const vec3 kLight = normalize(vec3(-0.35, 0.55, 1.0));
const float kAmbient = 0.45;
const float kDiffuse = 0.55;
const float kSpecular = 0.12;
const float kShininess = 40.0;
const float kFadeStart = 3.0;  // panel size [pixels] at which edges are gone
const float kFadeEnd = 9.0;    // and at which they are fully drawn
void main() {
  // Distance to each edge in pixels; edges of panels only a few pixels across fade out so
  // dense panelling (leading edges, long wakes) does not turn into a solid mesh colour.
  vec3 w = max(fwidth(v_edge), vec3(1e-7));
  vec3 e = v_edge / w;
  vec3 cover = vec3(1.0) - smoothstep(vec3(u_edge_half_width - 0.5), vec3(u_edge_half_width + 0.5), e);
  if (u_mode != 2) cover *= smoothstep(vec3(kFadeStart), vec3(kFadeEnd), vec3(1.0) / w);
  float line = (u_edges != 0) ? max(max(cover.x, cover.y), cover.z) : 0.0;
  if (u_mode == 2) {
    if (line <= 0.004) discard;
    out_colour = vec4(mix(v_colour.rgb, u_edge_tint, u_edge_tint_amount), line);
    return;
  }
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(-v_view_position);
  float diffuse = max(dot(n, kLight), 0.0);
  float specular = pow(max(dot(n, normalize(kLight + v)), 0.0), kShininess);
  vec3 c = v_colour.rgb * (kAmbient + kDiffuse * diffuse) + vec3(kSpecular * specular);
  c = mix(c, u_edge_tint, u_edge_tint_amount * line);
  float alpha = (u_mode == 1) ? mix(v_colour.a, u_edge_alpha, line) : 1.0;
  out_colour = vec4(min(c, vec3(1.0)), alpha);
}
)";

GLuint compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(shader, sizeof(log) - 1, nullptr, log);
    glDeleteShader(shader);
    throw RenderError(std::string("OpenGL: shader does not compile: ") + log);
  }
  return shader;
}

void check_gl(const char* where) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR)
    throw RenderError(std::string("OpenGL error 0x") + std::to_string(static_cast<unsigned>(error)) + " in " + where);
}

}  // namespace

struct GlContext::State {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> dummy_buffer = std::vector<unsigned char>(16 * 16 * 4);
  std::string version;
  std::string renderer;
  int max_samples = 1;
  GLuint program = 0;
  GLuint vao = 0;
  GLuint vbo = 0;
  GLint u_view = -1, u_projection = -1, u_mode = -1, u_edges = -1, u_edge_half_width = -1, u_edge_tint = -1,
        u_edge_tint_amount = -1, u_edge_alpha = -1;
  // Framebuffers for the current size: multisampled (ms_*) drawn into, resolved into single-sample.
  int width = 0, height = 0, samples = 0;
  GLuint ms_fbo = 0, ms_colour = 0, ms_depth = 0;
  GLuint fbo = 0, colour = 0, depth = 0;

  void make_current() {
    if (!OSMesaMakeCurrent(context, dummy_buffer.data(), GL_UNSIGNED_BYTE, 16, 16))
      throw RenderError("OSMesa: cannot make the context current");
  }

  void release_framebuffers() {
    const GLuint fbos[] = {ms_fbo, fbo};
    const GLuint rbs[] = {ms_colour, ms_depth, colour, depth};
    glDeleteFramebuffers(2, fbos);
    glDeleteRenderbuffers(4, rbs);
    ms_fbo = ms_colour = ms_depth = fbo = colour = depth = 0;
    width = height = samples = 0;
  }

  static void attach(GLuint& fbo_out, GLuint& colour_out, GLuint& depth_out, int w, int h, int s) {
    glGenFramebuffers(1, &fbo_out);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_out);
    glGenRenderbuffers(1, &colour_out);
    glBindRenderbuffer(GL_RENDERBUFFER, colour_out);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_out);
    glGenRenderbuffers(1, &depth_out);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_out);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_out);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("OpenGL: framebuffer of " + std::to_string(w) + "x" + std::to_string(h) + " with " +
                        std::to_string(s) + " samples is incomplete");
  }

  void ensure_framebuffers(int w, int h, int s) {
    if (w == width && h == height && s == samples) return;
    release_framebuffers();
    if (s > 1) attach(ms_fbo, ms_colour, ms_depth, w, h, s);
    attach(fbo, colour, depth, w, h, 0);
    width = w;
    height = h;
    samples = s;
    check_gl("framebuffer set-up");
  }
};

GlContext::GlContext() : state_(std::make_unique<State>()) {
  State& st = *state_;
  for (const auto& [major, minor] : kProfiles) {
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              major,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              minor,
                              0};
    st.context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (st.context) break;
  }
  if (!st.context) throw RenderError("OSMesa: cannot create an OpenGL core profile context (tried 4.5, 4.3, 4.1, 3.3)");
  st.make_current();
  const auto text = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("unknown");
  };
  st.version = text(GL_VERSION);
  st.renderer = text(GL_RENDERER);
  GLint samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &samples);
  st.max_samples = std::max(1, static_cast<int>(samples));

  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  st.program = glCreateProgram();
  glAttachShader(st.program, vs);
  glAttachShader(st.program, fs);
  glLinkProgram(st.program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(st.program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetProgramInfoLog(st.program, sizeof(log) - 1, nullptr, log);
    throw RenderError(std::string("OpenGL: shaders do not link: ") + log);
  }
  st.u_view = glGetUniformLocation(st.program, "u_view");
  st.u_projection = glGetUniformLocation(st.program, "u_projection");
  st.u_mode = glGetUniformLocation(st.program, "u_mode");
  st.u_edges = glGetUniformLocation(st.program, "u_edges");
  st.u_edge_half_width = glGetUniformLocation(st.program, "u_edge_half_width");
  st.u_edge_tint = glGetUniformLocation(st.program, "u_edge_tint");
  st.u_edge_tint_amount = glGetUniformLocation(st.program, "u_edge_tint_amount");
  st.u_edge_alpha = glGetUniformLocation(st.program, "u_edge_alpha");

  glGenVertexArrays(1, &st.vao);
  glBindVertexArray(st.vao);
  glGenBuffers(1, &st.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, st.vbo);
  const GLsizei stride = kFloatsPerVertex * sizeof(float);
  const int offsets[] = {0, 3, 6, 10};
  const int sizes[] = {3, 3, 4, 3};
  for (GLuint a = 0; a < 4; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, sizes[a], GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(static_cast<std::size_t>(offsets[a]) * sizeof(float)));
  }
  check_gl("context set-up");
}

GlContext::~GlContext() {
  if (!state_ || !state_->context) return;
  State& st = *state_;
  if (OSMesaMakeCurrent(st.context, st.dummy_buffer.data(), GL_UNSIGNED_BYTE, 16, 16)) {
    st.release_framebuffers();
    glDeleteBuffers(1, &st.vbo);
    glDeleteVertexArrays(1, &st.vao);
    glDeleteProgram(st.program);
  }
  OSMesaDestroyContext(st.context);
}

const std::string& GlContext::version() const { return state_->version; }
const std::string& GlContext::renderer() const { return state_->renderer; }
int GlContext::max_samples() const { return state_->max_samples; }

Image GlContext::draw(const GlFrame& frame) {
  State& st = *state_;
  if (frame.width <= 0 || frame.height <= 0) throw RenderError("OpenGL: image size must be positive");
  st.make_current();
  const int samples = frame.samples > 1 ? std::min(frame.samples, st.max_samples) : 0;
  st.ensure_framebuffers(frame.width, frame.height, samples);

  glBindFramebuffer(GL_FRAMEBUFFER, samples > 1 ? st.ms_fbo : st.fbo);
  glViewport(0, 0, frame.width, frame.height);
  glDisable(GL_SCISSOR_TEST);  // a frame that threw midway may have left it on
  glClearColor(frame.background.x(), frame.background.y(), frame.background.z(), 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  if (samples > 1) glEnable(GL_MULTISAMPLE);
  // After the clear: the strip right of the scene is background, whatever the frustum holds.
  const bool scissored = frame.scene_width > 0 && frame.scene_width < frame.width;
  if (scissored) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, 0, frame.scene_width, frame.height);
  }

  glUseProgram(st.program);
  glUniformMatrix4fv(st.u_view, 1, GL_FALSE, frame.view.data());
  glUniformMatrix4fv(st.u_projection, 1, GL_FALSE, frame.projection.data());
  glBindVertexArray(st.vao);
  glBindBuffer(GL_ARRAY_BUFFER, st.vbo);

  for (const GlBatch& batch : frame.batches) {
    if (!batch.mesh || batch.mesh->vertex_count() == 0) continue;
    const bool edges_only = batch.mode == BatchMode::EdgesOnly;
    glUniform1i(st.u_mode, static_cast<int>(batch.mode));
    glUniform1i(st.u_edges, (batch.edges || edges_only) ? 1 : 0);
    glUniform1f(st.u_edge_half_width, 0.5f * batch.edge_width_px);
    glUniform3f(st.u_edge_tint, batch.edge_tint.x(), batch.edge_tint.y(), batch.edge_tint.z());
    glUniform1f(st.u_edge_tint_amount, batch.edge_tint_amount);
    glUniform1f(st.u_edge_alpha, batch.edge_alpha);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(batch.mesh->data.size() * sizeof(float)),
                 batch.mesh->data.data(), GL_STREAM_DRAW);
    if (batch.mode == BatchMode::Opaque) {
      glDisable(GL_BLEND);
      glDepthMask(GL_TRUE);
    } else if (batch.mode == BatchMode::Translucent) {
      glEnable(GL_BLEND);
      glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      glDepthMask(GL_FALSE);
    } else {
      // Anti-aliased lines that still write depth: coverage from alpha when multisampling,
      // blending otherwise.
      glDepthMask(GL_TRUE);
      if (samples > 1) {
        glDisable(GL_BLEND);
        glEnable(GL_SAMPLE_ALPHA_TO_COVERAGE);
      } else {
        glEnable(GL_BLEND);
        glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      }
    }
    glDrawArrays(GL_TRIANGLES, 0, batch.mesh->vertex_count());
    glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
    glDepthMask(GL_TRUE);
    check_gl("draw");
  }
  glDisable(GL_BLEND);
  // The resolve blit is scissored too: it must copy the whole frame.
  if (scissored) glDisable(GL_SCISSOR_TEST);

  if (samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, st.ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, st.fbo);
    glBlitFramebuffer(0, 0, frame.width, frame.height, 0, 0, frame.width, frame.height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, st.fbo);
  std::vector<unsigned char> rgba(static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, frame.width, frame.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  check_gl("read back");

  Image image(frame.width, frame.height);
  for (int y = 0; y < frame.height; ++y) {
    const unsigned char* src = rgba.data() + static_cast<std::size_t>(frame.height - 1 - y) * frame.width * 4;
    std::uint8_t* dst = image.at(0, y);
    for (int x = 0; x < frame.width; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return image;
}

}  // namespace upanel::render
