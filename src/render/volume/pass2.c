#include "render/volume/pass2.h"

#include "core/alloc.h"
#include "core/error.h"
#include "gpu/gl_error.h"
#include "gpu/shader_lib.h"

#include <epoxy/gl.h>

#include <stdio.h>
#include <stdlib.h>

struct sc_pass2 {
    GLuint program;
    GLint loc_mode, loc_height;
};

sc_status sc_pass2_create(sc_pass2 **out, sc_error *err)
{
    *out = NULL;
    sc_pass2 *p = sc_calloc(1, sizeof *p);
    if (!p)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for pass 2");
    char cap[16];
    snprintf(cap, sizeof cap, "%du", SC_ILIST_LOCAL_CAP);
    const sc_shader_define defines[] = {{"ILIST_LOCAL_CAP", cap}};
    sc_status st =
        sc_shader_program_create(&(sc_program_desc){.compute = "volume/pass2_sort.comp.glsl",
                                                    .compose = {.defines = defines, .define_count = 1}},
                                 &p->program, err);
    if (st != SC_OK) {
        free(p);
        return st;
    }
    p->loc_mode = glGetUniformLocation(p->program, "u_mode");
    p->loc_height = glGetUniformLocation(p->program, "u_height");
    *out = p;
    return SC_OK;
}

void sc_pass2_destroy(sc_pass2 *p)
{
    if (!p)
        return;
    glDeleteProgram(p->program);
    free(p);
}

sc_status sc_pass2_sort(sc_pass2 *p, sc_ilist *list, sc_ilist_sort method, sc_error *err)
{
    if ((unsigned)method > SC_ILIST_SORT_MERGE)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "unknown sort method %d", (int)method);
    int w, h;
    sc_ilist_size(list, &w, &h);
    glUseProgram(p->program);
    glProgramUniform1ui(p->program, p->loc_mode, (GLuint)method);
    glProgramUniform1ui(p->program, p->loc_height, (GLuint)h);
    sc_ilist_bind(list, p->program);
    glDispatchCompute((GLuint)(w + 7) / 8, (GLuint)(h + 7) / 8, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_BUFFER_UPDATE_BARRIER_BIT);
    glUseProgram(0);
    return sc_gl_check("pass 2 sort", err);
}
