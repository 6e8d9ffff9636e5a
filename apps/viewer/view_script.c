/* Parser of the --script format (view_script.h). Every malformed line is an error naming the
 * file, the line and what was expected, so a test script that drifts from the format fails
 * loudly instead of replaying something else. */
#include "view_script.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_WORDS = 8, MAX_LINE = 1024 };

static sc_status fail_as(sc_status status, sc_error *err, const char *name, int line, const char *fmt, ...)
{
    if (err) {
        memset(err, 0, sizeof *err);
        err->status = status;
        err->entity = -1;
        err->line = line;
        snprintf(err->file, sizeof err->file, "%s", name ? name : "");
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return status;
}

#define fail(...) fail_as(SC_ERR_PARSE, __VA_ARGS__)

static bool parse_number(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(v))
        return false;
    *out = v;
    return true;
}

/* Strips "shift+", "ctrl+", "alt+" prefixes off word into *mods; returns the rest. */
static const char *strip_mods(const char *word, unsigned *mods)
{
    static const struct {
        const char *prefix;
        unsigned mod;
    } prefixes[] = {{"shift+", SC_VIEW_MOD_SHIFT}, {"ctrl+", SC_VIEW_MOD_CTRL}, {"alt+", SC_VIEW_MOD_ALT}};
    *mods = 0;
    for (bool more = true; more;) {
        more = false;
        for (size_t i = 0; i < sizeof prefixes / sizeof prefixes[0]; ++i) {
            size_t n = strlen(prefixes[i].prefix);
            if (!strncmp(word, prefixes[i].prefix, n) && word[n]) {
                *mods |= prefixes[i].mod;
                word += n;
                more = true;
            }
        }
    }
    return word;
}

static bool parse_button(const char *word, sc_view_button *b, unsigned *mods)
{
    const char *s = strip_mods(word, mods);
    if (!strcmp(s, "left"))
        *b = SC_VIEW_BUTTON_LEFT;
    else if (!strcmp(s, "right"))
        *b = SC_VIEW_BUTTON_RIGHT;
    else if (!strcmp(s, "middle"))
        *b = SC_VIEW_BUTTON_MIDDLE;
    else
        return false;
    return true;
}

/* Parses the words of one line into ev; returns an error naming the problem. */
static sc_status parse_event(char **w, int n, const char *name, int line, sc_view_script_event *ev,
                             sc_error *err)
{
    const char *op = w[0];
    ev->line = line;
    if (!strcmp(op, "key")) {
        if (n != 2)
            return fail(err, name, line, "key: expected 'key NAME'");
        int key = sc_view_key_from_name(strip_mods(w[1], &ev->mods));
        if (key == SC_VIEW_KEY_NONE)
            return fail(err, name, line, "key: unknown key name '%s' (see docs/viewer.md)", w[1]);
        ev->op = SC_VIEW_SCRIPT_KEY;
        ev->key = (sc_view_key)key;
    } else if (!strcmp(op, "drag")) {
        double steps = 8;
        if ((n != 6 && n != 7) || !parse_button(w[1], &ev->button, &ev->mods) ||
            !parse_number(w[2], &ev->x0) || !parse_number(w[3], &ev->y0) || !parse_number(w[4], &ev->x1) ||
            !parse_number(w[5], &ev->y1) ||
            (n == 7 && (!parse_number(w[6], &steps) || steps != floor(steps) || steps < 1 || steps > 10000)))
            return fail(err, name, line,
                        "drag: expected 'drag [shift+]left|right|middle X0 Y0 X1 Y1 [STEPS 1..10000]'");
        ev->op = SC_VIEW_SCRIPT_DRAG;
        ev->steps = (int)steps;
    } else if (!strcmp(op, "wheel")) {
        if ((n != 2 && n != 3) || !parse_number(w[1], &ev->wheel) || fabs(ev->wheel) > 1000 ||
            (n == 3 && strcmp(w[2], "ctrl") && strcmp(w[2], "shift")))
            return fail(err, name, line, "wheel: expected 'wheel DY [ctrl|shift]' with |DY| <= 1000");
        ev->op = SC_VIEW_SCRIPT_WHEEL;
        ev->mods = n == 2 ? 0u : w[2][0] == 'c' ? (unsigned)SC_VIEW_MOD_CTRL : (unsigned)SC_VIEW_MOD_SHIFT;
    } else if (!strcmp(op, "pick") || !strcmp(op, "hover")) {
        if (n != 3 || !parse_number(w[1], &ev->x0) || !parse_number(w[2], &ev->y0))
            return fail(err, name, line, "%s: expected '%s X Y'", op, op);
        ev->op = op[0] == 'p' ? SC_VIEW_SCRIPT_PICK : SC_VIEW_SCRIPT_HOVER;
    } else if (!strcmp(op, "screenshot") || !strcmp(op, "camera")) {
        bool shot = op[0] == 's';
        const char *ext = shot ? ".png" : ".json";
        size_t len = n == 2 ? strlen(w[1]) : 0, k = strlen(ext);
        if (n != 2 || len <= k || strcmp(w[1] + len - k, ext))
            return fail(err, name, line, "%s: expected '%s PATH%s'", op, op, ext);
        ev->op = shot ? SC_VIEW_SCRIPT_SCREENSHOT : SC_VIEW_SCRIPT_CAMERA;
        ev->path = strdup(w[1]);
        if (!ev->path)
            return fail(err, name, line, "out of memory");
    } else if (!strcmp(op, "wait")) {
        if (n != 2 || !parse_number(w[1], &ev->wait_ms) || ev->wait_ms < 0 || ev->wait_ms > 60000)
            return fail(err, name, line, "wait: expected 'wait MS' with 0 <= MS <= 60000");
        ev->op = SC_VIEW_SCRIPT_WAIT;
    } else
        return fail(err, name, line, "unknown event '%s' (key, drag, wheel, pick, screenshot, camera, wait)",
                    op);
    return SC_OK;
}

sc_status sc_view_script_parse(const char *text, const char *name, sc_view_script *out, sc_error *err)
{
    *out = (sc_view_script){0};
    sc_view_script s = {0};
    int cap = 0, line = 0;
    sc_status st = SC_OK;
    for (const char *p = text; *p && st == SC_OK;) {
        const char *eol = strchr(p, '\n');
        size_t len = eol ? (size_t)(eol - p) : strlen(p);
        ++line;
        char buf[MAX_LINE];
        if (len >= sizeof buf) {
            st = fail(err, name, line, "line longer than %d characters", MAX_LINE - 1);
            break;
        }
        memcpy(buf, p, len);
        buf[len] = '\0';
        p += len + (eol ? 1 : 0);
        char *hash = strchr(buf, '#');
        if (hash)
            *hash = '\0';
        char *w[MAX_WORDS + 1];
        int n = 0;
        for (char *save = NULL, *t = strtok_r(buf, " \t\r", &save); t; t = strtok_r(NULL, " \t\r", &save))
            if (n <= MAX_WORDS)
                w[n++] = t;
        if (n == 0)
            continue;
        if (n > MAX_WORDS) {
            st = fail(err, name, line, "%s: too many words", w[0]);
            break;
        }
        if (s.count == cap) {
            int ncap = cap ? 2 * cap : 16;
            sc_view_script_event *e = realloc(s.events, (size_t)ncap * sizeof *e);
            if (!e) {
                st = fail(err, name, line, "out of memory");
                break;
            }
            s.events = e, cap = ncap;
        }
        sc_view_script_event *ev = &s.events[s.count];
        *ev = (sc_view_script_event){0};
        st = parse_event(w, n, name, line, ev, err);
        if (st == SC_OK)
            ++s.count;
    }
    if (st != SC_OK) {
        sc_view_script_free(&s);
        return st;
    }
    *out = s;
    return SC_OK;
}

sc_status sc_view_script_load(const char *path, sc_view_script *out, sc_error *err)
{
    *out = (sc_view_script){0};
    FILE *f = fopen(path, "rb");
    if (!f)
        return fail_as(SC_ERR_IO, err, path, 0, "cannot open the script: %s", strerror(errno));
    char *text = NULL;
    size_t size = 0, cap = 0;
    for (;;) {
        if (size + 4096 + 1 > cap) {
            size_t ncap = cap ? 2 * cap : 8192;
            char *t = ncap > (64u << 20) ? NULL : realloc(text, ncap);
            if (!t) {
                free(text);
                fclose(f);
                return fail_as(SC_ERR_NOMEM, err, path, 0, "script larger than 64 MiB or out of memory");
            }
            text = t, cap = ncap;
        }
        size_t got = fread(text + size, 1, 4096, f);
        size += got;
        if (got < 4096)
            break;
    }
    bool bad = ferror(f);
    fclose(f);
    text[size] = '\0';
    sc_status st =
        bad ? fail_as(SC_ERR_IO, err, path, 0, "read error") : sc_view_script_parse(text, path, out, err);
    free(text);
    return st;
}

void sc_view_script_actions(const sc_view_script_event *ev, const sc_view_input_cfg *cfg, int window_height,
                            sc_view_actions *q)
{
    sc_view_mouse m = {.height = window_height};
    switch (ev->op) {
    case SC_VIEW_SCRIPT_KEY:
        sc_view_actions_push(q, sc_view_map_key(cfg, ev->key, ev->mods, window_height));
        break;
    case SC_VIEW_SCRIPT_WHEEL: sc_view_actions_push(q, sc_view_map_wheel(cfg, ev->wheel, ev->mods)); break;
    case SC_VIEW_SCRIPT_PICK:
        sc_view_mouse_press(&m, SC_VIEW_BUTTON_LEFT, 0, ev->x0, ev->y0);
        sc_view_actions_push(q, sc_view_mouse_release(&m, cfg, ev->x0, ev->y0));
        break;
    case SC_VIEW_SCRIPT_DRAG:
        sc_view_mouse_press(&m, ev->button, ev->mods, ev->x0, ev->y0);
        for (int i = 1; i < ev->steps; ++i) {
            double t = (double)i / ev->steps;
            sc_view_actions_push(q, sc_view_mouse_move(&m, cfg, ev->x0 + t * (ev->x1 - ev->x0),
                                                       ev->y0 + t * (ev->y1 - ev->y0)));
        }
        sc_view_actions_push(q, sc_view_mouse_release(&m, cfg, ev->x1, ev->y1));
        break;
    case SC_VIEW_SCRIPT_SCREENSHOT:
        sc_view_actions_push(q, (sc_view_action){.kind = SC_VIEW_ACT_SCREENSHOT, .path = ev->path});
        break;
    case SC_VIEW_SCRIPT_CAMERA:
        sc_view_actions_push(q, (sc_view_action){.kind = SC_VIEW_ACT_SAVE_CAMERA, .path = ev->path});
        break;
    case SC_VIEW_SCRIPT_HOVER: sc_view_actions_push(q, sc_view_mouse_move(&m, cfg, ev->x0, ev->y0)); break;
    case SC_VIEW_SCRIPT_WAIT: break;
    }
}

void sc_view_script_free(sc_view_script *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->count; ++i)
        free(s->events[i].path);
    free(s->events);
    *s = (sc_view_script){0};
}
