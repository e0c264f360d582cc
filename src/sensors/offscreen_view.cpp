#include "sensors/offscreen_view.h"

#include <algorithm>
#include <string>

#include "sim/mujoco_support.h"

namespace vigo {

OffscreenView::OffscreenView(mjModel* m, int width, int height,
                             std::initializer_list<int> geom_groups, const char* who) {
  m->vis.global.offwidth = std::max(m->vis.global.offwidth, width);
  m->vis.global.offheight = std::max(m->vis.global.offheight, height);
  mjv_defaultScene(&scn);
  mjr_defaultContext(&con);
  mjv_defaultCamera(&cam);
  mjv_defaultOption(&opt);
  mjv_makeScene(m, &scn, 2000);
  mjr_makeContext(m, &con, mjFONTSCALE_50);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  if (con.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&con);
    mjv_freeScene(&scn);
    throw MujocoError(std::string(who) + ": off-screen framebuffer not available");
  }
  for (int g = 0; g < mjNGROUP; ++g) opt.geomgroup[g] = 0;
  for (const int g : geom_groups) opt.geomgroup[g] = 1;
  for (int g = 0; g < mjNGROUP; ++g) opt.sitegroup[g] = 0;
  scn.flags[mjRND_SHADOW] = 0;
  scn.flags[mjRND_REFLECTION] = 0;
  scn.flags[mjRND_SKYBOX] = 0;
  scn.flags[mjRND_FOG] = 0;
  scn.flags[mjRND_HAZE] = 0;
}

OffscreenView::~OffscreenView() {
  mjr_freeContext(&con);
  mjv_freeScene(&scn);
}

}  // namespace vigo
