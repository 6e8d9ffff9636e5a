/* The viewer's GLFW window: opened here, its OpenGL context adopted by the library
 * (sc_gpu.h SC_GPU_CURRENT), and its events -> actions (view_input.h) in a queue
 * (view_actions.h). */
#ifndef SC_VIEW_WINDOW_H
#define SC_VIEW_WINDOW_H

#include "view_actions.h"

#include "splinecast/sc_gpu.h"

#include <GLFW/glfw3.h>

typedef struct sc_view_window {
    GLFWwindow *glfw;
    sc_view_input_cfg cfg;
    sc_view_mouse mouse;
    sc_view_actions actions;
    bool resized; /* the framebuffer size changed since the last sc_view_window_wait */
} sc_view_window;

/* Opens a width x height window with an OpenGL 4.5 core context, attaches w to it and creates
 * *gpu on that context (volumes: sc_gpu_desc.volumes). SC_ERR_GPU without a display. */
sc_status sc_view_window_open(sc_view_window *w, int width, int height, const char *title,
                              const sc_view_input_cfg *cfg, bool volumes, sc_gpu_context **gpu,
                              sc_error *err);
/* Closes the window (after the GPU context and everything on it were destroyed); accepts a
 * window never opened. */
void sc_view_window_close(sc_view_window *w);
/* Installs the callbacks on `glfw`; w must stay at its address while they are installed. */
void sc_view_window_attach(sc_view_window *w, GLFWwindow *glfw, const sc_view_input_cfg *cfg);
/* Blocks until at least one event arrived (the viewer is idle in between: nothing renders);
 * then w->actions holds what happened. */
void sc_view_window_wait(sc_view_window *w);
/* GLFW's key code -> sc_view_key (SC_VIEW_KEY_NONE for unbound keys). */
int sc_view_window_key(int glfw_key);
/* GLFW modifier bits -> SC_VIEW_MOD_*. */
unsigned sc_view_window_mods(int glfw_mods);

#endif
