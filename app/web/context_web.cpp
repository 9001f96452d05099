// The browser build has one GL context, its canvas (gl/window.cpp): no offscreen backends.
#include "core/error.h"
#include "gl/context.h"

namespace shadelab::gl {

std::unique_ptr<Context> createContext(const std::string& backend) {
  throw Error("backend '" + backend + "': the browser build renders into its canvas only (no osmesa, egl)");
}

}  // namespace shadelab::gl
