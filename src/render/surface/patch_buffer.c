#include "render/surface/patch_buffer.h"

#include "core/alloc.h"
#include "core/error.h"
#include "math/bbox.h"
#include "render/surface/normal_cone.h"

#include <stdlib.h>
#include <string.h>

static sc_vec3 euclid(const double *pw)
{
    return sc_v3(pw[0] / pw[3], pw[1] / pw[3], pw[2] / pw[3]);
}

void sc_patch_polygon_lengths(const sc_bezier_surface *p, double *e_u, double *e_v)
{
    int nu = p->degree_u + 1, nv = p->degree_v + 1;
    *e_u = 0, *e_v = 0;
    for (int j = 0; j < nv; ++j) {
        double len = 0;
        for (int i = 0; i + 1 < nu; ++i)
            len +=
                sc_v3_len(sc_v3_sub(euclid(p->pw + 4 * (j * nu + i + 1)), euclid(p->pw + 4 * (j * nu + i))));
        *e_u = fmax(*e_u, len);
    }
    for (int i = 0; i < nu; ++i) {
        double len = 0;
        for (int j = 0; j + 1 < nv; ++j)
            len += sc_v3_len(
                sc_v3_sub(euclid(p->pw + 4 * ((j + 1) * nu + i)), euclid(p->pw + 4 * (j * nu + i))));
        *e_v = fmax(*e_v, len);
    }
}

void sc_patch_buffer_free(sc_patch_buffer *b)
{
    if (!b)
        return;
    free(b->patches);
    free(b->points);
    free(b->cones);
    memset(b, 0, sizeof *b);
}

sc_status sc_patch_buffer_build(const sc_model *m, sc_patch_buffer *out, sc_error *err)
{
    memset(out, 0, sizeof *out);
    size_t n_patches = 0, n_points = 0;
    sc_box3 box = sc_box3_empty();
    for (int f = 0; f < m->n_faces; ++f)
        for (int k = 0; k < m->faces[f].n_patches; ++k) {
            const sc_bezier_surface *p = &m->faces[f].patches[k];
            size_t np = (size_t)(p->degree_u + 1) * (size_t)(p->degree_v + 1);
            for (size_t i = 0; i < np; ++i)
                sc_box3_add(&box, euclid(p->pw + 4 * i));
            n_points += np;
            ++n_patches;
        }
    if (n_patches > UINT32_MAX / 2 || n_points > UINT32_MAX / 2)
        return sc_error_set(err, SC_ERR_NOMEM, m->source, 0, -1, "model too large for the GPU patch buffer");
    out->patches = sc_calloc(n_patches, sizeof *out->patches);
    out->points = sc_calloc(n_points, 4 * sizeof(float));
    out->cones = sc_calloc(n_patches, 4 * sizeof(float));
    if (!out->patches || !out->points || !out->cones) {
        sc_patch_buffer_free(out);
        return sc_error_set(err, SC_ERR_NOMEM, m->source, 0, -1, "cannot allocate %zu patches", n_patches);
    }
    sc_vec3 c = n_patches ? sc_v3_scale(sc_v3_add(box.min, box.max), 0.5) : sc_v3(0, 0, 0);
    out->origin[0] = c.x, out->origin[1] = c.y, out->origin[2] = c.z;
    out->radius = n_patches ? 0.5 * sc_box3_diag(box) : 1.0;

    sc_vec3 *tmp = NULL;
    size_t tmp_cap = 0;
    size_t pt = 0, pi = 0;
    for (int f = 0; f < m->n_faces; ++f) {
        const sc_face *face = &m->faces[f];
        for (int k = 0; k < face->n_patches; ++k, ++pi) {
            const sc_bezier_surface *p = &face->patches[k];
            size_t np = (size_t)(p->degree_u + 1) * (size_t)(p->degree_v + 1);
            if (sc_grow((void **)&tmp, &tmp_cap, np, sizeof *tmp)) {
                free(tmp);
                sc_patch_buffer_free(out);
                return sc_error_set(err, SC_ERR_NOMEM, m->source, 0, face->entity, "out of memory");
            }
            for (size_t i = 0; i < np; ++i) {
                const double *q = p->pw + 4 * i;
                /* Recentre in homogeneous form: w*(x - c) = w*x - w*c. */
                out->points[4 * (pt + i) + 0] = (float)(q[0] - q[3] * c.x);
                out->points[4 * (pt + i) + 1] = (float)(q[1] - q[3] * c.y);
                out->points[4 * (pt + i) + 2] = (float)(q[2] - q[3] * c.z);
                out->points[4 * (pt + i) + 3] = (float)q[3];
                tmp[i] = sc_v3_sub(euclid(q), c);
            }
            sc_obb obb = sc_obb_fit(tmp, (int)np);
            sc_gpu_patch *g = &out->patches[pi];
            g->obb_center[0] = (float)obb.center.x, g->obb_center[1] = (float)obb.center.y;
            g->obb_center[2] = (float)obb.center.z;
            for (int a = 0; a < 3; ++a) {
                g->obb_axis[a][0] = (float)(obb.axis[a].x * obb.half[a]);
                g->obb_axis[a][1] = (float)(obb.axis[a].y * obb.half[a]);
                g->obb_axis[a][2] = (float)(obb.axis[a].z * obb.half[a]);
            }
            double e_u, e_v;
            sc_patch_polygon_lengths(p, &e_u, &e_v);
            g->e_u = (float)e_u;
            g->obb_axis[0][3] = (float)e_v;
            g->ctrl_offset = (uint32_t)pt;
            g->degrees = (uint32_t)p->degree_u | (uint32_t)p->degree_v << 16;
            g->face = (uint32_t)f;
            g->flags = (face->reversed ? 1u : 0u) | (face->n_loops > 0 ? 2u : 0u);
            g->domain[0] = (float)p->u0, g->domain[1] = (float)p->u1;
            g->domain[2] = (float)p->v0, g->domain[3] = (float)p->v1;
            double axis[3], cos_half = -2;
            sc_patch_normal_cone(p, axis, &cos_half);
            for (int a = 0; a < 3; ++a)
                out->cones[4 * pi + a] = (float)axis[a];
            /* rounded down to float: the float cone is never narrower than the double one */
            out->cones[4 * pi + 3] = cos_half < -1 ? -2.0f : nextafterf((float)cos_half, -2.0f);
            pt += np;
        }
    }
    free(tmp);
    out->n_patches = (int)n_patches;
    out->n_points = n_points;
    return SC_OK;
}
