/* C reference of passes 1-2 (thesis §4.6.1.2, §4.6.2): rasterises the hull triangles on the CPU
 * with pixel-centre sampling and returns each pixel's list sorted by depth, for the GPU tests.
 *
 * It does not reproduce GL's exact coverage: the GPU snaps vertices to sub-pixel precision (1/256
 * pixel on llvmpipe) and applies the top-left rule, so a pixel centre within a hair of an edge may
 * go either way. The reference therefore flags every pixel whose centre lies within edge_eps
 * pixels of an edge of a drawn triangle; away from them coverage is unambiguous and the lists
 * must agree as multisets (face, side, depth within tolerance). */
#ifndef SC_RENDER_VOLUME_INTERVAL_LIST_REF_H
#define SC_RENDER_VOLUME_INTERVAL_LIST_REF_H

#include "render/volume/interval_list.h"
#include "render/volume/pass1.h"

/* out: sorted lists (ties by face, then front before back); *near_edge: width*height flags,
 * malloc'ed, 1 where coverage is ambiguous. Triangles must lie between the near and far planes
 * (SC_ERR_UNSUPPORTED otherwise: the reference does not clip). */
sc_status sc_ilist_ref_build(const sc_hull_mesh_desc *mesh, const uint32_t *faces, uint32_t face_count,
                             const float model_view[16], const float mvp[16], int width, int height,
                             double edge_eps, sc_ilist_host *out, unsigned char **near_edge, sc_error *err);

#endif
