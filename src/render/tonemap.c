#include "render/tonemap.h"

double sc_tonemap_apply(sc_tonemap op, double exposure, double c)
{
    c *= exposure;
    if (op == SC_TONEMAP_REINHARD)
        return c / (1.0 + c);
    if (op == SC_TONEMAP_ACES) /* K. Narkowicz, "ACES Filmic Tone Mapping Curve", 2015 */
        return c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14);
    return c;
}

const char *sc_tonemap_name(sc_tonemap op)
{
    static const char *const names[] = {"none", "reinhard", "aces"};
    return (unsigned)op < 3 ? names[op] : NULL;
}
