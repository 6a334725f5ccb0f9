#pragma once
// The GUI's 3D view: an OpenGL 3.3 core renderer of one Simulation's views
// (robot, obstacles, map, path, curve, trace, frames, contacts, clearance),
// and the orbit camera that looks at it. Reads, never changes, the session.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vsnet {

class GuiSession;

/// An orbit camera around a target point, z up.
struct Camera {
  Eigen::Vector3f target{0.3f, 0.0f, 0.28f};  // [m] world
  float yaw = -0.8f;                          // [rad] about world z, 0 = looking along -x
  float pitch = 0.45f;                        // [rad] above the horizon
  float distance = 1.75f;                     // [m] eye to target
  float fov_y = 0.75f;                        // [rad]

  Eigen::Vector3f eye() const;
  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(float aspect) const;
  /// Mouse drags in pixels; `viewport_h` scales pan to the target's depth.
  void orbit(float dx, float dy);
  void pan(float dx, float dy, float viewport_h);
  void zoom(float wheel_steps);
};

/// What the view shows (the panel's toggles).
struct ViewOptions {
  bool grid = true;
  bool obstacles = true;
  bool voxels = false;         // occupied voxels of the planner's map
  bool heat_map = false;       // distance-field slice
  float heat_z = 0.3f;         // [m] height of the slice
  float heat_max = 0.3f;       // [m] distance shown as the top colour
  bool waypoints = true;
  bool curve = true;
  bool trace = true;
  bool frames = true;          // goal, approach point, via points, tool
  bool clearance = true;
  bool handles = true;         // drag handles of the goal and the obstacles
};

/// A rectangle of the framebuffer, origin bottom left (OpenGL's convention).
struct Viewport {
  int x = 0, y = 0, width = 1, height = 1;
};

/// A drag handle: something the mouse can move (the ball) or turn about the
/// world z axis (its ring, like RViz's rotation rings, for the yaw).
struct Handle {
  std::string name;               // "goal" or an obstacle name
  Eigen::Vector3f position;       // [m] world
  Eigen::Vector3f rpy{0, 0, 0};   // [rad] of the goal or obstacle
  std::string rpy_key;            // its --set path: "tasks.0.goal.rpy", "world.obstacles.1.pose.rpy"
  bool turning = false;           // dragged by the ring: rpy.z() changes, not the position
  float grab_angle = 0.0f;        // [rad] about z, where the ring was grabbed
  float yaw_at_grab = 0.0f;       // [rad] rpy.z() then

  /// The ring's points, world [m]: a circle of radius kRingRadius about z.
  std::vector<Eigen::Vector3f> ring() const;
};

constexpr float kRingRadius = 0.08f;  // [m]

/// The colour of obstacle `index` (scenario order): neighbours differ, none
/// is the robot's off-white or the handles' blue. The panel shows the same
/// colour beside each obstacle's name.
Eigen::Vector3f obstacle_colour(std::size_t index);

/// The distance slice's colour at `fraction` of its top distance (0: at an
/// obstacle, dark red; 1 and beyond: far, deep blue).
Eigen::Vector3f heat_colour(float fraction);

/// An obstacle as the view shows it now: moving obstacles at their pose at
/// the simulation's current time, as the engine moves them in Bullet.
struct ObstacleMark {
  std::string name;
  Eigen::Vector3f colour;
  Eigen::AlignedBox3f box;  // [m] world, around its shapes now
  std::vector<Eigen::AlignedBox3f> parts;  // [m] around each shape (with_parts only)
  bool moving = false;
};

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Compiles the shaders and builds the meshes; needs a current GL context.
  /// False with `error` when the context cannot do it.
  bool init(std::string& error);

  /// Draws the session's current state into `viewport`. `clock` [s] drives
  /// the contact flash. `drag` (a handle being moved) is drawn at its
  /// preview position.
  void draw(const GuiSession& session, const Camera& camera, const ViewOptions& options,
            const Viewport& viewport, double clock, const std::optional<Handle>& drag,
            const std::string& hovered);

  /// The matrix of the last draw (projection * view).
  const Eigen::Matrix4f& view_projection() const { return view_projection_; }
  /// World -> pixel in the window (origin top left, as ImGui and images use),
  /// false when behind the camera.
  bool project(const Eigen::Vector3f& world, const Viewport& viewport, int window_height,
               Eigen::Vector2f& pixel) const;
  /// Every obstacle of the current run where it is at the run's time.
  static std::vector<ObstacleMark> obstacle_marks(const GuiSession& session, bool with_parts = false);
  /// The same for every frame's labels: the boxes of obstacles that do not
  /// move are kept from the last draw of this Simulation (an OctoMap has
  /// up to 500 000 leaves), moving ones are recomputed.
  const std::vector<ObstacleMark>& marks(const GuiSession& session) const;
  /// The box around the robot (its links at the current q) and every
  /// obstacle, clipped to the map's bounds: what the default camera frames.
  static Eigen::AlignedBox3f scene_box(const GuiSession& session);
  /// The goal of the current task and every primitive obstacle, for picking.
  static std::vector<Handle> handles(const GuiSession& session);
  /// The handle `name` (nullopt when there is none).
  static std::optional<Handle> handle(const GuiSession& session, const std::string& name);

 private:
  struct Impl;
  Impl* impl_;
  Eigen::Matrix4f view_projection_ = Eigen::Matrix4f::Identity();
};

/// Reads the whole framebuffer and writes it as a PNG (top row first).
bool write_framebuffer_png(const std::string& path, int width, int height, std::string& error);

}  // namespace vsnet
