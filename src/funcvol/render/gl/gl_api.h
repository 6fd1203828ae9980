// render/gl/gl_api: the OpenGL 4.5 core API as one include. Functions come straight from
// libOpenGL (GLVND exports the whole core API), so no loader is needed; only render/gl includes it.
#pragma once
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
