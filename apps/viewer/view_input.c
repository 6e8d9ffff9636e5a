/* Bindings of the viewer (docs/viewer.md "Keys and mouse"). Mouse drags are scaled by the
 * window height so that a gesture means the same at every window size. */
#include "view_input.h"

#include <math.h>
#include <string.h>

void sc_view_input_defaults(sc_view_input_cfg *cfg)
{
    *cfg = (sc_view_input_cfg){.orbit_per_height = 180,
                               .key_orbit = 15,
                               .key_pan = 0.1,
                               .dolly_per_notch = 1.1,
                               .click_slop = 3,
                               .alpha_step = 0.05};
}

static sc_view_action act(sc_view_action_kind kind, double a, double b)
{
    return (sc_view_action){.kind = kind, .a = a, .b = b};
}

static sc_view_action view(const char *name)
{
    return (sc_view_action){.kind = SC_VIEW_ACT_VIEW, .view = name};
}

sc_view_action sc_view_map_key(const sc_view_input_cfg *cfg, int key, unsigned mods, int height)
{
    bool shift = mods & SC_VIEW_MOD_SHIFT;
    double k = cfg->key_orbit, p = cfg->key_pan * (height > 0 ? height : 1);
    switch (key) {
    case SC_VIEW_KEY_LEFT: return shift ? act(SC_VIEW_ACT_PAN, -p, 0) : act(SC_VIEW_ACT_ORBIT, -k, 0);
    case SC_VIEW_KEY_RIGHT: return shift ? act(SC_VIEW_ACT_PAN, p, 0) : act(SC_VIEW_ACT_ORBIT, k, 0);
    case SC_VIEW_KEY_UP: return shift ? act(SC_VIEW_ACT_PAN, 0, -p) : act(SC_VIEW_ACT_ORBIT, 0, -k);
    case SC_VIEW_KEY_DOWN: return shift ? act(SC_VIEW_ACT_PAN, 0, p) : act(SC_VIEW_ACT_ORBIT, 0, k);
    case '=': /* also '+' with shift on a US layout */
    case SC_VIEW_KEY_PAGE_UP: return act(SC_VIEW_ACT_DOLLY, cfg->dolly_per_notch * cfg->dolly_per_notch, 0);
    case '-':
    case SC_VIEW_KEY_PAGE_DOWN:
        return act(SC_VIEW_ACT_DOLLY, 1 / (cfg->dolly_per_notch * cfg->dolly_per_notch), 0);
    case 'f':
    case SC_VIEW_KEY_HOME: return act(SC_VIEW_ACT_FIT, 0, 0);
    case '0': return view("iso");
    case '1': return view("front");
    case '2': return view("back");
    case '3': return view("left");
    case '4': return view("right");
    case '5': return view("top");
    case '6': return view("bottom");
    case 'a': return act(SC_VIEW_ACT_CYCLE_AA, 0, 0);
    case 't': return act(SC_VIEW_ACT_CYCLE_TRIM, 0, 0);
    case '[': return act(SC_VIEW_ACT_ISO_STEP, shift ? -10 : -1, 0);
    case ']': return act(SC_VIEW_ACT_ISO_STEP, shift ? 10 : 1, 0);
    case 'i': return act(SC_VIEW_ACT_ISO_SELECT, 0, 0);
    case ',': return act(SC_VIEW_ACT_ALPHA_STEP, -cfg->alpha_step, 0);
    case '.': return act(SC_VIEW_ACT_ALPHA_STEP, cfg->alpha_step, 0);
    case 's':
    case SC_VIEW_KEY_F12: return act(SC_VIEW_ACT_SCREENSHOT, 0, 0);
    case 'c': return act(SC_VIEW_ACT_SAVE_CAMERA, 0, 0);
    case 'v': return act(SC_VIEW_ACT_CYCLE_STEREO, 0, 0);
    case 'e': return act(SC_VIEW_ACT_EYE_SEPARATION, shift ? 1 / 1.25 : 1.25, 0);
    case 'h':
    case SC_VIEW_KEY_F1: return act(SC_VIEW_ACT_HELP, 0, 0);
    case 'q':
    case SC_VIEW_KEY_ESCAPE: return act(SC_VIEW_ACT_QUIT, 0, 0);
    default: return act(SC_VIEW_ACT_NONE, 0, 0);
    }
}

sc_view_action sc_view_map_wheel(const sc_view_input_cfg *cfg, double dy, unsigned mods)
{
    if (mods & SC_VIEW_MOD_CTRL)
        return act(SC_VIEW_ACT_ISO_STEP, dy, 0);
    if (mods & SC_VIEW_MOD_SHIFT)
        return act(SC_VIEW_ACT_ALPHA_STEP, dy * cfg->alpha_step, 0);
    return act(SC_VIEW_ACT_DOLLY, pow(cfg->dolly_per_notch, dy), 0);
}

void sc_view_mouse_press(sc_view_mouse *m, sc_view_button b, unsigned mods, double x, double y)
{
    m->down = true;
    m->button = b;
    m->mods = mods;
    m->x = m->press_x = x;
    m->y = m->press_y = y;
    m->travel = 0;
}

sc_view_action sc_view_mouse_move(sc_view_mouse *m, const sc_view_input_cfg *cfg, double x, double y)
{
    if (!m->down)
        return act(SC_VIEW_ACT_LENS, x, y); /* hovering moves the lens (materials/lens.json) */
    double t = hypot(x - m->press_x, y - m->press_y);
    if (t > m->travel)
        m->travel = t;
    /* Below the click slop nothing moves, so a click that jitters a pixel picks from the view it
     * was aimed at; the position is kept until then, so the first move past the slop carries
     * the whole way from the press and a drag's total does not depend on its step count. */
    if (m->travel < cfg->click_slop)
        return act(SC_VIEW_ACT_NONE, 0, 0);
    double h = m->height > 0 ? m->height : 1;
    double px = x - m->x, py = y - m->y, dx = px / h, dy = py / h;
    m->x = x, m->y = y;
    if (px == 0 && py == 0)
        return act(SC_VIEW_ACT_NONE, 0, 0);
    if (m->button == SC_VIEW_BUTTON_RIGHT ||
        (m->button == SC_VIEW_BUTTON_LEFT && (m->mods & SC_VIEW_MOD_SHIFT)))
        return act(SC_VIEW_ACT_PAN, px, py);
    if (m->button == SC_VIEW_BUTTON_MIDDLE) /* drag up = closer: ten notches per window height */
        return act(SC_VIEW_ACT_DOLLY, pow(cfg->dolly_per_notch, -10 * dy), 0);
    return act(SC_VIEW_ACT_ORBIT, dx * cfg->orbit_per_height, dy * cfg->orbit_per_height);
}

sc_view_action sc_view_mouse_release(sc_view_mouse *m, const sc_view_input_cfg *cfg, double x, double y)
{
    if (!m->down)
        return act(SC_VIEW_ACT_NONE, 0, 0);
    sc_view_action a = sc_view_mouse_move(m, cfg, x, y);
    m->down = false;
    if (a.kind == SC_VIEW_ACT_NONE && m->travel < cfg->click_slop && m->button == SC_VIEW_BUTTON_LEFT)
        return act(SC_VIEW_ACT_PICK, m->press_x, m->press_y);
    return a;
}

static const struct {
    const char *name;
    int key;
} key_names[] = {
    {"left", SC_VIEW_KEY_LEFT},
    {"right", SC_VIEW_KEY_RIGHT},
    {"up", SC_VIEW_KEY_UP},
    {"down", SC_VIEW_KEY_DOWN},
    {"page_up", SC_VIEW_KEY_PAGE_UP},
    {"page_down", SC_VIEW_KEY_PAGE_DOWN},
    {"home", SC_VIEW_KEY_HOME},
    {"escape", SC_VIEW_KEY_ESCAPE},
    {"f1", SC_VIEW_KEY_F1},
    {"f12", SC_VIEW_KEY_F12},
    {"plus", '='},
    {"minus", '-'},
};

int sc_view_key_from_name(const char *name)
{
    for (size_t i = 0; i < sizeof key_names / sizeof key_names[0]; ++i)
        if (!strcmp(name, key_names[i].name))
            return key_names[i].key;
    if (name[0] && !name[1]) {
        char c = name[0];
        if (c >= 'A' && c <= 'Z')
            c = (char)(c - 'A' + 'a');
        if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || strchr("[],.-=/", c))
            return c;
    }
    return SC_VIEW_KEY_NONE;
}
