// What one renderer of the process's OSMesa context holds: a MuJoCo scene, a render context
// with an off-screen framebuffer of at least its image size, a camera and the visible geom
// groups. Shared by the depth camera and the pictures' chase camera.
#pragma once

#include <mujoco/mujoco.h>

#include <initializer_list>

namespace vigo {

struct OffscreenView {
  // Needs a current OpenGL context. Grows the model's off-screen buffer size to width x
  // height (before the render context is made), shows only `geom_groups`, no sites, and turns
  // shadows, reflections, skybox, fog and haze off. Throws MujocoError naming `who` when the
  // off-screen framebuffer is not available.
  OffscreenView(mjModel* m, int width, int height, std::initializer_list<int> geom_groups,
                const char* who);
  ~OffscreenView();
  OffscreenView(const OffscreenView&) = delete;
  OffscreenView& operator=(const OffscreenView&) = delete;

  mjvScene scn;
  mjrContext con;
  mjvCamera cam;
  mjvOption opt;
};

}  // namespace vigo
