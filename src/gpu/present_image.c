/* sc_gpu_present_rgba8 (sc_gpu.h): an image computed on the CPU (a stereo pair composed by
 * sc_stereo_compose) drawn into the window's back buffer — uploaded to a texture and blitted,
 * rows flipped (ours are top row first, GL's bottom up). */
#include "core/error.h"
#include "gpu/gl_error.h"

#include "splinecast/sc_gpu.h"

#include <epoxy/gl.h>

sc_status sc_gpu_present_rgba8(sc_gpu_context *ctx, const uint8_t *rgba, int width, int height, sc_error *err)
{
    (void)ctx; /* current: the viewer's window context */
    if (!rgba || width <= 0 || height <= 0)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "present: no %dx%d image", width, height);
    GLuint tex = 0, fbo = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &tex);
    glTextureStorage2D(tex, 1, GL_RGBA8, width, height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage2D(tex, 0, 0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    glCreateFramebuffers(1, &fbo);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, tex, 0);
    /* texture row 0 is the image's top row: the blit flips it to the window's top */
    glBlitNamedFramebuffer(fbo, 0, 0, 0, width, height, 0, height, width, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &tex);
    return sc_gl_check("present image", err);
}
