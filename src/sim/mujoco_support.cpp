#include "sim/mujoco_support.h"

#include <cstring>
#include <memory>
#include <mutex>

namespace vigo {

namespace {
// The default handler prints "Press Enter to exit", reads stdin and exits the process; an
// error handler must not return, so ours throws.
void throwingError(const char* msg) { throw MujocoError(std::string("MuJoCo error: ") + msg); }
// Warnings (e.g. contact buffer full) become errors too: a silent degradation of the
// simulation would make results untrustworthy.
void throwingWarning(const char* msg) { throw MujocoError(std::string("MuJoCo warning: ") + msg); }
}  // namespace

void installMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throwingError;
    mju_user_warning = throwingWarning;
  });
}

mjModel* loadModelFromString(const std::string& xml) {
  installMujocoHandlers();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw MujocoError("cannot create the in-memory model file");
  const int idx = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char err[1024] = {0};
  mjModel* m = mj_loadXML(name, vfs.get(), err, sizeof(err));
  mj_deleteVFS(vfs.get());
  if (!m) throw MujocoError(std::string("cannot compile the generated model: ") + err);
  return m;
}

}  // namespace vigo
