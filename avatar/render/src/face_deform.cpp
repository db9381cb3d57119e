// The vertex-shader deformation: static buffers, the shader, its draw and the
// transform-feedback readback. See face_deform.h; the CPU steps it mirrors are in
// avatar/puppet/src/deformer.cpp.
#include "faceover/render/face_deform.h"

#include <cstring>
#include <map>
#include <mutex>
#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "faceover/support/error.h"
#include "face_deform_draw.h"
#include "gl_context.h"

namespace faceover::render {
namespace {

// One shader for every part, u_kind choosing the path (DeformKind). The steps and their
// order are puppet::Deformer::deform's: skin = p0 + J (jaw(p0) - p0) + sum w d_c; the
// lid correction in y; the eyeball clamp; then the head rotation, slerped by the neck
// blend, about the spine pivot. v_pos is the posed head-space position (transform
// feedback reads it).
const char* kDeformVertexShader = R"(#version 300 es
precision highp float;
precision highp int;
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_col;
layout(location = 4) in uvec4 a_ctl0;
layout(location = 5) in uvec4 a_ctl1;
layout(location = 6) in vec4 a_w0;
layout(location = 7) in vec4 a_w1;
layout(location = 8) in vec2 a_follow;     // J (or the cavity's floor weight), head share
layout(location = 9) in vec4 a_lid;        // lid (-1 none), rim slot a, slot b, t
layout(location = 10) in vec4 a_lid_shape; // gap, follow, across, tuck share
layout(location = 11) in vec4 a_eye;       // eye (-1 none), least distance open, shut
uniform mat4 u_mvp;
uniform mat3 u_normal_matrix;
uniform int u_kind;
uniform vec3 u_control_d[256];
uniform float u_rim_dy[256];
uniform mat4 u_jaw;
uniform vec4 u_lid[4];
uniform vec3 u_eye_centre[2];
uniform float u_eye_shut[2];
uniform mat3 u_eye_turn[2];
uniform vec4 u_head;  // quaternion x, y, z, w
uniform vec3 u_pivot;
out vec3 v_nrm;
out vec2 v_uv;
out vec4 v_col;
out vec3 v_pos;

vec3 rotate(vec4 q, vec3 v) {
  vec3 t = 2.0 * cross(q.xyz, v);
  return v + q.w * t + cross(q.xyz, t);
}

// glm::slerp(identity, u_head, f): the shortest arc, linear when nearly identity.
vec4 head_share(float f) {
  vec4 q = u_head.w < 0.0 ? -u_head : u_head;
  if (f >= 1.0) return q;
  if (q.w > 1.0 - 1.1920929e-7) return vec4(q.xyz * f, mix(1.0, q.w, f));
  float angle = acos(q.w);
  return vec4(q.xyz * (sin(f * angle) / sin(angle)), cos(f * angle));
}

void main() {
  vec3 p = a_pos;
  vec3 n = a_nrm;
  float share = 1.0;
  mat3 jaw_rotation = mat3(u_jaw);
  vec3 on_jaw = (u_jaw * vec4(a_pos, 1.0)).xyz;
  if (u_kind == 1) {
    float J = a_follow.x;
    share = a_follow.y;
    vec3 d = J > 0.0 ? J * (on_jaw - a_pos) : vec3(0.0);
    d += a_w0.x * u_control_d[a_ctl0.x] + a_w0.y * u_control_d[a_ctl0.y] +
         a_w0.z * u_control_d[a_ctl0.z] + a_w0.w * u_control_d[a_ctl0.w];
    d += a_w1.x * u_control_d[a_ctl1.x] + a_w1.y * u_control_d[a_ctl1.y] +
         a_w1.z * u_control_d[a_ctl1.z] + a_w1.w * u_control_d[a_ctl1.w];
    p = a_pos + d;
    int lid = int(a_lid.x);
    if (lid >= 0) {
      vec4 l = u_lid[lid];
      float rim = mix(u_rim_dy[int(a_lid.y)], u_rim_dy[int(a_lid.z)], a_lid.w);
      float target = mix(l.x, l.y, a_lid_shape.z) + l.z * a_lid_shape.x - l.w * a_lid_shape.w;
      p.y += a_lid_shape.y * (target - rim);
    }
    int eye = int(a_eye.x);
    if (eye >= 0) {
      vec3 out_ = p - u_eye_centre[eye];
      float dist = length(out_);
      float least = mix(a_eye.y, a_eye.z, u_eye_shut[eye]);
      if (dist < least && dist > 1e-9) p = u_eye_centre[eye] + out_ * (least / dist);
    }
    n = mix(a_nrm, jaw_rotation * a_nrm, J);
  } else if (u_kind == 2) {
    p = on_jaw;
    n = jaw_rotation * a_nrm;
  } else if (u_kind == 3) {
    p = mix(a_pos, on_jaw, a_follow.x);
    n = mix(a_nrm, jaw_rotation * a_nrm, a_follow.x);
  } else if (u_kind == 4 || u_kind == 5) {
    int eye = u_kind - 4;
    p = u_eye_centre[eye] + u_eye_turn[eye] * (a_pos - u_eye_centre[eye]);
    n = u_eye_turn[eye] * a_nrm;
  }
  if (share > 0.0 && abs(u_head.w) < 1.0) {
    vec4 q = head_share(share);
    p = u_pivot + rotate(q, p - u_pivot);
    n = rotate(q, n);
  }
  v_pos = p;
  gl_Position = u_mvp * vec4(p, 1.0);
  v_nrm = u_normal_matrix * n;
  v_uv = a_uv;
  v_col = a_col;
}
)";

const char* kFeedbackFragmentShader = R"(#version 300 es
precision mediump float;
out vec4 o_colour;
void main() { o_colour = vec4(1.0); }
)";

struct Program {
  GLuint id = 0;
  GLint mvp = -1, nmat = -1, kind = -1, control_d = -1, rim_dy = -1, jaw = -1, lid = -1, eye_centre = -1,
        eye_shut = -1, eye_turn = -1, head = -1, pivot = -1;
  GLint tex = -1, has_tex = -1, lit = -1, key_dir = -1, key_colour = -1, fill_dir = -1, fill_colour = -1, ambient = -1;

  Program(const char* fragment, const char* feedback) : id(link_program(kDeformVertexShader, fragment, feedback)) {
    auto at = [&](const char* name) { return glGetUniformLocation(id, name); };
    mvp = at("u_mvp");
    nmat = at("u_normal_matrix");
    kind = at("u_kind");
    control_d = at("u_control_d");
    rim_dy = at("u_rim_dy");
    jaw = at("u_jaw");
    lid = at("u_lid");
    eye_centre = at("u_eye_centre");
    eye_shut = at("u_eye_shut");
    eye_turn = at("u_eye_turn");
    head = at("u_head");
    pivot = at("u_pivot");
    tex = at("u_tex");
    has_tex = at("u_has_tex");
    lit = at("u_lit");
    key_dir = at("u_key_dir");
    key_colour = at("u_key_colour");
    fill_dir = at("u_fill_dir");
    fill_colour = at("u_fill_colour");
    ambient = at("u_ambient");
  }
  ~Program() { glDeleteProgram(id); }
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
};

// The three programs of one Renderer's context, shared by its DeformedMeshes (linking
// costs tens of ms on llvmpipe); freed with the last of them, which dies before the
// Renderer (face_deform.h), so an address reused by a later Renderer finds none.
struct Programs {
  Program surface{kFragmentShader, nullptr};
  Program coverage{kCoverageFragmentShader, nullptr};
  Program feedback{kFeedbackFragmentShader, "v_pos"};
};

std::shared_ptr<Programs> programs_for(const Renderer* renderer) {
  static std::mutex mutex;  // Renderers live on several threads (the plugin's render threads)
  const std::lock_guard lock(mutex);
  static std::map<const Renderer*, std::weak_ptr<Programs>> cache;
  if (auto p = cache[renderer].lock()) return p;
  auto p = std::make_shared<Programs>();
  cache[renderer] = p;
  return p;
}

void set_state(const Program& p, DeformKind kind, const DeformState& s) {
  if (s.control_d.size() > static_cast<size_t>(kMaxDeformControls))
    throw Error("render: deform state: " + std::to_string(s.control_d.size()) + " controls, the shader takes " +
                std::to_string(kMaxDeformControls));
  if (s.rim_dy.size() > static_cast<size_t>(kMaxRimSlots))
    throw Error("render: deform state: " + std::to_string(s.rim_dy.size()) + " rim slots, the shader takes " +
                std::to_string(kMaxRimSlots));
  glUniform1i(p.kind, static_cast<GLint>(kind));
  if (!s.control_d.empty())
    glUniform3fv(p.control_d, static_cast<GLsizei>(s.control_d.size()), glm::value_ptr(s.control_d[0]));
  if (!s.rim_dy.empty()) glUniform1fv(p.rim_dy, static_cast<GLsizei>(s.rim_dy.size()), s.rim_dy.data());
  glUniformMatrix4fv(p.jaw, 1, GL_FALSE, glm::value_ptr(s.jaw));
  glUniform4fv(p.lid, 4, glm::value_ptr(s.lid[0]));
  glUniform3fv(p.eye_centre, 2, glm::value_ptr(s.eye_centre[0]));
  glUniform1fv(p.eye_shut, 2, s.eye_shut.data());
  glUniformMatrix3fv(p.eye_turn, 2, GL_FALSE, glm::value_ptr(s.eye_turn[0]));
  const glm::vec4 q(s.head.x, s.head.y, s.head.z, s.head.w);
  glUniform4fv(p.head, 1, glm::value_ptr(q));
  glUniform3fv(p.pivot, 1, glm::value_ptr(s.spine_pivot));
}

}  // namespace

void DeformAttributes::validate(const std::string& name, size_t n) const {
  auto check = [&](size_t size, const char* field, bool required) {
    if ((required || size != 0) && size != n)
      throw Error("deformed mesh '" + name + "': " + std::to_string(size) + " " + field + " for " + std::to_string(n) +
                  " vertices");
  };
  const bool skin = kind == DeformKind::Skin;
  check(control.size(), "control sets", skin);
  check(weight.size(), "weight sets", skin);
  check(jaw_follow.size(), "jaw_follow values", skin || kind == DeformKind::JawBlend);
  check(head_follow.size(), "head_follow values", skin);
  check(lid.size(), "lid entries", skin);
  check(lid_shape.size(), "lid_shape entries", skin);
  check(eye_clamp.size(), "eye_clamp entries", skin);
  for (size_t v = 0; v < control.size(); ++v)
    for (uint16_t c : control[v])
      if (c >= kMaxDeformControls)
        throw Error("deformed mesh '" + name + "': vertex " + std::to_string(v) + " names control " + std::to_string(c) +
                    " (the shader takes " + std::to_string(kMaxDeformControls) + ")");
  for (size_t v = 0; v < lid.size(); ++v) {
    const glm::vec4 l = lid[v];
    if (l.x >= 4 || (l.x >= 0 && (l.y < 0 || l.z < 0 || l.y >= kMaxRimSlots || l.z >= kMaxRimSlots)))
      throw Error("deformed mesh '" + name + "': vertex " + std::to_string(v) + " has lid/rim slots out of range");
  }
  for (size_t v = 0; v < eye_clamp.size(); ++v)
    if (eye_clamp[v].x >= 2) throw Error("deformed mesh '" + name + "': vertex " + std::to_string(v) + " names eye " +
                                         std::to_string(eye_clamp[v].x));
}

struct DeformedMesh::Gl {
  std::shared_ptr<Programs> programs;
  GLuint vao = 0;
  GLuint buffers[9] = {};  // positions, normals, uvs, controls, weights, follow, lid, lid_shape, eye
  GLuint ibo = 0, dynamic_ibo = 0, feedback = 0;
  GLsizei index_count = 0;
};

DeformedMesh::DeformedMesh(Renderer& renderer, const Mesh& neutral, const DeformAttributes& a)
    : renderer_(renderer), kind_(a.kind), vertex_count_(neutral.positions.size()), gl_(std::make_unique<Gl>()) {
  neutral.validate("deformed mesh");
  a.validate("deformed mesh", vertex_count_);
  if (neutral.normals.empty() || neutral.uvs.empty()) throw Error("deformed mesh: the neutral mesh needs normals and uvs");
  renderer_.make_current();
  Gl& g = *gl_;
  g.programs = programs_for(&renderer_);
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(9, g.buffers);
  auto upload = [&](int slot, const void* data, size_t bytes) {
    glBindBuffer(GL_ARRAY_BUFFER, g.buffers[slot]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), data, GL_STATIC_DRAW);
  };
  auto floats = [&](GLuint location, int comps, GLsizei stride, size_t offset) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, comps, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offset));
  };
  const size_t n = vertex_count_;
  upload(0, neutral.positions.data(), n * sizeof(glm::vec3));
  floats(0, 3, 0, 0);
  upload(1, neutral.normals.data(), n * sizeof(glm::vec3));
  floats(1, 3, 0, 0);
  upload(2, neutral.uvs.data(), n * sizeof(glm::vec2));
  floats(2, 2, 0, 0);
  // 3 (vertex colour) stays a constant: heads have none.
  if (!a.control.empty()) {
    upload(3, a.control.data(), n * sizeof(a.control[0]));
    for (GLuint k = 0; k < 2; ++k) {
      glEnableVertexAttribArray(4 + k);
      glVertexAttribIPointer(4 + k, 4, GL_UNSIGNED_SHORT, sizeof(a.control[0]),
                             reinterpret_cast<const void*>(k * 4 * sizeof(uint16_t)));
    }
    upload(4, a.weight.data(), n * sizeof(a.weight[0]));
    floats(6, 4, sizeof(a.weight[0]), 0);
    floats(7, 4, sizeof(a.weight[0]), 4 * sizeof(float));
  }
  if (!a.jaw_follow.empty()) {
    std::vector<glm::vec2> follow(n);
    for (size_t v = 0; v < n; ++v) follow[v] = {a.jaw_follow[v], a.head_follow.empty() ? 1.0f : a.head_follow[v]};
    upload(5, follow.data(), n * sizeof(glm::vec2));
    floats(8, 2, 0, 0);
  }
  if (!a.lid.empty()) {
    upload(6, a.lid.data(), n * sizeof(glm::vec4));
    floats(9, 4, 0, 0);
    upload(7, a.lid_shape.data(), n * sizeof(glm::vec4));
    floats(10, 4, 0, 0);
    upload(8, a.eye_clamp.data(), n * sizeof(glm::vec4));
    floats(11, 4, 0, 0);
  }
  glGenBuffers(1, &g.ibo);
  glGenBuffers(1, &g.dynamic_ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(neutral.indices.size() * sizeof(uint32_t)),
               neutral.indices.data(), GL_STATIC_DRAW);
  g.index_count = static_cast<GLsizei>(neutral.indices.size());
  glBindVertexArray(0);
  check_gl("uploading a deformed mesh");
}

DeformedMesh::~DeformedMesh() {
  try {
    renderer_.make_current();
    glDeleteVertexArrays(1, &gl_->vao);
    glDeleteBuffers(9, gl_->buffers);
    glDeleteBuffers(1, &gl_->ibo);
    glDeleteBuffers(1, &gl_->dynamic_ibo);
    if (gl_->feedback) glDeleteBuffers(1, &gl_->feedback);
    gl_->programs.reset();
  } catch (...) {  // never throw from a destructor
  }
}

DeformKind DeformedMesh::kind() const { return kind_; }
size_t DeformedMesh::vertex_count() const { return vertex_count_; }

namespace {
// The constants of the attributes a kind has no array for (generic attribute values
// are context state, not vertex-array state, so they are set every draw).
void set_constant_attributes(const DeformedMesh& mesh, bool has_skin_arrays, bool has_follow_array) {
  glVertexAttrib4f(3, 1, 1, 1, 1);
  if (!has_skin_arrays) {
    glVertexAttribI4ui(4, 0, 0, 0, 0);
    glVertexAttribI4ui(5, 0, 0, 0, 0);
    glVertexAttrib4f(6, 0, 0, 0, 0);
    glVertexAttrib4f(7, 0, 0, 0, 0);
    glVertexAttrib4f(9, -1, 0, 0, 0);
    glVertexAttrib4f(10, 0, 0, 0, 0);
    glVertexAttrib4f(11, -1, 0, 0, 0);
  }
  if (!has_follow_array) glVertexAttrib4f(8, 0, 1, 0, 0);
  (void)mesh;
}
}  // namespace

void DeformDraw::draw(const DeformedMesh& mesh, const DeformState& state, const DrawUniforms& u,
                      const std::vector<uint32_t>* indices, bool coverage) {
  const DeformedMesh::Gl& g = *mesh.gl_;
  const Program& p = coverage ? g.programs->coverage : g.programs->surface;
  glUseProgram(p.id);
  glBindVertexArray(g.vao);
  set_constant_attributes(mesh, mesh.kind_ == DeformKind::Skin, mesh.kind_ == DeformKind::Skin || mesh.kind_ == DeformKind::JawBlend);
  set_state(p, mesh.kind_, state);
  glUniformMatrix4fv(p.mvp, 1, GL_FALSE, glm::value_ptr(u.mvp));
  if (!coverage) {
    glUniformMatrix3fv(p.nmat, 1, GL_FALSE, glm::value_ptr(u.normal_matrix));
    glUniform1i(p.tex, 0);
    glUniform1i(p.has_tex, u.textured ? 1 : 0);
    glUniform1i(p.lit, u.lit ? 1 : 0);
    glUniform3fv(p.key_dir, 1, glm::value_ptr(u.key_dir));
    glUniform3fv(p.key_colour, 1, glm::value_ptr(u.key_colour));
    glUniform3fv(p.fill_dir, 1, glm::value_ptr(u.fill_dir));
    glUniform3fv(p.fill_colour, 1, glm::value_ptr(u.fill_colour));
    glUniform3fv(p.ambient, 1, glm::value_ptr(u.ambient));
  }
  GLsizei count = g.index_count;
  if (indices) {
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.dynamic_ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices->size() * sizeof(uint32_t)), indices->data(),
                 GL_STREAM_DRAW);
    count = static_cast<GLsizei>(indices->size());
  } else {
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  }
  if (count > 0) glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
  // The vertex array remembers its element buffer: leave it on the static one.
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
}

std::vector<glm::vec3> DeformedMesh::pose_on_gpu(const DeformState& state) const {
  renderer_.make_current();
  Gl& g = *gl_;
  const Program& p = g.programs->feedback;
  const auto n = static_cast<GLsizei>(vertex_count_);
  if (!g.feedback) glGenBuffers(1, &g.feedback);
  glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, g.feedback);
  glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, static_cast<GLsizeiptr>(vertex_count_ * sizeof(glm::vec3)), nullptr,
               GL_STREAM_READ);
  glUseProgram(p.id);
  glBindVertexArray(g.vao);
  set_constant_attributes(*this, kind_ == DeformKind::Skin, kind_ == DeformKind::Skin || kind_ == DeformKind::JawBlend);
  set_state(p, kind_, state);
  const glm::mat4 identity(1.0f);
  glUniformMatrix4fv(p.mvp, 1, GL_FALSE, glm::value_ptr(identity));
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, g.feedback);
  glEnable(GL_RASTERIZER_DISCARD);
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, n);
  glEndTransformFeedback();
  glDisable(GL_RASTERIZER_DISCARD);
  std::vector<glm::vec3> out(vertex_count_);
  const void* mapped = glMapBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0,
                                        static_cast<GLsizeiptr>(vertex_count_ * sizeof(glm::vec3)), GL_MAP_READ_BIT);
  if (!mapped) throw Error("render: cannot map the transform feedback buffer");
  std::memcpy(out.data(), mapped, out.size() * sizeof(glm::vec3));
  glUnmapBuffer(GL_TRANSFORM_FEEDBACK_BUFFER);
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
  glBindVertexArray(0);
  check_gl("reading back deformed positions");
  return out;
}

}  // namespace faceover::render
