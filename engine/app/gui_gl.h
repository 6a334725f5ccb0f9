#pragma once
// The GL objects the renderer draws with: its shader programs and its unit
// meshes (sphere, cylinder, box; instanced boxes for voxels and OctoMap
// leaves). Needs a current OpenGL 3.3 core context.

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vsnet::gl {

/// The four programs: lit meshes (optionally instanced), coloured lines,
/// a textured quad, the background gradient. False with `error` on failure.
struct Programs {
  GLuint lit = 0, line = 0, texture = 0, background = 0;
  bool build(std::string& error);
};

/// Enables attribute `index` of the bound vertex array: `components` floats
/// at `offset_floats` into records of `stride_floats` floats of the bound
/// GL_ARRAY_BUFFER.
void float_attribute(GLuint index, int components, int stride_floats, int offset_floats);
/// Generates a vertex array and a buffer and leaves both bound.
void create_bound_vertex_array(GLuint& vao, GLuint& vbo);

/// Interleaved position + normal triangles.
struct MeshData {
  std::vector<float> v;
  void add(const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
    v.insert(v.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
  }
};

MeshData sphere_mesh(int slices, int stacks);  // radius 1
MeshData cylinder_mesh(int slices, bool caps);  // radius 1, z in [-0.5, 0.5]
MeshData box_mesh();                            // the unit cube [-0.5, 0.5]^3

struct Mesh {
  GLuint vao = 0, vbo = 0;
  GLsizei count = 0;
};
Mesh upload(const MeshData& data);

/// Axis-aligned boxes drawn in one call: occupied voxels, OctoMap leaves.
struct BoxInstances {
  GLuint vao = 0, vbo = 0;
  GLsizei count = 0;
  void release();
};
/// `centre_size`: 6 floats a box (centre [m], full size [m]), drawn with `box`.
BoxInstances upload_boxes(const Mesh& box, const std::vector<float>& centre_size);

}  // namespace vsnet::gl
