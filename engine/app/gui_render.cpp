#include "vsnet/app/gui_render.h"

#include <stb/stb_image_write.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "vsnet/app/gui_gl.h"
#include "vsnet/app/gui_session.h"
#include "vsnet/geometry/distance.h"
#include "vsnet/model/robot_model.h"
#include "vsnet/runner/setup.h"
#include "vsnet/runner/world_setup.h"
#include "vsnet/world/distance_field.h"

namespace vsnet {
namespace {

using Eigen::Matrix3f;
using Eigen::Matrix4f;
using Eigen::Vector3f;
using Eigen::Vector4f;

using gl::BoxInstances;
using gl::Mesh;

// ---------------------------------------------------------------- colours
const Vector3f kRobotWhite{0.90f, 0.90f, 0.88f};
const Vector3f kRobotDark{0.26f, 0.27f, 0.30f};
const Vector3f kContactRed{0.95f, 0.12f, 0.10f};
// Translucent enough that the robot shows through an obstacle in front of it.
constexpr float kObstacleAlpha = 0.5f;
// OctoMap leaves draw only their nearest faces (depth writes on): a little more opaque.
constexpr float kOctomapAlpha = 0.7f;
const Vector3f kVoxel{0.30f, 0.52f, 0.80f};
const Vector3f kGround{0.20f, 0.21f, 0.23f};
const Vector4f kWaypoint{1.00f, 0.78f, 0.20f, 1.0f};
const Vector4f kCurve{0.25f, 0.85f, 0.95f, 1.0f};
const Vector4f kTrace{0.95f, 0.35f, 0.85f, 1.0f};

Matrix4f look_at(const Vector3f& eye, const Vector3f& target, const Vector3f& up) {
  const Vector3f f = (target - eye).normalized();
  const Vector3f s = f.cross(up).normalized();
  const Vector3f u = s.cross(f);
  Matrix4f m = Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

// Each obstacle's shapes where they are at time t [s] of the run, as the
// engine places them (MovingWorld::displacement of the same motions).
Eigen::Isometry3d obstacle_displacement(const std::vector<ObstacleMotion>& motions, std::size_t index, double t) {
  return index < motions.size() ? motions[index].displacement(t) : Eigen::Isometry3d::Identity();
}

// The box around an obstacle's shapes moved by `moved`; each shape's own box
// into `parts` when given.
Eigen::AlignedBox3f placed_box(const Obstacle& obstacle, const Eigen::Isometry3d& moved,
                               std::vector<Eigen::AlignedBox3f>* parts) {
  Eigen::AlignedBox3f box;
  for (const Shape& shape : obstacle.shapes) {
    Shape placed = shape;
    placed.pose = moved * shape.pose;
    const Eigen::AlignedBox3d b = world_aabb(placed);
    const Eigen::AlignedBox3f part(b.min().cast<float>(), b.max().cast<float>());
    box.extend(part);
    if (parts) parts->push_back(part);
  }
  return box;
}

}  // namespace

Vector3f heat_colour(float x) {
  // dark red (at an obstacle) -> orange -> yellow -> teal -> deep blue (far)
  static const std::array<Vector3f, 5> stops{Vector3f(0.55f, 0.03f, 0.05f), Vector3f(0.93f, 0.36f, 0.10f),
                                             Vector3f(0.98f, 0.85f, 0.25f), Vector3f(0.20f, 0.70f, 0.65f),
                                             Vector3f(0.12f, 0.22f, 0.55f)};
  x = std::clamp(x, 0.0f, 1.0f) * 4.0f;
  const int i = std::min(3, static_cast<int>(x));
  return stops[i] + (stops[i + 1] - stops[i]) * (x - static_cast<float>(i));
}

Vector3f obstacle_colour(std::size_t index) {
  // hues apart from the robot's off-white and the handles' blue
  static const std::array<Vector3f, 8> palette{
      Vector3f(0.88f, 0.48f, 0.22f), Vector3f(0.18f, 0.70f, 0.62f), Vector3f(0.62f, 0.42f, 0.86f),
      Vector3f(0.55f, 0.76f, 0.22f), Vector3f(0.90f, 0.34f, 0.52f), Vector3f(0.90f, 0.74f, 0.16f),
      Vector3f(0.80f, 0.28f, 0.22f), Vector3f(0.30f, 0.62f, 0.34f)};
  return palette[index % palette.size()];
}

// ---------------------------------------------------------------- camera

Vector3f Camera::eye() const {
  return target + distance * Vector3f(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                                      std::sin(pitch));
}

Matrix4f Camera::view() const { return look_at(eye(), target, Vector3f::UnitZ()); }

Matrix4f Camera::projection(float aspect) const {
  const float near = 0.02f, far = 50.0f;
  const float f = 1.0f / std::tan(0.5f * fov_y);
  Matrix4f p = Matrix4f::Zero();
  p(0, 0) = f / aspect;
  p(1, 1) = f;
  p(2, 2) = (far + near) / (near - far);
  p(2, 3) = 2.0f * far * near / (near - far);
  p(3, 2) = -1.0f;
  return p;
}

void Camera::orbit(float dx, float dy) {
  yaw -= dx * 0.008f;
  pitch = std::clamp(pitch + dy * 0.008f, -1.45f, 1.55f);
}

void Camera::pan(float dx, float dy, float viewport_h) {
  const Vector3f f = (target - eye()).normalized();
  const Vector3f s = f.cross(Vector3f::UnitZ()).normalized();
  const Vector3f u = s.cross(f);
  // one pixel at the target's depth
  const float scale = 2.0f * distance * std::tan(0.5f * fov_y) / std::max(1.0f, viewport_h);
  target += (-dx * s + dy * u) * scale;
}

void Camera::zoom(float wheel_steps) { distance = std::clamp(distance * std::pow(0.88f, wheel_steps), 0.15f, 20.0f); }

// ---------------------------------------------------------------- renderer

struct Renderer::Impl {
  gl::Programs programs;
  GLuint lit = 0, line = 0, texture = 0, background = 0;  // programs', for short
  GLuint empty_vao = 0, line_vao = 0, line_vbo = 0, quad_vao = 0, quad_vbo = 0, heat_texture = 0;
  Mesh sphere, cylinder, cylinder_open, box;
  std::vector<float> lines;  // position (3) + colour (4) per vertex

  // caches, rebuilt when the session's Simulation changes
  int generation = -1;
  std::size_t task = 0;
  std::vector<BoxInstances> obstacle_boxes;  // per obstacle (OctoMap ones only)
  std::vector<ObstacleMotion> motions;       // of the running scenario, per obstacle
  std::vector<ObstacleMark> marks;           // for the labels (static boxes kept)
  int marks_generation = -1;
  BoxInstances voxels;
  bool voxels_built = false;
  float heat_z = -1.0f, heat_max = -1.0f;
  Eigen::Vector3f heat_min = Vector3f::Zero(), heat_extent = Vector3f::Zero();
  std::vector<Vector3f> curve_points;

  Matrix4f view_projection = Matrix4f::Identity();
  Vector3f eye = Vector3f::Zero();

  ~Impl() {
    for (auto& b : obstacle_boxes) b.release();
    voxels.release();
  }

  void solid(const Mesh& mesh, const Eigen::Affine3f& model, const Vector3f& colour, float alpha = 1.0f) {
    glUniformMatrix4fv(glGetUniformLocation(lit, "model"), 1, GL_FALSE, model.matrix().data());
    const Matrix3f normal = model.linear().inverse().transpose();
    glUniformMatrix3fv(glGetUniformLocation(lit, "normal_matrix"), 1, GL_FALSE, normal.data());
    glUniform3fv(glGetUniformLocation(lit, "colour"), 1, colour.data());
    glUniform1f(glGetUniformLocation(lit, "alpha"), alpha);
    glBindVertexArray(mesh.vao);
    glDrawArrays(GL_TRIANGLES, 0, mesh.count);
  }

  void shape(const Shape& s, const Eigen::Isometry3d& parent, const Vector3f& colour,
             const Vector3f& offset = Vector3f::Zero(), float alpha = 1.0f) {
    Eigen::Affine3f pose = (parent * s.pose).cast<float>();
    pose.pretranslate(offset);
    const float r = static_cast<float>(s.radius), len = static_cast<float>(s.length);
    switch (s.type) {
      case Shape::Type::Sphere:
        solid(sphere, pose * Eigen::Scaling(r), colour, alpha);
        break;
      case Shape::Type::Capsule:
        solid(cylinder_open, pose * Eigen::Scaling(r, r, len), colour, alpha);
        solid(sphere, pose * Eigen::Translation3f(0, 0, 0.5f * len) * Eigen::Scaling(r), colour, alpha);
        solid(sphere, pose * Eigen::Translation3f(0, 0, -0.5f * len) * Eigen::Scaling(r), colour, alpha);
        break;
      case Shape::Type::Cylinder:
        solid(cylinder, pose * Eigen::Scaling(r, r, len), colour, alpha);
        break;
      case Shape::Type::Box:
        solid(box, pose * Eigen::Scaling(Vector3f(s.size.cast<float>())), colour, alpha);
        break;
    }
  }

  void ball(const Vector3f& p, float radius, const Vector3f& colour, float alpha = 1.0f) {
    solid(sphere, Eigen::Affine3f(Eigen::Translation3f(p) * Eigen::Scaling(radius)), colour, alpha);
  }

  void segment(const Vector3f& a, const Vector3f& b, const Vector4f& c) {
    lines.insert(lines.end(), {a.x(), a.y(), a.z(), c.x(), c.y(), c.z(), c.w()});
    lines.insert(lines.end(), {b.x(), b.y(), b.z(), c.x(), c.y(), c.z(), c.w()});
  }

  void axes(const Eigen::Isometry3d& pose, float length, float alpha = 1.0f) {
    const Vector3f o = pose.translation().cast<float>();
    const Matrix3f r = pose.linear().cast<float>();
    segment(o, o + length * r.col(0), Vector4f(0.95f, 0.25f, 0.22f, alpha));
    segment(o, o + length * r.col(1), Vector4f(0.35f, 0.90f, 0.30f, alpha));
    segment(o, o + length * r.col(2), Vector4f(0.30f, 0.50f, 1.00f, alpha));
  }

  void flush_lines(float width) {
    if (lines.empty()) return;
    glUseProgram(line);
    glUniformMatrix4fv(glGetUniformLocation(line, "view_projection"), 1, GL_FALSE, view_projection.data());
    glBindVertexArray(line_vao);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines.size() * sizeof(float)), lines.data(),
                 GL_STREAM_DRAW);
    glLineWidth(width);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(lines.size() / 7));
    lines.clear();
  }

  void use_lit() {
    glUseProgram(lit);
    glUniformMatrix4fv(glGetUniformLocation(lit, "view_projection"), 1, GL_FALSE, view_projection.data());
    glUniform3fv(glGetUniformLocation(lit, "eye"), 1, eye.data());
    glUniform1i(glGetUniformLocation(lit, "instanced"), 0);
  }

  void draw_instances(const BoxInstances& inst, const Vector3f& colour, float alpha = 1.0f) {
    if (inst.count == 0) return;
    glUniform1i(glGetUniformLocation(lit, "instanced"), 1);
    glUniform3fv(glGetUniformLocation(lit, "colour"), 1, colour.data());
    glUniform1f(glGetUniformLocation(lit, "alpha"), alpha);
    glBindVertexArray(inst.vao);
    glDrawArraysInstanced(GL_TRIANGLES, 0, box.count, inst.count);
    glUniform1i(glGetUniformLocation(lit, "instanced"), 0);
  }

  void rebuild(const GuiSession& session, const Simulation& sim, int new_generation) {
    for (auto& b : obstacle_boxes) b.release();
    obstacle_boxes.clear();
    motions = build_motions(session.running());
    // OctoMap obstacles have thousands of leaf boxes: one instanced call each
    for (const Obstacle& o : sim.obstacles()) {
      std::vector<float> data;
      if (o.shapes.size() > 16) {
        for (const Shape& s : o.shapes) {
          if (s.type != Shape::Type::Box) continue;
          const Eigen::Vector3d c = s.pose.translation();
          data.insert(data.end(), {float(c.x()), float(c.y()), float(c.z()), float(s.size.x()),
                                   float(s.size.y()), float(s.size.z())});
        }
      }
      obstacle_boxes.push_back(gl::upload_boxes(box, data));
    }
    voxels.release();
    voxels_built = false;
    heat_z = -1.0f;
    generation = new_generation;
    task = static_cast<std::size_t>(-1);
  }

  void build_voxels(const DistanceField& field) {
    const VoxelGrid& g = field.grid();
    const Eigen::Vector3i d = g.dims();
    std::vector<float> data;
    const float size = static_cast<float>(g.voxel_size()) * 0.92f;
    auto occ = [&](int i, int j, int k) {
      if (i < 0 || j < 0 || k < 0 || i >= d.x() || j >= d.y() || k >= d.z()) return false;
      return g.occupied(i, j, k);
    };
    constexpr std::size_t kMaxVoxels = 400000;
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i) {
          if (!g.occupied(i, j, k)) continue;
          // an enclosed voxel cannot be seen
          if (occ(i - 1, j, k) && occ(i + 1, j, k) && occ(i, j - 1, k) && occ(i, j + 1, k) &&
              occ(i, j, k - 1) && occ(i, j, k + 1))
            continue;
          if (data.size() / 6 >= kMaxVoxels) break;
          const Eigen::Vector3d c = g.centre({i, j, k});
          data.insert(data.end(), {float(c.x()), float(c.y()), float(c.z()), size, size, size});
        }
    voxels = gl::upload_boxes(box, data);
    voxels_built = true;
  }

  void build_heat(const DistanceField& field, float z, float max_distance) {
    const VoxelGrid& g = field.grid();
    const Eigen::Vector3i d = g.dims();
    const int k = std::clamp(g.voxel_of(Eigen::Vector3d(g.origin().x(), g.origin().y(), z)).z(), 0, d.z() - 1);
    std::vector<unsigned char> rgb(static_cast<std::size_t>(d.x()) * d.y() * 3);
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        const float dist = static_cast<float>(field.distance_at({i, j, k}));
        const Vector3f c = g.occupied(i, j, k) ? Vector3f(0.05f, 0.05f, 0.06f) : heat_colour(dist / max_distance);
        unsigned char* px = &rgb[(static_cast<std::size_t>(j) * d.x() + i) * 3];
        for (int ch = 0; ch < 3; ++ch) px[ch] = static_cast<unsigned char>(std::clamp(c[ch], 0.0f, 1.0f) * 255.0f);
      }
    if (!heat_texture) glGenTextures(1, &heat_texture);
    glBindTexture(GL_TEXTURE_2D, heat_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, d.x(), d.y(), 0, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    heat_min = g.origin().cast<float>();
    heat_extent = (g.dims().cast<double>() * g.voxel_size()).cast<float>();
    // the slice sits at the voxel layer's centre
    heat_min.z() = static_cast<float>(g.centre({0, 0, k}).z());
    heat_z = z;
    heat_max = max_distance;
  }

  void begin(const Camera& camera, const Viewport& vp);
  void draw_ground();
  void draw_robot(const Simulation& sim, double clock);
  void draw_obstacles(const GuiSession& session, const std::optional<Handle>& drag);
  void draw_motion_paths(const GuiSession& session);
  void draw_paths(const GuiSession& session, const ViewOptions& opt);
  void draw_frames(const GuiSession& session, const std::optional<Handle>& drag);
  void draw_clearance(const Clearance& cl);
  void draw_handles(const GuiSession& session, const std::optional<Handle>& drag, const std::string& hovered);

  void draw_heat() {
    const float x0 = heat_min.x(), y0 = heat_min.y(), x1 = x0 + heat_extent.x(), y1 = y0 + heat_extent.y();
    const float z = heat_min.z();
    const float quad[] = {x0, y0, z, 0, 0, x1, y0, z, 1, 0, x1, y1, z, 1, 1,
                          x0, y0, z, 0, 0, x1, y1, z, 1, 1, x0, y1, z, 0, 1};
    glUseProgram(texture);
    glUniformMatrix4fv(glGetUniformLocation(texture, "view_projection"), 1, GL_FALSE, view_projection.data());
    glUniform1f(glGetUniformLocation(texture, "alpha"), 0.62f);
    glUniform1i(glGetUniformLocation(texture, "image"), 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, heat_texture);
    glBindVertexArray(quad_vao);
    glBindBuffer(GL_ARRAY_BUFFER, quad_vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, 6);
  }
};

Renderer::Renderer() : impl_(new Impl) {}

Renderer::~Renderer() { delete impl_; }

bool Renderer::init(std::string& error) {
  Impl& r = *impl_;
  if (!r.programs.build(error)) return false;
  r.lit = r.programs.lit, r.line = r.programs.line, r.texture = r.programs.texture;
  r.background = r.programs.background;
  r.sphere = gl::upload(gl::sphere_mesh(28, 16));
  r.cylinder = gl::upload(gl::cylinder_mesh(32, true));
  r.cylinder_open = gl::upload(gl::cylinder_mesh(32, false));
  r.box = gl::upload(gl::box_mesh());
  glGenVertexArrays(1, &r.empty_vao);

  // lines: position + RGBA, 7 floats a vertex
  gl::create_bound_vertex_array(r.line_vao, r.line_vbo);
  gl::float_attribute(0, 3, 7, 0);
  gl::float_attribute(1, 4, 7, 3);

  // textured quads: position + uv, 5 floats a vertex
  gl::create_bound_vertex_array(r.quad_vao, r.quad_vbo);
  gl::float_attribute(0, 3, 5, 0);
  gl::float_attribute(1, 2, 5, 3);
  glBindVertexArray(0);
  const GLenum status = glGetError();
  if (status != GL_NO_ERROR) {
    error = "OpenGL error " + std::to_string(status) + " while setting up the renderer";
    return false;
  }
  return true;
}

std::vector<Handle> Renderer::handles(const GuiSession& session) {
  std::vector<Handle> out;
  if (!session.sim()) return out;
  auto v3 = [](const Vec3& v) { return Vector3f(float(v[0]), float(v[1]), float(v[2])); };
  const Scenario& s = session.edited();
  const std::size_t task = session.current_task();
  Handle goal;
  goal.name = "goal";
  goal.position = v3(s.tasks[task].goal.xyz);
  goal.rpy = v3(s.tasks[task].goal.rpy);
  goal.rpy_key = "tasks." + std::to_string(task) + ".goal.rpy";
  out.push_back(goal);
  for (std::size_t i = 0; i < s.world.obstacles.size(); ++i) {
    const ObstacleConfig& o = s.world.obstacles[i];
    if (o.kind == ObstacleConfig::Kind::Octomap) continue;
    Handle h;
    h.name = o.name;
    h.position = v3(o.pose.xyz);
    h.rpy = v3(o.pose.rpy);
    h.rpy_key = "world.obstacles." + std::to_string(i) + ".pose.rpy";
    out.push_back(h);
  }
  return out;
}

std::optional<Handle> Renderer::handle(const GuiSession& session, const std::string& name) {
  for (const Handle& h : handles(session))
    if (h.name == name) return h;
  return std::nullopt;
}

std::vector<ObstacleMark> Renderer::obstacle_marks(const GuiSession& session, bool with_parts) {
  std::vector<ObstacleMark> out;
  const Simulation* sim = session.sim();
  if (!sim) return out;
  const std::vector<ObstacleMotion> motions = build_motions(session.running());
  const auto& obstacles = sim->obstacles();
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    ObstacleMark mark;
    mark.name = obstacles[i].name;
    mark.colour = obstacle_colour(i);
    mark.moving = obstacles[i].movable;
    mark.box = placed_box(obstacles[i], obstacle_displacement(motions, i, sim->time()), with_parts ? &mark.parts : nullptr);
    out.push_back(mark);
  }
  return out;
}

const std::vector<ObstacleMark>& Renderer::marks(const GuiSession& session) const {
  Impl& r = *impl_;
  const Simulation* sim = session.sim();
  if (!sim) return r.marks = {};
  if (r.marks_generation != session.generation()) {
    r.marks = obstacle_marks(session);
    r.marks_generation = session.generation();
    return r.marks;
  }
  const std::vector<ObstacleMotion> motions = build_motions(session.running());
  const auto& obstacles = sim->obstacles();
  for (std::size_t i = 0; i < obstacles.size() && i < r.marks.size(); ++i) {
    if (!obstacles[i].movable) continue;
    r.marks[i].box = placed_box(obstacles[i], obstacle_displacement(motions, i, sim->time()), nullptr);
  }
  return r.marks;
}

Eigen::AlignedBox3f Renderer::scene_box(const GuiSession& session) {
  Eigen::AlignedBox3f box;
  const Simulation* sim = session.sim();
  if (!sim) return box;
  const Poses& poses = sim->link_poses();
  for (const Eigen::Isometry3d& pose : poses) box.extend(pose.translation().cast<float>());
  box.extend(Vector3f(box.min().x(), box.min().y(), 0.0f));  // the base stands on the ground
  const Scenario& s = session.running();
  const Eigen::AlignedBox3f map(Vector3f(float(s.map.bounds.min[0]), float(s.map.bounds.min[1]), float(s.map.bounds.min[2])),
                               Vector3f(float(s.map.bounds.max[0]), float(s.map.bounds.max[1]), float(s.map.bounds.max[2])));
  for (const ObstacleMark& m : obstacle_marks(session))
    if (!m.box.isEmpty()) {
      // a wall or table larger than the robot's workspace: only its part inside the map
      const Eigen::AlignedBox3f inside = m.box.intersection(map);
      if (!inside.isEmpty()) box.extend(inside);
    }
  for (const Handle& h : handles(session)) box.extend(h.position);
  return box;
}

std::vector<Vector3f> Handle::ring() const {
  constexpr int kPoints = 48;
  std::vector<Vector3f> points;
  for (int i = 0; i <= kPoints; ++i) {
    const float a = 2.0f * 3.14159265f * static_cast<float>(i) / kPoints;
    points.push_back(position + kRingRadius * Vector3f(std::cos(a), std::sin(a), 0.0f));
  }
  return points;
}

bool Renderer::project(const Vector3f& world, const Viewport& vp, int window_height, Eigen::Vector2f& pixel) const {
  const Vector4f c = view_projection_ * Vector4f(world.x(), world.y(), world.z(), 1.0f);
  if (c.w() <= 1e-6f) return false;
  const float nx = c.x() / c.w(), ny = c.y() / c.w();
  const float fx = static_cast<float>(vp.x) + (nx * 0.5f + 0.5f) * static_cast<float>(vp.width);
  const float fy = static_cast<float>(vp.y) + (ny * 0.5f + 0.5f) * static_cast<float>(vp.height);
  pixel = Eigen::Vector2f(fx, static_cast<float>(window_height) - fy);
  return true;
}

// ---------------------------------------------------------------- layers

void Renderer::Impl::begin(const Camera& camera, const Viewport& vp) {
  glViewport(vp.x, vp.y, vp.width, vp.height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(vp.x, vp.y, vp.width, vp.height);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(background);
  glBindVertexArray(empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_LINE_SMOOTH);
  const float aspect = static_cast<float>(vp.width) / static_cast<float>(std::max(1, vp.height));
  view_projection = camera.projection(aspect) * camera.view();
  eye = camera.eye();
  const Vector3f key = (camera.eye() - camera.target).normalized() + Vector3f(0.3f, 0.2f, 1.4f);
  use_lit();
  glUniform3fv(glGetUniformLocation(lit, "key_direction"), 1, key.data());
}

// A dark plate with a metric grid (0.1 m, 0.5 m majors) and the world axes.
void Renderer::Impl::draw_ground() {
  solid(box, Eigen::Affine3f(Eigen::Translation3f(0, 0, -0.0015f) * Eigen::Scaling(3.0f, 3.0f, 0.002f)), kGround);
  const float half = 1.5f;
  for (int i = -15; i <= 15; ++i) {
    const float x = 0.1f * static_cast<float>(i);
    const bool major = i % 5 == 0;
    const Vector4f c = major ? Vector4f(0.48f, 0.50f, 0.54f, 0.9f) : Vector4f(0.34f, 0.35f, 0.38f, 0.7f);
    segment(Vector3f(x, -half, 0.0005f), Vector3f(x, half, 0.0005f), c);
    segment(Vector3f(-half, x, 0.0005f), Vector3f(half, x, 0.0005f), c);
  }
  flush_lines(1.0f);
  axes(Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.001)), 0.15f);
  flush_lines(2.0f);
}

// Capsules, white links and a dark hand; a link in contact flashes red.
void Renderer::Impl::draw_robot(const Simulation& sim, double clock) {
  use_lit();
  const RobotModel& model = sim.model();
  const Poses& poses = sim.link_poses();
  std::vector<char> touching(model.links().size(), 0);
  for (const Contact& c : sim.contacts())
    if (c.link_index >= 0 && c.link_index < static_cast<int>(touching.size())) touching[c.link_index] = 1;
  const float flash = 0.5f + 0.5f * static_cast<float>(std::sin(clock * 12.0));
  for (std::size_t i = 0; i < model.links().size() && i < poses.size(); ++i) {
    const Link& link = model.links()[i];
    const auto& shapes = link.visual.empty() ? link.collision : link.visual;
    const bool dark = link.name.find("hand") != std::string::npos || link.name.find("finger") != std::string::npos;
    Vector3f colour = dark ? kRobotDark : kRobotWhite;
    if (touching[i]) colour = colour + (kContactRed - colour) * (0.55f + 0.45f * flash);
    for (const Shape& s : shapes) shape(s, poses[i], colour);
  }
}

// The obstacles, each in its colour and translucent (the robot shows through
// one in front of it), moving ones where they are at the run's time, and a
// ghost of the one being dragged where it will go.
void Renderer::Impl::draw_obstacles(const GuiSession& session, const std::optional<Handle>& drag) {
  const Simulation& sim = *session.sim();
  const auto& obstacles = sim.obstacles();
  use_lit();
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    if (i < obstacle_boxes.size() && obstacle_boxes[i].count > 0) {
      draw_instances(obstacle_boxes[i], obstacle_colour(i), kOctomapAlpha);
      continue;
    }
    const Eigen::Isometry3d moved = obstacle_displacement(motions, i, sim.time());
    // no depth writes: what lies behind (robot, path, other obstacles) stays visible
    glDepthMask(GL_FALSE);
    for (const Shape& s : obstacles[i].shapes) shape(s, moved, obstacle_colour(i), Vector3f::Zero(), kObstacleAlpha);
    // where the net last saw a moving obstacle (its camera's frame rate and
    // latency, the `perception` block), when that lags the truth: a faint ghost
    const auto& seen = sim.world().obstacles;
    if (obstacles[i].movable && i < seen.size() &&
        (seen[i].pose.translation() - moved.translation()).norm() > 0.005)
      for (const Shape& s : obstacles[i].shapes) shape(s, seen[i].pose, obstacle_colour(i), Vector3f::Zero(), 0.15f);
    glDepthMask(GL_TRUE);
  }
  if (!drag || drag->name == "goal") return;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    if (obstacles[i].name != drag->name) continue;
    for (const auto& o : session.running().world.obstacles) {
      if (o.name != drag->name) continue;
      // where it will go: moved to the handle, turned about z by the change of yaw
      const Eigen::Vector3d from(o.pose.xyz[0], o.pose.xyz[1], o.pose.xyz[2]);
      const Eigen::Isometry3d ghost(Eigen::Translation3d(drag->position.cast<double>()) *
                                    Eigen::AngleAxisd(drag->rpy.z() - o.pose.rpy[2], Eigen::Vector3d::UnitZ()) *
                                    Eigen::Translation3d(-from));
      for (const Shape& s : obstacles[i].shapes) shape(s, ghost, Vector3f(0.95f, 0.75f, 0.45f), Vector3f::Zero(), 0.45f);
    }
  }
}

// A moving obstacle's keyframe positions joined by a dotted line in its
// colour, from its start pose: where it is going.
void Renderer::Impl::draw_motion_paths(const GuiSession& session) {
  const auto& configs = session.running().world.obstacles;
  for (std::size_t i = 0; i < configs.size(); ++i) {
    if (!configs[i].moves()) continue;
    const Vector3f c = obstacle_colour(i);
    Vector3f from(float(configs[i].pose.xyz[0]), float(configs[i].pose.xyz[1]), float(configs[i].pose.xyz[2]));
    for (const Keyframe& k : configs[i].motion.keyframes) {
      const Vector3f to(float(k.xyz[0]), float(k.xyz[1]), float(k.xyz[2]));
      const int dashes = std::max(1, static_cast<int>((to - from).norm() / 0.02f));
      for (int d = 0; d < dashes; d += 2)
        segment(from + (to - from) * (float(d) / float(dashes)), from + (to - from) * (float(d + 1) / float(dashes)),
                Vector4f(c.x(), c.y(), c.z(), 0.9f));
      ball(to, 0.006f, c);
      from = to;
    }
  }
  flush_lines(1.5f);
}

// Waypoints, the spline and the tool trace.
void Renderer::Impl::draw_paths(const GuiSession& session, const ViewOptions& opt) {
  const Simulation& sim = *session.sim();
  const Path& path = sim.path();
  if (opt.waypoints)
    for (const auto& w : path.waypoints) ball(w.cast<float>(), 0.0042f, kWaypoint.head<3>());
  if (opt.curve && sim.curve()) {
    if (task != sim.task_index() || curve_points.empty()) {
      curve_points.clear();
      const Curve& c = *sim.curve();
      const int n = std::clamp(static_cast<int>(c.length() / 0.004) + 2, 2, 20000);
      for (int i = 0; i < n; ++i) curve_points.push_back(c.position(c.length() * i / (n - 1)).cast<float>());
      task = sim.task_index();
    }
    for (std::size_t i = 1; i < curve_points.size(); ++i) segment(curve_points[i - 1], curve_points[i], kCurve);
    flush_lines(2.5f);
  } else if (!sim.curve()) {
    curve_points.clear();
  }
  if (opt.trace) {
    const auto& tool = session.history().tool;
    for (std::size_t i = 1; i < tool.size(); ++i) segment(tool[i - 1], tool[i], kTrace);
    flush_lines(2.0f);
  }
  if (opt.waypoints && path.waypoints.size() > 1) {
    for (std::size_t i = 1; i < path.waypoints.size(); ++i)
      segment(path.waypoints[i - 1].cast<float>(), path.waypoints[i].cast<float>(), Vector4f(1.0f, 0.78f, 0.2f, 0.35f));
    flush_lines(1.0f);
  }
}

// Goal, approach point and via points of every task; the tool frame.
void Renderer::Impl::draw_frames(const GuiSession& session, const std::optional<Handle>& drag) {
  use_lit();
  const Simulation& sim = *session.sim();
  const auto& tasks = sim.scenario().tasks;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const TaskConfig& task_config = tasks[t];
    const float alpha = t == sim.task_index() ? 1.0f : 0.45f;
    Pose shown = task_config.goal;
    if (drag && drag->name == "goal" && t == sim.task_index()) {
      for (int i = 0; i < 3; ++i) shown.xyz[i] = drag->position[i], shown.rpy[i] = drag->rpy[i];
    }
    const Eigen::Isometry3d goal = to_isometry(shown);
    const Eigen::Vector3d dir = to_vector(task_config.approach.direction);
    Eigen::Isometry3d approach = goal;
    approach.translation() -= task_config.approach.distance * dir;
    axes(goal, 0.10f, alpha);
    axes(approach, 0.05f, alpha * 0.8f);
    segment(approach.translation().cast<float>(), goal.translation().cast<float>(),
            Vector4f(0.85f, 0.85f, 0.85f, 0.6f * alpha));
    ball(goal.translation().cast<float>(), 0.008f, Vector3f(0.95f, 0.95f, 0.95f), alpha);
    ball(approach.translation().cast<float>(), 0.006f, Vector3f(0.70f, 0.85f, 1.0f), alpha);
    for (const auto& v : task_config.via) ball(to_vector(v).cast<float>(), 0.009f, Vector3f(0.6f, 0.9f, 0.5f), alpha);
  }
  axes(sim.state().tool, 0.06f);
  flush_lines(3.0f);
}

// The closest link-obstacle pair, coloured by distance.
void Renderer::Impl::draw_clearance(const Clearance& cl) {
  if (!std::isfinite(cl.distance) || cl.link_index < 0) return;
  use_lit();
  const Vector3f a = cl.point_robot.cast<float>(), b = cl.point_obstacle.cast<float>();
  const Vector3f c = cl.distance > 0.05   ? Vector3f(0.35f, 0.95f, 0.45f)
                     : cl.distance > 0.02 ? Vector3f(1.0f, 0.85f, 0.2f)
                                          : Vector3f(1.0f, 0.25f, 0.2f);
  ball(a, 0.007f, c);
  ball(b, 0.007f, c);
  glDisable(GL_DEPTH_TEST);  // the pair is often hidden behind the link it measures
  segment(a, b, Vector4f(c.x(), c.y(), c.z(), 1.0f));
  flush_lines(2.0f);
  glEnable(GL_DEPTH_TEST);
}

void Renderer::Impl::draw_handles(const GuiSession& session, const std::optional<Handle>& drag,
                                  const std::string& hovered) {
  use_lit();
  glDisable(GL_DEPTH_TEST);  // a handle sits inside its obstacle: always show it
  for (const Handle& h : Renderer::handles(session)) {
    const bool dragged = drag && drag->name == h.name;
    const bool active = (dragged && !drag->turning) || hovered == h.name;
    const Handle& shown = dragged ? *drag : h;
    ball(shown.position, active ? 0.026f : 0.02f, active ? Vector3f(1.0f, 0.9f, 0.3f) : Vector3f(0.35f, 0.65f, 1.0f), 0.9f);
    // the yaw ring, with a spoke at the current yaw
    const bool turning = (dragged && drag->turning) || hovered == h.name + "@ring";
    const Vector4f c = turning ? Vector4f(1.0f, 0.9f, 0.3f, 1.0f) : Vector4f(0.35f, 0.65f, 1.0f, 0.55f);
    const std::vector<Vector3f> ring = shown.ring();
    for (std::size_t i = 1; i < ring.size(); ++i) segment(ring[i - 1], ring[i], c);
    const float yaw = shown.rpy.z();
    segment(shown.position, shown.position + kRingRadius * Vector3f(std::cos(yaw), std::sin(yaw), 0.0f), c);
  }
  flush_lines(2.0f);
  glEnable(GL_DEPTH_TEST);
}

void Renderer::draw(const GuiSession& session, const Camera& camera, const ViewOptions& opt, const Viewport& vp,
                    double clock, const std::optional<Handle>& drag, const std::string& hovered) {
  Impl& r = *impl_;
  r.begin(camera, vp);
  view_projection_ = r.view_projection;
  if (opt.grid) r.draw_ground();
  const Simulation* sim = session.sim();
  if (sim) {
    if (r.generation != session.generation()) r.rebuild(session, *sim, session.generation());
    r.draw_robot(*sim, clock);
    const DistanceField* field = sim->field();
    if (opt.voxels && field && !field->empty()) {
      if (!r.voxels_built) r.build_voxels(*field);
      r.use_lit();
      r.draw_instances(r.voxels, kVoxel, 0.9f);
    }
    r.draw_paths(session, opt);
    if (opt.frames) r.draw_frames(session, drag);
    // the translucent obstacles after everything opaque they may cover
    if (opt.obstacles) {
      r.draw_obstacles(session, drag);
      r.draw_motion_paths(session);
    }
    if (opt.clearance) r.draw_clearance(sim->clearance());
    if (opt.handles) r.draw_handles(session, drag, hovered);
    // the distance-field slice last: it is translucent
    if (opt.heat_map && field && !field->empty()) {
      if (r.heat_z != opt.heat_z || r.heat_max != opt.heat_max) r.build_heat(*field, opt.heat_z, opt.heat_max);
      glDepthMask(GL_FALSE);
      r.draw_heat();
      glDepthMask(GL_TRUE);
    }
  }
  glBindVertexArray(0);
  glDisable(GL_SCISSOR_TEST);
}

bool write_framebuffer_png(const std::string& path, int width, int height, std::string& error) {
  std::vector<unsigned char> pixels(static_cast<std::size_t>(width) * height * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
  // OpenGL's rows run bottom up, PNG's top down
  std::vector<unsigned char> flipped(pixels.size());
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y)
    std::copy_n(&pixels[static_cast<std::size_t>(height - 1 - y) * row], row, &flipped[static_cast<std::size_t>(y) * row]);
  if (!stbi_write_png(path.c_str(), width, height, 3, flipped.data(), static_cast<int>(row))) {
    error = path + ": cannot write the PNG";
    return false;
  }
  return true;
}

}  // namespace vsnet
