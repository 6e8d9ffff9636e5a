#include "view_hud.h"

#include <stdarg.h>
#include <stdio.h>

/* Appends to buf at *n, never past cap; *n stops at cap - 1 once the buffer is full. */
static void add(char *buf, size_t cap, size_t *n, const char *fmt, ...)
{
    if (*n + 1 >= cap)
        return;
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(buf + *n, cap - *n, fmt, ap);
    va_end(ap);
    if (k > 0)
        *n = *n + (size_t)k < cap ? *n + (size_t)k : cap - 1;
}

void sc_view_hud_format(const sc_view_hud *h, char *buf, size_t cap)
{
    size_t n = 0;
    if (!cap)
        return;
    buf[0] = '\0';
    add(buf, cap, &n, "%s", h->name ? h->name : "splinecast view");
    if (h->frame_ms > 0)
        add(buf, cap, &n, " | %.1f fps (%.0f ms)", 1000 / h->frame_ms, h->frame_ms);
    for (int i = 0; i < h->pass_count && i < SC_VIEW_HUD_MAX_PASSES; ++i)
        add(buf, cap, &n, "%s%s %.1f ms", i ? ", " : " | ", h->pass_name[i], h->pass_ms[i]);
    if (h->aa || h->trim)
        add(buf, cap, &n, " | aa %s, trim %s", h->aa ? h->aa : "-", h->trim ? h->trim : "-");
    if (h->iso)
        add(buf, cap, &n, " | iso %d/%d = %.6g alpha %.2f", h->iso_index + 1, h->iso_count, h->iso_value,
            h->alpha);
    if (h->stereo)
        add(buf, cap, &n, " | stereo %s, eye separation %.6g", h->stereo, h->eye_separation);
}
