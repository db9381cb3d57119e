// The EGL display, OpenGL ES 3 context and shader programs behind a Renderer (private to
// faceover::render). EGL on Mesa's surfaceless platform (no X, no GPU needed: llvmpipe),
// falling back to the default display with a 1x1 pbuffer.
#pragma once

#include <EGL/egl.h>
#include <GLES3/gl3.h>

namespace faceover::render {

/// One EGL context of its own. Throws faceover::Error saying what is missing when no
/// display, config or context can be had.
class GlContext {
 public:
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes the context current on the calling thread; throws faceover::Error on failure.
  void make_current() const;
  /// True if the context can be made current (for clean-up in destructors).
  [[nodiscard]] bool try_make_current() const;

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;  // only for the pbuffer fallback
};

/// Compiles and links a program; throws faceover::Error with the driver's log. With
/// `feedback_varying`, that vertex output is captured by transform feedback.
GLuint link_program(const char* vertex_source, const char* fragment_source, const char* feedback_varying = nullptr);

/// Throws faceover::Error naming `what` when glGetError reports an error.
void check_gl(const char* what);

}  // namespace faceover::render
