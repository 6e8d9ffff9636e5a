/* Writes the geometry of the project's multi-patch volume sample: a bent beam of two patches,
 * a straight part (x in [0,4], height z in [0,1], thickness y in [0,0.5]) and a quarter-circle
 * bend turning upwards around the axis x = 4, z = 3 (exact circle: rational quadratic, two 45°
 * spans). Both patches use u along the beam, v across the height (v = 0 at z = 0 / the outer
 * radius) and w across the thickness, so they meet on patch 0's side 2 = patch 1's side 1 with
 * identical v,w bases. The stress field is added afterwards with `splinecast volume add-field`
 * (samples/README-volumes.md). Usage: gen_beam_stress OUT.xml */
#include "io/gismo_xml.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define SC_PI 3.14159265358979323846

static void set_knots(double *k, const double *src, int n)
{
    memcpy(k, src, sizeof(double) * (size_t)n);
}

static const double knots_quad2[] = {0, 0, 0, 0.5, 1, 1, 1};    /* straight part: two spans */
static const double knots_arc[] = {0, 0, 0, 0.5, 0.5, 1, 1, 1}; /* two 45° arcs */
static const double knots_v[] = {0, 0, 0, 0.5, 1, 1, 1};        /* two spans across the height */
static const double knots_w[] = {0, 0, 1, 1};
/* Heights at the v Greville points 0, 1/4, 3/4, 1: z = v, linear across the section. */
static const double height[4] = {0.0, 0.25, 0.75, 1.0}, thick[2] = {0.0, 0.5};

static int fail(const sc_error *err)
{
    char buf[1024];
    sc_error_format(err, buf, sizeof buf);
    fprintf(stderr, "gen_beam_stress: %s\n", buf);
    return 1;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: gen_beam_stress OUT.xml\n");
        return 2;
    }
    sc_error err = {0};
    sc_volume_model *m;
    if (sc_volume_model_create(&m, &err) != SC_OK)
        return fail(&err);

    sc_nurbs_volume straight, bend;
    const int ds[3] = {2, 2, 1}, ns[3] = {4, 4, 2}, nb[3] = {5, 4, 2};
    if (sc_nurbs_volume_init(&straight, ds, ns, 3) != SC_OK ||
        sc_nurbs_volume_init(&bend, ds, nb, 3) != SC_OK)
        return fprintf(stderr, "gen_beam_stress: out of memory\n"), 1;
    set_knots(straight.knots[0], knots_quad2, 7), set_knots(bend.knots[0], knots_arc, 8);
    for (int d = 1; d < 3; ++d) {
        set_knots(straight.knots[d], d == 1 ? knots_v : knots_w, d == 1 ? 7 : 4);
        set_knots(bend.knots[d], d == 1 ? knots_v : knots_w, d == 1 ? 7 : 4);
    }
    /* Straight part: Greville points of the u basis are 0, 1/4, 3/4, 1, so x = 4 * greville
     * parameterises the length linearly. */
    const double gx[4] = {0, 1, 3, 4};
    const double c45 = cos(SC_PI / 8); /* weight and radius factor of a 45° rational quadratic */
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 4; ++j) {
            for (int i = 0; i < 4; ++i) {
                double *p = straight.ctrl + 3 * ((k * 4 + j) * 4 + i);
                p[0] = gx[i], p[1] = thick[k], p[2] = height[j];
            }
            /* Bend: radius 3 - height around (4, 3), from angle -90° to 0°. */
            double r = 3.0 - height[j];
            for (int i = 0; i < 5; ++i) {
                double ang = -SC_PI / 2 + i * SC_PI / 8, rad = (i % 2) ? r / c45 : r;
                size_t t = (size_t)((k * 4 + j) * 5 + i);
                bend.ctrl[3 * t] = 4.0 + rad * cos(ang);
                bend.ctrl[3 * t + 1] = thick[k];
                bend.ctrl[3 * t + 2] = 3.0 + rad * sin(ang);
                bend.weights[t] = (i % 2) ? c45 : 1.0;
            }
        }
    int p0, p1;
    if (sc_volume_model_add_patch(m, &straight, 0, 0, &p0, &err) != SC_OK ||
        sc_volume_model_add_patch(m, &bend, 1, 1, &p1, &err) != SC_OK)
        return fail(&err);
    sc_nurbs_volume_free(&straight), sc_nurbs_volume_free(&bend);
    m->has_topology = 1;
    sc_volume_interface iface = {.patch = {p0, p1}, .side = {2, 1}, .n_extra = 2, .extra = {1, 1}};
    if (sc_volume_model_add_interface(m, &iface, &err) != SC_OK)
        return fail(&err);
    for (int side = 1; side <= 6; ++side) {
        if ((side != 2 && sc_volume_model_add_boundary(m, p0, side, &err) != SC_OK) ||
            (side != 1 && sc_volume_model_add_boundary(m, p1, side, &err) != SC_OK))
            return fail(&err);
    }
    if (sc_volume_model_validate(m, &err) != SC_OK || sc_gismo_xml_write(argv[1], m, &err) != SC_OK)
        return fail(&err);
    sc_volume_model_destroy(m);
    return 0;
}
