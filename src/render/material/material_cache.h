/* Programs cached per (renderer, material) pair (thesis §5.5.1.2): a renderer's template with its
 * defines and a material spliced in composes to one source text per stage, and equal texts share
 * one linked program. Objects with the same material and renderer settings compile once, and an
 * object re-created after a change that does not touch its shaders (a transform, an isovalue)
 * compiles nothing. Uniform values are per draw (material_gpu.c), so sharing is safe. The frame
 * owns one cache (sc_frame_program_cache); programs live until released and then stay cached,
 * up to SC_PROGRAM_CACHE_UNUSED unused ones (least recently used go first). */
#ifndef SC_RENDER_MATERIAL_CACHE_H
#define SC_RENDER_MATERIAL_CACHE_H

#include "gpu/shader_lib.h"

enum { SC_PROGRAM_CACHE_UNUSED = 32 };

typedef struct sc_program_cache sc_program_cache;

sc_status sc_program_cache_create(sc_program_cache **out, sc_error *err);
/* Drops the owner's hold. The cache and its programs go when the last program got from it is
 * released too, so a renderer may outlive the frame that owns the cache (the GL context must
 * still be current). Accepts NULL. */
void sc_program_cache_destroy(sc_program_cache *cache);
/* The program for desc, compiled on a miss; each get needs one release. */
sc_status sc_program_cache_get(sc_program_cache *cache, const sc_program_desc *desc, GLuint *program,
                               sc_error *err);
/* Accepts 0 (no program). */
void sc_program_cache_release(sc_program_cache *cache, GLuint program);
/* Programs compiled so far (tests: a hit compiles nothing). */
int sc_program_cache_compiles(const sc_program_cache *cache);

#endif
