#include "gl_context.h"

#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "faceover/support/error.h"

namespace faceover::render {
namespace {

const char* egl_error_name(EGLint code) {
  switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: return "EGL error";
  }
}

// Shaders and programs report failure alike: a status flag, then an info log. On
// failure the object is deleted and the log becomes the error.
void require_status(GLuint object, GLenum status, void (*get_iv)(GLuint, GLenum, GLint*),
                    void (*get_log)(GLuint, GLsizei, GLsizei*, GLchar*), void (*destroy)(GLuint), const char* what) {
  GLint ok = 0;
  get_iv(object, status, &ok);
  if (ok) return;
  char log[2048] = {};
  get_log(object, sizeof log, nullptr, log);
  destroy(object);
  throw Error(std::string("render: ") + what + " failed: " + log);
}

GLuint compile(GLenum type, const char* source) {
  GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  require_status(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader, "shader compile");
  return shader;
}

}  // namespace

GlContext::GlContext() {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const bool has_surfaceless = client_extensions && std::strstr(client_extensions, "EGL_MESA_platform_surfaceless");
  bool pbuffer = false;
  if (get_platform_display && has_surfaceless)
    display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) {
    display_ = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    pbuffer = true;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor))
      throw Error(
          "render: no EGL display available (tried EGL_MESA_platform_surfaceless and the default "
          "display; install libegl-mesa0 and libgl1-mesa-dri, or set EGL_PLATFORM=surfaceless)");
  }
  if (!eglBindAPI(EGL_OPENGL_ES_API)) throw Error("render: eglBindAPI(EGL_OPENGL_ES_API) failed");
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display_, config_attribs, &config, 1, &count) || count < 1)
    throw Error("render: no EGL config with OpenGL ES 3 and pbuffer support");
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
  context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
  if (context_ == EGL_NO_CONTEXT)
    throw Error(std::string("render: cannot create an OpenGL ES 3 context: ") + egl_error_name(eglGetError()));
  if (pbuffer) {
    const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    surface_ = eglCreatePbufferSurface(display_, config, pbuffer_attribs);
  }
  make_current();
}

GlContext::~GlContext() {
  if (display_ == EGL_NO_DISPLAY) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
  if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
  // The display is shared per process by EGL; terminating it would break other Renderers.
}

void GlContext::make_current() const {
  if (!eglMakeCurrent(display_, surface_, surface_, context_))
    throw Error(std::string("render: eglMakeCurrent failed: ") + egl_error_name(eglGetError()));
}

bool GlContext::try_make_current() const {
  return context_ != EGL_NO_CONTEXT && eglMakeCurrent(display_, surface_, surface_, context_);
}

GLuint link_program(const char* vertex_source, const char* fragment_source, const char* feedback_varying) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex_source);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_source);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  if (feedback_varying) glTransformFeedbackVaryings(program, 1, &feedback_varying, GL_INTERLEAVED_ATTRIBS);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  require_status(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram, "shader link");
  return program;
}

void check_gl(const char* what) {
  const GLenum err = glGetError();
  if (err == GL_NO_ERROR) return;
  char code[16];
  std::snprintf(code, sizeof code, "%04x", err);
  throw Error(std::string("render: OpenGL error 0x") + code + " in " + what);
}

}  // namespace faceover::render
