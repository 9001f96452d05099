// The browser build's stand-in for glad's loader: WebGL 2 is OpenGL ES 3.0, whose entry points
// emscripten links directly, so the GL layer compiles unchanged against the GLES 3 headers.
#pragma once
#include <GLES3/gl3.h>
#include <GLES2/gl2ext.h>
