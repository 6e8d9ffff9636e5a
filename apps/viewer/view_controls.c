#include "view_controls.h"

#include <math.h>
#include <stddef.h>

const char *const sc_view_aa_names[] = {"coverage", "none", "fxaa", "ss:4", NULL};
const char *const sc_view_trim_names[] = {"kd", "double-binary", "curve-list", NULL};
const char *const sc_view_stereo_names[] = {"off", "anaglyph", "sbs", NULL};

static int count(const char *const *names)
{
    int n = 0;
    while (names[n])
        ++n;
    return n;
}

bool sc_view_controls_view(sc_view_controls *c, const char *name)
{
    /* The direction of the named view, then the bounds' sphere fitted as render --view does. */
    sc_camera cam;
    if (sc_camera_view(name, (sc_vec3){0, 0, 0}, 1, c->camera.width, c->camera.height, &cam, NULL) != SC_OK)
        return false;
    sc_camera_fit_bounds(&cam, c->bounds);
    c->camera = cam;
    return true;
}

static double clamp(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

unsigned sc_view_controls_apply(sc_view_controls *c, const sc_view_action *a)
{
    switch (a->kind) {
    case SC_VIEW_ACT_ORBIT:
        /* The scene turns as dragged: the camera orbits the other way round the up axis, and
         * rises (positive pitch) when the drag goes down. */
        sc_camera_orbit(&c->camera, -a->a, a->b);
        return SC_VIEW_CHANGED_CAMERA;
    case SC_VIEW_ACT_PAN: sc_camera_pan(&c->camera, a->a, a->b); return SC_VIEW_CHANGED_CAMERA;
    case SC_VIEW_ACT_DOLLY:
        if (!(a->a > 0) || !isfinite(a->a))
            return 0;
        sc_camera_zoom(&c->camera, a->a);
        return SC_VIEW_CHANGED_CAMERA;
    case SC_VIEW_ACT_FIT: sc_camera_fit_bounds(&c->camera, c->bounds); return SC_VIEW_CHANGED_CAMERA;
    case SC_VIEW_ACT_VIEW: return sc_view_controls_view(c, a->view) ? SC_VIEW_CHANGED_CAMERA : 0;
    case SC_VIEW_ACT_CYCLE_AA:
        if (!c->surfaces)
            return 0;
        c->aa = (c->aa + 1) % count(sc_view_aa_names);
        return SC_VIEW_CHANGED_SURFACE;
    case SC_VIEW_ACT_CYCLE_TRIM:
        if (!c->surfaces)
            return 0;
        c->trim = (c->trim + 1) % count(sc_view_trim_names);
        return SC_VIEW_CHANGED_SURFACE;
    case SC_VIEW_ACT_ISO_SELECT:
        if (c->iso_count < 2)
            return 0;
        c->iso_selected = (c->iso_selected + 1) % c->iso_count;
        return 0; /* selection alone changes no pixel; the status line shows it */
    case SC_VIEW_ACT_ISO_STEP: {
        if (c->iso_count == 0)
            return 0;
        double *v = &c->iso[c->iso_selected];
        double range = c->field_max - c->field_min, old = *v;
        *v = clamp(*v + a->a * 0.01 * (range > 0 ? range : 1), c->field_min, c->field_max);
        return *v != old ? SC_VIEW_CHANGED_VOLUME : 0;
    }
    case SC_VIEW_ACT_ALPHA_STEP: {
        if (c->iso_count == 0)
            return 0;
        double old = c->alpha;
        c->alpha = clamp(c->alpha + a->a, 0.05, 1); /* 0 would mean the default (opaque) to the scene */
        return c->alpha != old ? SC_VIEW_CHANGED_VOLUME : 0;
    }
    case SC_VIEW_ACT_CYCLE_STEREO:
        c->stereo = (c->stereo + 1) % count(sc_view_stereo_names);
        return SC_VIEW_CHANGED_STEREO;
    case SC_VIEW_ACT_EYE_SEPARATION: {
        /* sc_stereo needs it below the convergence distance; 1/1000 is no depth at all */
        const double old = c->eye_separation > 0 ? c->eye_separation : 1.0 / 30;
        c->eye_separation = clamp(old * a->a, 1e-3, 0.25);
        return c->stereo && c->eye_separation != old ? SC_VIEW_CHANGED_STEREO : 0;
    }
    default: return 0;
    }
}
