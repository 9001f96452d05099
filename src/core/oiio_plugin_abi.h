// The C interface of the OpenImageIO plug-in (app/oiio_plugin.cpp -> shadelab-oiio.so), called by
// core/image_oiio.cpp. Plain C types only: the plug-in and the binary share no C++ objects.
#pragma once
#include <cstddef>

#define SHADELAB_OIIO_ABI 1

extern "C" {
typedef int (*shadelab_oiio_abi_fn)(void);
// Opens path; header = {width, height, channels, depth}. Null on failure, with the reason in err.
typedef void* (*shadelab_oiio_open_fn)(const char* path, int header[4], char* err, size_t errLen);
// Reads every pixel as float RGB (grey replicated, alpha dropped). 1 on success.
typedef int (*shadelab_oiio_read_rgb_fn)(void* in, float* rgb, char* err, size_t errLen);
typedef void (*shadelab_oiio_close_fn)(void* in);
// Writes w x h RGB (float or 8-bit) to file in the format `name`'s extension asks for. 1 on success.
typedef int (*shadelab_oiio_write_fn)(const char* file, const char* name, int w, int h, int isFloat,
                                      const void* rgb, char* err, size_t errLen);
}
