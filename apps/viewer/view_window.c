/* GLFW reports key codes of the US layout for printable keys ('A'..'Z', '0'..'9', punctuation
 * as ASCII), which is what the bindings are written against. */
#include "view_window.h"

int sc_view_window_key(int k)
{
    if (k >= GLFW_KEY_A && k <= GLFW_KEY_Z)
        return 'a' + (k - GLFW_KEY_A);
    if (k >= GLFW_KEY_0 && k <= GLFW_KEY_9)
        return k;
    if (k >= GLFW_KEY_KP_0 && k <= GLFW_KEY_KP_9)
        return '0' + (k - GLFW_KEY_KP_0);
    switch (k) {
    case GLFW_KEY_LEFT_BRACKET:
    case GLFW_KEY_RIGHT_BRACKET:
    case GLFW_KEY_COMMA:
    case GLFW_KEY_PERIOD:
    case GLFW_KEY_MINUS:
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_SLASH: return k; /* GLFW's codes are the ASCII characters */
    case GLFW_KEY_KP_ADD: return '=';
    case GLFW_KEY_KP_SUBTRACT: return '-';
    case GLFW_KEY_LEFT: return SC_VIEW_KEY_LEFT;
    case GLFW_KEY_RIGHT: return SC_VIEW_KEY_RIGHT;
    case GLFW_KEY_UP: return SC_VIEW_KEY_UP;
    case GLFW_KEY_DOWN: return SC_VIEW_KEY_DOWN;
    case GLFW_KEY_PAGE_UP: return SC_VIEW_KEY_PAGE_UP;
    case GLFW_KEY_PAGE_DOWN: return SC_VIEW_KEY_PAGE_DOWN;
    case GLFW_KEY_HOME: return SC_VIEW_KEY_HOME;
    case GLFW_KEY_ESCAPE: return SC_VIEW_KEY_ESCAPE;
    case GLFW_KEY_F1: return SC_VIEW_KEY_F1;
    case GLFW_KEY_F12: return SC_VIEW_KEY_F12;
    default: return SC_VIEW_KEY_NONE;
    }
}

unsigned sc_view_window_mods(int m)
{
    return (m & GLFW_MOD_SHIFT ? SC_VIEW_MOD_SHIFT : 0u) | (m & GLFW_MOD_CONTROL ? SC_VIEW_MOD_CTRL : 0u) |
           (m & GLFW_MOD_ALT ? SC_VIEW_MOD_ALT : 0u);
}

static sc_view_window *self(GLFWwindow *g)
{
    return (sc_view_window *)glfwGetWindowUserPointer(g);
}

static void on_key(GLFWwindow *g, int key, int scancode, int action, int mods)
{
    (void)scancode;
    sc_view_window *w = self(g);
    if (action == GLFW_RELEASE)
        return;
    int k = sc_view_window_key(key), ww, wh;
    glfwGetWindowSize(g, &ww, &wh);
    if (k != SC_VIEW_KEY_NONE)
        sc_view_actions_push(&w->actions, sc_view_map_key(&w->cfg, k, sc_view_window_mods(mods), wh));
}

static void on_button(GLFWwindow *g, int button, int action, int mods)
{
    if (button > GLFW_MOUSE_BUTTON_MIDDLE)
        return;
    sc_view_window *w = self(g);
    sc_view_button b = button == GLFW_MOUSE_BUTTON_RIGHT    ? SC_VIEW_BUTTON_RIGHT
                       : button == GLFW_MOUSE_BUTTON_MIDDLE ? SC_VIEW_BUTTON_MIDDLE
                                                            : SC_VIEW_BUTTON_LEFT;
    double x, y;
    glfwGetCursorPos(g, &x, &y);
    int ww, wh;
    glfwGetWindowSize(g, &ww, &wh);
    w->mouse.height = wh;
    if (action == GLFW_PRESS && !w->mouse.down)
        sc_view_mouse_press(&w->mouse, b, sc_view_window_mods(mods), x, y);
    else if (action == GLFW_RELEASE && w->mouse.down && w->mouse.button == b)
        sc_view_actions_push(&w->actions, sc_view_mouse_release(&w->mouse, &w->cfg, x, y));
}

static void on_cursor(GLFWwindow *g, double x, double y)
{
    sc_view_window *w = self(g);
    sc_view_actions_push(&w->actions, sc_view_mouse_move(&w->mouse, &w->cfg, x, y));
}

static void on_scroll(GLFWwindow *g, double dx, double dy)
{
    (void)dx;
    sc_view_window *w = self(g);
    unsigned mods =
        (glfwGetKey(g, GLFW_KEY_LEFT_CONTROL) || glfwGetKey(g, GLFW_KEY_RIGHT_CONTROL) ? SC_VIEW_MOD_CTRL
                                                                                       : 0u) |
        (glfwGetKey(g, GLFW_KEY_LEFT_SHIFT) || glfwGetKey(g, GLFW_KEY_RIGHT_SHIFT) ? SC_VIEW_MOD_SHIFT : 0u);
    sc_view_actions_push(&w->actions, sc_view_map_wheel(&w->cfg, dy, mods));
}

static void on_resize(GLFWwindow *g, int width, int height)
{
    (void)width, (void)height;
    self(g)->resized = true;
}

static void on_refresh(GLFWwindow *g)
{
    self(g)->resized = true; /* exposed: the last image must be presented again */
}

static void on_close(GLFWwindow *g)
{
    sc_view_actions_push(&self(g)->actions, (sc_view_action){.kind = SC_VIEW_ACT_QUIT});
}

void sc_view_window_attach(sc_view_window *w, GLFWwindow *glfw, const sc_view_input_cfg *cfg)
{
    *w = (sc_view_window){.glfw = glfw, .cfg = *cfg};
    glfwSetWindowUserPointer(glfw, w);
    glfwSetKeyCallback(glfw, on_key);
    glfwSetMouseButtonCallback(glfw, on_button);
    glfwSetCursorPosCallback(glfw, on_cursor);
    glfwSetScrollCallback(glfw, on_scroll);
    glfwSetFramebufferSizeCallback(glfw, on_resize);
    glfwSetWindowRefreshCallback(glfw, on_refresh);
    glfwSetWindowCloseCallback(glfw, on_close);
}

static void make_current(void *glfw)
{
    glfwMakeContextCurrent((GLFWwindow *)glfw);
}

static void swap(void *glfw)
{
    glfwSwapBuffers((GLFWwindow *)glfw);
}

sc_status sc_view_window_open(sc_view_window *w, int width, int height, const char *title,
                              const sc_view_input_cfg *cfg, bool volumes, sc_gpu_context **gpu, sc_error *err)
{
    *gpu = NULL;
    const sc_gpu_desc gd = {
        .mode = SC_GPU_CURRENT, .make_current = make_current, .swap = swap, .volumes = volumes};
    sc_gpu_prepare_driver(&gd); /* before GLFW makes the driver load */
    if (!glfwInit()) {
        *err = (sc_error){
            .status = SC_ERR_GPU, .entity = -1, .message = "glfw: no window system (is DISPLAY set?)"};
        return SC_ERR_GPU;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    GLFWwindow *glfw = glfwCreateWindow(width, height, title, NULL, NULL);
    if (!glfw) {
        glfwTerminate();
        *err =
            (sc_error){.status = SC_ERR_GPU, .entity = -1, .message = "glfw: no window with OpenGL 4.5 core"};
        return SC_ERR_GPU;
    }
    glfwMakeContextCurrent(glfw);
    sc_view_window_attach(w, glfw, cfg);
    /* The library adopts the window's context; it needs no window system of its own. */
    sc_gpu_desc with_window = gd;
    with_window.user = glfw;
    sc_status st = sc_gpu_context_create(&with_window, gpu, err);
    if (st != SC_OK)
        sc_view_window_close(w);
    return st;
}

void sc_view_window_close(sc_view_window *w)
{
    if (!w->glfw)
        return;
    glfwDestroyWindow(w->glfw);
    glfwTerminate();
    w->glfw = NULL;
}

void sc_view_window_wait(sc_view_window *w)
{
    (void)w;
    glfwWaitEvents();
}
