#include "gpu/gl_error.h"

#include "core/error.h"

#include <epoxy/gl.h>

static const char *gl_error_name(GLenum e)
{
    switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "GL error";
    }
}

sc_status sc_gl_check(const char *what, sc_error *err)
{
    GLenum first = glGetError();
    if (first == GL_NO_ERROR)
        return SC_OK;
    /* Drain so that the next check reports its own error, not this one. */
    for (int i = 0; i < 64 && glGetError() != GL_NO_ERROR; ++i)
        ;
    return sc_error_set(err, first == GL_OUT_OF_MEMORY ? SC_ERR_NOMEM : SC_ERR_GPU, NULL, 0, -1, "%s: %s",
                        what, gl_error_name(first));
}
