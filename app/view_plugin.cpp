// shadelab-view.so: the classroom app (src/classroom/, GLFW, Dear ImGui) as a plug-in that `shadelab view`
// opens, so that no other command maps GLFW, X11 and ImGui. It carries its own copy of the lab;
// only ViewOptions (plain strings and numbers) and an error text cross between it and the binary.
#include <cstdio>
#include <exception>

#include "classroom/view.h"

extern "C" __attribute__((visibility("default"))) int shadelab_view_main(const shadelab::classroom::ViewOptions* o,
                                                                        char* err, size_t errLen) {
  try {
    return shadelab::classroom::runView(*o);
  } catch (const std::exception& e) {
    std::snprintf(err, errLen, "%s", e.what());
    return -1;
  }
}
