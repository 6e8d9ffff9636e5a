/* Area of a trimmed face, for checking imported faces against an independent oracle (OCCT's
 * BRepGProp face areas in corpus_step): the midpoint rule over an n x n grid of the surface's
 * parameter domain (of its part inside the trim loops' box), |S_u x S_v| du dv at one random point per cell
 * (stratified: unbiased where the cells' centres would count every cell a boundary cuts, +4 % on a rectangle
 * on 24^2 cells) that the brute-force even-odd classifier (trim/reference.h) puts inside the trim loops; the
 * points are fixed by the face's entity number. A face without loops is the whole surface. */
#ifndef SC_TEST_FACE_AREA_H
#define SC_TEST_FACE_AREA_H

#include "model/model.h"

/* Area in model units squared; *inside (may be NULL) receives the number of inside cells, 0 for
 * a face whose trimmed region the grid does not see. Returns -1 if the classifier cannot be
 * built (out of memory, invalid curves). */
double sc_test_face_area(const sc_face *f, int n, int *inside);

#endif
