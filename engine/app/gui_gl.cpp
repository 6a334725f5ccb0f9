#include "vsnet/app/gui_gl.h"

#include <cmath>
#include <cstddef>

namespace vsnet::gl {
namespace {

using Eigen::Vector3f;

constexpr float kPi = 3.14159265358979f;

// ---------------------------------------------------------------- shaders
const char* kLitVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 instance_centre;
layout(location = 3) in vec3 instance_size;
uniform mat4 model;
uniform mat3 normal_matrix;
uniform mat4 view_projection;
uniform int instanced;
out vec3 world_position;
out vec3 world_normal;
void main() {
  vec4 w;
  if (instanced == 1) {
    w = vec4(position * instance_size + instance_centre, 1.0);
    world_normal = normal;
  } else {
    w = model * vec4(position, 1.0);
    world_normal = normal_matrix * normal;
  }
  world_position = w.xyz;
  gl_Position = view_projection * w;
})";

// A key light from the camera's upper side, a cool fill, and a sky/ground
// hemisphere ambient: reads as a lit workcell without shadows.
const char* kLitFragment = R"(#version 330 core
in vec3 world_position;
in vec3 world_normal;
uniform vec3 colour;
uniform float alpha;
uniform vec3 eye;
uniform vec3 key_direction;
out vec4 fragment;
void main() {
  vec3 n = normalize(world_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(eye - world_position);
  vec3 l = normalize(key_direction);
  vec3 fill = normalize(vec3(-0.6, 0.5, 0.3));
  float hemi = 0.5 + 0.5 * n.z;
  vec3 ambient = mix(vec3(0.16, 0.15, 0.14), vec3(0.36, 0.38, 0.42), hemi);
  float key = max(dot(n, l), 0.0);
  float f = max(dot(n, fill), 0.0) * 0.25;
  float spec = pow(max(dot(n, normalize(l + v)), 0.0), 40.0) * 0.30;
  float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.12;
  vec3 c = colour * (ambient + 0.72 * key + f) + vec3(spec + rim);
  fragment = vec4(c, alpha);
})";

// The line and texture programs draw a position with one attribute
// (location 1, of `attribute_type`) passed through to the fragment shader
// as `vertex_attribute`.
std::string pass_through_vertex(const std::string& attribute_type) {
  return "#version 330 core\n"
         "layout(location = 0) in vec3 position;\n"
         "layout(location = 1) in " + attribute_type + " value;\n"
         "uniform mat4 view_projection;\n"
         "out " + attribute_type + " vertex_attribute;\n"
         "void main() {\n"
         "  vertex_attribute = value;\n"
         "  gl_Position = view_projection * vec4(position, 1.0);\n"
         "}";
}

const char* kLineFragment = R"(#version 330 core
in vec4 vertex_attribute;
out vec4 fragment;
void main() { fragment = vertex_attribute; })";

const char* kTextureFragment = R"(#version 330 core
in vec2 vertex_attribute;
uniform sampler2D image;
uniform float alpha;
out vec4 fragment;
void main() { fragment = vec4(texture(image, vertex_attribute).rgb, alpha); })";

// A full-viewport triangle with a vertical gradient, no vertex buffer.
const char* kBackgroundVertex = R"(#version 330 core
out float height;
void main() {
  vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  height = 0.5 * (p.y + 1.0);
  gl_Position = vec4(p, 0.999, 1.0);
})";

const char* kBackgroundFragment = R"(#version 330 core
in float height;
out vec4 fragment;
void main() {
  vec3 bottom = vec3(0.085, 0.090, 0.105);
  vec3 top = vec3(0.20, 0.22, 0.26);
  fragment = vec4(mix(bottom, top, clamp(height, 0.0, 1.0)), 1.0);
})";

// True when `object`'s `status` (GL_COMPILE_STATUS of a shader,
// GL_LINK_STATUS of a program) is set; else false with `error` = `what` and
// GL's info log. `get_iv` and `get_log` are the shader or the program
// queries.
template <class GetIv, class GetLog>
bool succeeded(GLuint object, GLenum status, GetIv get_iv, GetLog get_log, const char* what, std::string& error) {
  GLint ok = 0;
  get_iv(object, status, &ok);
  if (ok) return true;
  char log[2048];
  get_log(object, sizeof log, nullptr, log);
  error = std::string(what) + log;
  return false;
}

GLuint compile(GLenum type, const char* source, std::string& error) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  if (!succeeded(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, "shader: ", error)) {
    glDeleteShader(shader);
    return 0;
  }
  return shader;
}

GLuint link_program(const char* vertex, const char* fragment, std::string& error) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex, error);
  if (!vs) return 0;
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, error);
  if (!fs) return 0;
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  return succeeded(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, "shader link: ", error) ? program
                                                                                                         : 0;
}

}  // namespace

bool Programs::build(std::string& error) {
  lit = link_program(kLitVertex, kLitFragment, error);
  line = lit ? link_program(pass_through_vertex("vec4").c_str(), kLineFragment, error) : 0;
  texture = line ? link_program(pass_through_vertex("vec2").c_str(), kTextureFragment, error) : 0;
  background = texture ? link_program(kBackgroundVertex, kBackgroundFragment, error) : 0;
  return background != 0;
}

// ---------------------------------------------------------------- meshes

MeshData sphere_mesh(int slices, int stacks) {
  MeshData m;
  auto point = [&](int i, int j) {
    const float theta = kPi * static_cast<float>(j) / static_cast<float>(stacks);
    const float phi = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(slices);
    return Vector3f(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  };
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const Vector3f a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
      m.add(a, a), m.add(d, d), m.add(c, c);
      m.add(a, a), m.add(c, c), m.add(b, b);
    }
  return m;
}

MeshData cylinder_mesh(int slices, bool caps) {
  MeshData m;
  for (int i = 0; i < slices; ++i) {
    const float a0 = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(slices);
    const float a1 = 2.0f * kPi * static_cast<float>(i + 1) / static_cast<float>(slices);
    const Vector3f n0(std::cos(a0), std::sin(a0), 0), n1(std::cos(a1), std::sin(a1), 0);
    const Vector3f lo0 = n0 - Vector3f(0, 0, 0.5f), hi0 = n0 + Vector3f(0, 0, 0.5f);
    const Vector3f lo1 = n1 - Vector3f(0, 0, 0.5f), hi1 = n1 + Vector3f(0, 0, 0.5f);
    m.add(lo0, n0), m.add(lo1, n1), m.add(hi1, n1);
    m.add(lo0, n0), m.add(hi1, n1), m.add(hi0, n0);
    if (caps) {
      const Vector3f up(0, 0, 1), down(0, 0, -1);
      m.add(Vector3f(0, 0, 0.5f), up), m.add(hi0, up), m.add(hi1, up);
      m.add(Vector3f(0, 0, -0.5f), down), m.add(lo1, down), m.add(lo0, down);
    }
  }
  return m;
}

MeshData box_mesh() {
  MeshData m;
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {-1.0f, 1.0f}) {
      Vector3f n = Vector3f::Zero();
      n[axis] = sign;
      const Vector3f u = Vector3f::Unit((axis + 1) % 3) * 0.5f, w = Vector3f::Unit((axis + 2) % 3) * 0.5f;
      const Vector3f c = n * 0.5f;
      const Vector3f a = c - u - w, b = c + u - w, cc = c + u + w, d = c - u + w;
      m.add(a, n), m.add(b, n), m.add(cc, n);
      m.add(a, n), m.add(cc, n), m.add(d, n);
    }
  return m;
}


void float_attribute(GLuint index, int components, int stride_floats, int offset_floats) {
  glEnableVertexAttribArray(index);
  glVertexAttribPointer(index, components, GL_FLOAT, GL_FALSE, stride_floats * static_cast<GLsizei>(sizeof(float)),
                        reinterpret_cast<void*>(static_cast<std::size_t>(offset_floats) * sizeof(float)));
}

void create_bound_vertex_array(GLuint& vao, GLuint& vbo) {
  glGenVertexArrays(1, &vao);
  glGenBuffers(1, &vbo);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
}

namespace {

// Two vec3 attributes, `first` and `first + 1`, interleaved 6 floats a
// record in the bound buffer: a mesh's position + normal, or a box
// instance's centre + size.
void vec3_pair_attributes(GLuint first) {
  float_attribute(first, 3, 6, 0);
  float_attribute(first + 1, 3, 6, 3);
}

}  // namespace

Mesh upload(const MeshData& data) {
  Mesh mesh;
  create_bound_vertex_array(mesh.vao, mesh.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.v.size() * sizeof(float)), data.v.data(),
               GL_STATIC_DRAW);
  vec3_pair_attributes(0);
  glBindVertexArray(0);
  mesh.count = static_cast<GLsizei>(data.v.size() / 6);
  return mesh;
}

void BoxInstances::release() {
  if (vbo) glDeleteBuffers(1, &vbo);
  if (vao) glDeleteVertexArrays(1, &vao);
  *this = BoxInstances();
}

BoxInstances upload_boxes(const Mesh& box, const std::vector<float>& centre_size) {
  BoxInstances inst;
  inst.count = static_cast<GLsizei>(centre_size.size() / 6);
  if (inst.count == 0) return inst;
  create_bound_vertex_array(inst.vao, inst.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, box.vbo);
  vec3_pair_attributes(0);
  glBindBuffer(GL_ARRAY_BUFFER, inst.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(centre_size.size() * sizeof(float)),
               centre_size.data(), GL_STATIC_DRAW);
  vec3_pair_attributes(2);
  glVertexAttribDivisor(2, 1);
  glVertexAttribDivisor(3, 1);
  glBindVertexArray(0);
  return inst;
}

}  // namespace vsnet::gl
