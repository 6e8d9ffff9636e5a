/* The viewer's input mapping and script format (apps/viewer): a drag's orbit or pan is the
 * pointer's travel over the window height whatever its step count (random drags, fixed seed);
 * a press and release within the click slop is a pick at the press point and moves nothing;
 * opposite keys and wheel notches cancel exactly; a script of every event parses into the
 * events it spells, and every malformed line is an error naming its line; the action queue folds
 * a burst of one camera motion into one action with the same total, keeps the order of
 * different actions and counts what a full queue drops; the status line shows fps, every pass
 * and the settings, and stays NUL-terminated in any buffer size. */
#include "support/test_util.h"

#include "view_actions.h"
#include "view_hud.h"
#include "view_input.h"
#include "view_script.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A drag replayed as a script does it (press, steps - 1 moves, release, through the same mouse
 * mapping as the window); the queue folds it into one action carrying the totals. */
static sc_view_action drag(const sc_view_input_cfg *cfg, sc_view_button b, unsigned mods, double x0,
                           double y0, double x1, double y1, int steps, int height)
{
    sc_view_script_event ev = {.op = SC_VIEW_SCRIPT_DRAG,
                               .button = b,
                               .mods = mods,
                               .x0 = x0,
                               .y0 = y0,
                               .x1 = x1,
                               .y1 = y1,
                               .steps = steps};
    sc_view_actions q = {0};
    sc_view_action out[SC_VIEW_ACTIONS_MAX];
    sc_view_script_actions(&ev, cfg, height, &q);
    int n = sc_view_actions_take(&q, out);
    assert_int_equal(n, 1); /* one gesture, one kind of action */
    return out[0];
}

static void test_drag_totals_do_not_depend_on_steps(void **state)
{
    (void)state;
    sc_view_input_cfg cfg;
    sc_view_input_defaults(&cfg);
    sc_rng rng = {0x5eed1234u};
    for (int trial = 0; trial < 200; ++trial) {
        int h = 100 + (int)(sc_rng_uniform(&rng) * 900);
        double x0 = sc_rng_range(&rng, 0, 1000), y0 = sc_rng_range(&rng, 0, h);
        double dx = sc_rng_range(&rng, -400, 400), dy = sc_rng_range(&rng, -400, 400);
        if (hypot(dx, dy) < 2 * cfg.click_slop)
            continue;
        int steps = 1 + (int)(sc_rng_uniform(&rng) * 200);
        sc_view_action a = drag(&cfg, SC_VIEW_BUTTON_LEFT, 0, x0, y0, x0 + dx, y0 + dy, steps, h);
        assert_int_equal(a.kind, SC_VIEW_ACT_ORBIT);
        sc_assert_near(a.a, dx / h * 180, 1e-9);
        sc_assert_near(a.b, dy / h * 180, 1e-9);
        /* Pan with the right button and with shift+left: the scene follows the pointer. */
        a = drag(&cfg, SC_VIEW_BUTTON_RIGHT, 0, x0, y0, x0 + dx, y0 + dy, steps, h);
        assert_int_equal(a.kind, SC_VIEW_ACT_PAN);
        sc_assert_near(a.a, dx, 1e-9);
        sc_assert_near(a.b, dy, 1e-9);
        a = drag(&cfg, SC_VIEW_BUTTON_LEFT, SC_VIEW_MOD_SHIFT, x0, y0, x0 + dx, y0 + dy, steps, h);
        assert_int_equal(a.kind, SC_VIEW_ACT_PAN);
        sc_assert_near(a.a, dx, 1e-9);
        /* Middle-button dolly: the factors multiply to ten notches per window height upwards. */
        if (fabs(dy) >= 2 * cfg.click_slop) {
            a = drag(&cfg, SC_VIEW_BUTTON_MIDDLE, 0, x0, y0, x0, y0 + dy, steps, h);
            assert_int_equal(a.kind, SC_VIEW_ACT_DOLLY);
            sc_assert_near(log(a.a), -10 * dy / h * log(cfg.dolly_per_notch), 1e-9);
        }
    }
}

static void test_click_is_a_pick_and_moves_nothing(void **state)
{
    (void)state;
    sc_view_input_cfg cfg;
    sc_view_input_defaults(&cfg);
    sc_view_mouse m = {.height = 256};
    sc_view_mouse_press(&m, SC_VIEW_BUTTON_LEFT, 0, 100, 120);
    /* Jitter inside the slop: no camera action. */
    assert_int_equal(sc_view_mouse_move(&m, &cfg, 101.5, 121).kind, SC_VIEW_ACT_NONE);
    assert_int_equal(sc_view_mouse_move(&m, &cfg, 99, 119.5).kind, SC_VIEW_ACT_NONE);
    sc_view_action a = sc_view_mouse_release(&m, &cfg, 101, 120);
    assert_int_equal(a.kind, SC_VIEW_ACT_PICK);
    assert_true(a.a == 100 && a.b == 120); /* where the click was aimed */
    /* A drag that came back to its start is not a click. */
    sc_view_mouse_press(&m, SC_VIEW_BUTTON_LEFT, 0, 100, 120);
    assert_int_equal(sc_view_mouse_move(&m, &cfg, 140, 120).kind, SC_VIEW_ACT_ORBIT);
    assert_int_equal(sc_view_mouse_move(&m, &cfg, 100, 120).kind, SC_VIEW_ACT_ORBIT);
    assert_int_equal(sc_view_mouse_release(&m, &cfg, 100, 120).kind, SC_VIEW_ACT_NONE);
    /* Moves without a press move the see-through lens to the cursor, and a burst of them
     * folds into one action at the last position. */
    a = sc_view_mouse_move(&m, &cfg, 10, 12);
    assert_true(a.kind == SC_VIEW_ACT_LENS && a.a == 10 && a.b == 12);
    sc_view_actions q = {0};
    sc_view_action out[SC_VIEW_ACTIONS_MAX];
    for (int i = 0; i < 3; ++i)
        sc_view_actions_push(&q, sc_view_mouse_move(&m, &cfg, 20 + i, 30 - i));
    assert_int_equal(sc_view_actions_take(&q, out), 1);
    assert_true(out[0].kind == SC_VIEW_ACT_LENS && out[0].a == 22 && out[0].b == 28);
}

static void test_keys_and_wheel(void **state)
{
    (void)state;
    sc_view_input_cfg cfg;
    sc_view_input_defaults(&cfg);
    sc_view_action l = sc_view_map_key(&cfg, SC_VIEW_KEY_LEFT, 0, 200),
                   r = sc_view_map_key(&cfg, SC_VIEW_KEY_RIGHT, 0, 200);
    assert_int_equal(l.kind, SC_VIEW_ACT_ORBIT);
    assert_true(l.a == -r.a && l.a != 0 && l.b == 0 && r.b == 0);
    sc_view_action u = sc_view_map_key(&cfg, SC_VIEW_KEY_UP, 0, 200),
                   d = sc_view_map_key(&cfg, SC_VIEW_KEY_DOWN, 0, 200);
    assert_true(u.b == -d.b && u.b != 0 && u.a == 0);
    sc_view_action pl = sc_view_map_key(&cfg, SC_VIEW_KEY_LEFT, SC_VIEW_MOD_SHIFT, 200);
    assert_int_equal(pl.kind, SC_VIEW_ACT_PAN);
    assert_true(pl.a == -20 && pl.b == 0); /* a tenth of the window height */
    sc_view_action in = sc_view_map_key(&cfg, '=', 0, 200), out = sc_view_map_key(&cfg, '-', 0, 200);
    assert_int_equal(in.kind, SC_VIEW_ACT_DOLLY);
    assert_true(in.a > 1);
    sc_assert_near(in.a * out.a, 1, 1e-15);
    /* Wheel notches compose: three in then three out is the identity. */
    double f = 1;
    for (int i = 0; i < 3; ++i)
        f *= sc_view_map_wheel(&cfg, 1, 0).a;
    for (int i = 0; i < 3; ++i)
        f *= sc_view_map_wheel(&cfg, -1, 0).a;
    sc_assert_near(f, 1, 1e-14);
    assert_int_equal(sc_view_map_wheel(&cfg, 2, SC_VIEW_MOD_CTRL).kind, SC_VIEW_ACT_ISO_STEP);
    assert_true(sc_view_map_wheel(&cfg, 2, SC_VIEW_MOD_CTRL).a == 2);
    assert_int_equal(sc_view_map_wheel(&cfg, 1, SC_VIEW_MOD_SHIFT).kind, SC_VIEW_ACT_ALPHA_STEP);
    /* Every named view has a key, each a different one. */
    const char *views[] = {"iso", "front", "back", "left", "right", "top", "bottom"};
    for (int v = 0; v < 7; ++v) {
        int found = 0;
        for (int k = '0'; k <= '9'; ++k) {
            sc_view_action a = sc_view_map_key(&cfg, k, 0, 200);
            if (a.kind == SC_VIEW_ACT_VIEW && !strcmp(a.view, views[v]))
                ++found;
        }
        assert_int_equal(found, 1);
    }
    assert_int_equal(sc_view_map_key(&cfg, 'a', 0, 200).kind, SC_VIEW_ACT_CYCLE_AA);
    assert_int_equal(sc_view_map_key(&cfg, 't', 0, 200).kind, SC_VIEW_ACT_CYCLE_TRIM);
    assert_int_equal(sc_view_map_key(&cfg, SC_VIEW_KEY_ESCAPE, 0, 200).kind, SC_VIEW_ACT_QUIT);
    assert_int_equal(sc_view_map_key(&cfg, 'z', 0, 200).kind, SC_VIEW_ACT_NONE);
    assert_int_equal(sc_view_key_from_name("shift"), SC_VIEW_KEY_NONE);
    assert_int_equal(sc_view_key_from_name("A"), 'a');
    assert_int_equal(sc_view_key_from_name("page_up"), SC_VIEW_KEY_PAGE_UP);
}

static void test_script_parses_every_event(void **state)
{
    (void)state;
    const char *text = "# orbit, pick, shoot\n"
                       "\n"
                       "drag left 10 20 110 20 4   # orbit\n"
                       "drag shift+right 0 0 5.5 -3\n"
                       "wheel 2\n"
                       "wheel -0.5 ctrl\n"
                       "key shift+ctrl+left\n"
                       "key ]\n"
                       "pick 128 64\n"
                       "\tscreenshot out/a.png\r\n"
                       "camera out/a.json\n"
                       "wait 10\n"
                       "hover 40 50";
    sc_view_script s;
    sc_error err = {0};
    assert_int_equal(sc_view_script_parse(text, "t.txt", &s, &err), SC_OK);
    assert_int_equal(s.count, 11);
    const sc_view_script_event *e = s.events;
    assert_int_equal(e[0].op, SC_VIEW_SCRIPT_DRAG);
    assert_int_equal(e[0].line, 3);
    assert_int_equal(e[0].button, SC_VIEW_BUTTON_LEFT);
    assert_true(e[0].x0 == 10 && e[0].y0 == 20 && e[0].x1 == 110 && e[0].y1 == 20 && e[0].steps == 4);
    assert_int_equal(e[1].button, SC_VIEW_BUTTON_RIGHT);
    assert_int_equal(e[1].mods, SC_VIEW_MOD_SHIFT);
    assert_true(e[1].x1 == 5.5 && e[1].y1 == -3 && e[1].steps == 8);
    assert_true(e[2].op == SC_VIEW_SCRIPT_WHEEL && e[2].wheel == 2 && e[2].mods == 0);
    assert_true(e[3].wheel == -0.5 && e[3].mods == SC_VIEW_MOD_CTRL);
    assert_true(e[4].op == SC_VIEW_SCRIPT_KEY && e[4].key == SC_VIEW_KEY_LEFT &&
                e[4].mods == (SC_VIEW_MOD_SHIFT | SC_VIEW_MOD_CTRL));
    assert_true(e[5].key == (sc_view_key)']' && e[5].mods == 0);
    assert_true(e[6].op == SC_VIEW_SCRIPT_PICK && e[6].x0 == 128 && e[6].y0 == 64);
    assert_int_equal(e[7].op, SC_VIEW_SCRIPT_SCREENSHOT);
    assert_string_equal(e[7].path, "out/a.png");
    assert_int_equal(e[8].op, SC_VIEW_SCRIPT_CAMERA);
    assert_string_equal(e[8].path, "out/a.json");
    assert_true(e[9].op == SC_VIEW_SCRIPT_WAIT && e[9].wait_ms == 10 && e[9].line == 12);
    assert_true(e[10].op == SC_VIEW_SCRIPT_HOVER && e[10].x0 == 40 && e[10].y0 == 50);
    sc_view_script_free(&s);
    sc_view_script_free(&s); /* idempotent */
}

static void test_script_errors_name_the_line(void **state)
{
    (void)state;
    static const struct {
        const char *line, *says;
    } bad[] = {
        {"jump 1", "unknown event 'jump'"},
        {"key", "key: expected"},
        {"key hyper+q", "unknown key name"},
        {"key shift+", "unknown key name"},
        {"drag left 1 2 3", "drag: expected"},
        {"drag up 1 2 3 4", "drag: expected"},
        {"drag shift+ 1 2 3 4", "drag: expected"},
        {"drag left 1 2 3 4 0", "drag: expected"},
        {"drag left 1 2 3 4 2.5", "drag: expected"},
        {"drag left 1 2 3 nan", "drag: expected"},
        {"wheel", "wheel: expected"},
        {"wheel 1 alt", "wheel: expected"},
        {"wheel 1 ctrl 2", "wheel: expected"},
        {"wheel 1e9", "wheel: expected"},
        {"pick 1", "pick: expected"},
        {"pick 1 x", "pick: expected"},
        {"screenshot", "screenshot: expected"},
        {"screenshot out.jpg", "screenshot: expected"},
        {"screenshot .png", "screenshot: expected"},
        {"camera cam.txt", "camera: expected"},
        {"wait -1", "wait: expected"},
        {"wait 1 2", "wait: expected"},
        {"pick 1 2 3 4 5 6 7 8 9", "too many words"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        char text[256];
        snprintf(text, sizeof text, "wait 0\n# fine\n%s\nwait 0\n", bad[i].line);
        sc_view_script s = {0};
        sc_error err = {0};
        if (sc_view_script_parse(text, "bad.txt", &s, &err) != SC_ERR_PARSE)
            fail_msg("'%s' was accepted", bad[i].line);
        assert_int_equal(err.line, 3);
        assert_string_equal(err.file, "bad.txt");
        if (!strstr(err.message, bad[i].says))
            fail_msg("'%s': message '%s' lacks '%s'", bad[i].line, err.message, bad[i].says);
        assert_int_equal(s.count, 0);
        assert_null(s.events);
    }
    sc_view_script s;
    sc_error err = {0};
    assert_int_equal(sc_view_script_load("/nonexistent/script.txt", &s, &err), SC_ERR_IO);
    assert_non_null(strstr(err.message, "cannot open"));
    assert_string_equal(err.file, "/nonexistent/script.txt");
}

static void test_action_queue_folds_and_orders(void **state)
{
    (void)state;
    sc_view_actions q = {0};
    sc_view_action out[SC_VIEW_ACTIONS_MAX];
    for (int i = 0; i < 100; ++i)
        sc_view_actions_push(&q, (sc_view_action){.kind = SC_VIEW_ACT_ORBIT, .a = 0.01, .b = -0.02});
    sc_view_actions_push(&q, (sc_view_action){.kind = SC_VIEW_ACT_NONE});
    sc_view_actions_push(&q, (sc_view_action){.kind = SC_VIEW_ACT_PICK, .a = 5, .b = 6});
    sc_view_actions_push(&q, (sc_view_action){.kind = SC_VIEW_ACT_DOLLY, .a = 2});
    sc_view_actions_push(&q, (sc_view_action){.kind = SC_VIEW_ACT_DOLLY, .a = 1.5});
    sc_view_actions_push(&q, (sc_view_action){.kind = SC_VIEW_ACT_ORBIT, .a = 1});
    int n = sc_view_actions_take(&q, out);
    assert_int_equal(n, 4);
    assert_int_equal(q.count, 0);
    assert_int_equal(out[0].kind, SC_VIEW_ACT_ORBIT);
    sc_assert_near(out[0].a, 1.0, 1e-12);
    sc_assert_near(out[0].b, -2.0, 1e-12);
    assert_true(out[1].kind == SC_VIEW_ACT_PICK && out[1].a == 5 && out[1].b == 6);
    assert_true(out[2].kind == SC_VIEW_ACT_DOLLY && out[2].a == 3);
    assert_true(out[3].kind == SC_VIEW_ACT_ORBIT && out[3].a == 1);
    /* Picks are never folded; a full queue drops and counts. */
    for (int i = 0; i < SC_VIEW_ACTIONS_MAX + 5; ++i)
        sc_view_actions_push(&q, (sc_view_action){.kind = SC_VIEW_ACT_PICK, .a = i});
    assert_int_equal(q.count, SC_VIEW_ACTIONS_MAX);
    assert_int_equal(q.dropped, 5);
    assert_int_equal(sc_view_actions_take(&q, out), SC_VIEW_ACTIONS_MAX);
    assert_true(out[SC_VIEW_ACTIONS_MAX - 1].a == SC_VIEW_ACTIONS_MAX - 1);
}

static void test_hud_line(void **state)
{
    (void)state;
    sc_view_hud h = {.name = "bracket.igs",
                     .frame_ms = 250,
                     .pass_count = 2,
                     .pass_name = {"geometry", "composite"},
                     .pass_ms = {200.25, 4},
                     .aa = "coverage",
                     .trim = "kd",
                     .iso = true,
                     .iso_value = 8,
                     .alpha = 0.5,
                     .iso_index = 0,
                     .iso_count = 2};
    char full[512];
    sc_view_hud_format(&h, full, sizeof full);
    assert_string_equal(full, "bracket.igs | 4.0 fps (250 ms) | geometry 200.2 ms, composite 4.0 ms | aa "
                              "coverage, trim kd | iso 1/2 = 8 alpha 0.50");
    /* Every prefix length: a prefix of the full line, terminated. */
    for (size_t cap = 1; cap <= strlen(full) + 1; ++cap) {
        char buf[512];
        memset(buf, 'x', sizeof buf);
        sc_view_hud_format(&h, buf, cap);
        assert_int_equal(strlen(buf), cap - 1);
        assert_memory_equal(buf, full, cap - 1);
        assert_true(buf[cap] == 'x');
    }
    sc_view_hud_format(&(sc_view_hud){0}, full, sizeof full);
    assert_string_equal(full, "splinecast view");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_drag_totals_do_not_depend_on_steps),
        cmocka_unit_test(test_click_is_a_pick_and_moves_nothing),
        cmocka_unit_test(test_keys_and_wheel),
        cmocka_unit_test(test_script_parses_every_event),
        cmocka_unit_test(test_script_errors_name_the_line),
        cmocka_unit_test(test_action_queue_folds_and_orders),
        cmocka_unit_test(test_hud_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
