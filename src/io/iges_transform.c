/* IGES transformation matrices (entity 124, IGES 5.3 §4.21): x' = R x + T, stored as the
 * 3x4 row-major matrix model/model.h applies. A 124 may itself point to another 124 in its
 * directory entry; the chain is applied innermost first (§4.21: "the transformation is
 * applied first, then the one it references"). */
#include "io/iges_file.h"

#include <string.h>

void iges_matrix_identity(double m[12])
{
    memset(m, 0, 12 * sizeof *m);
    m[0] = m[5] = m[10] = 1.0;
}

int iges_matrix_is_identity(const double m[12])
{
    double id[12];
    iges_matrix_identity(id);
    return memcmp(id, m, sizeof id) == 0;
}

/* out = a * b (b applied first). out may alias neither input. */
void iges_matrix_mul(const double a[12], const double b[12], double out[12])
{
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) {
            double v = c == 3 ? a[4 * r + 3] : 0.0;
            for (int k = 0; k < 3; ++k)
                v += a[4 * r + k] * b[4 * k + c];
            out[4 * r + c] = v;
        }
    }
}

sc_status iges_transform_matrix(iges_file *f, int idx, int depth, double m[12])
{
    if (f->ent[idx].type != 124)
        return iges_fail(f, idx, SC_ERR_PARSE, "used as a transformation but is not a 124 entity");
    if (depth > IGES_MAX_DEPTH)
        return iges_fail(f, idx, SC_ERR_PARSE, "transformation chain deeper than %d (cycle?)",
                         IGES_MAX_DEPTH);
    double self[12];
    sc_status st = iges_reals(f, idx, 1, 12, self);
    if (st != SC_OK)
        return st;
    int parent;
    st = iges_de_to_index(f, idx, f->ent[idx].transform, &parent);
    if (st != SC_OK)
        return st;
    if (parent < 0) {
        memcpy(m, self, sizeof self);
        return SC_OK;
    }
    double pm[12];
    st = iges_transform_matrix(f, parent, depth + 1, pm);
    if (st != SC_OK)
        return st;
    iges_matrix_mul(pm, self, m);
    return SC_OK;
}

sc_status iges_entity_matrix(iges_file *f, int idx, double m[12])
{
    int t;
    sc_status st = iges_de_to_index(f, idx, f->ent[idx].transform, &t);
    if (st != SC_OK)
        return st;
    if (t < 0) {
        iges_matrix_identity(m);
        return SC_OK;
    }
    return iges_transform_matrix(f, t, 1, m);
}
