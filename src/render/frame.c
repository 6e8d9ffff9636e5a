#include "render/frame.h"

#include "render/downsample.h"

#include "core/alloc.h"
#include "core/error.h"
#include "gpu/gl_error.h"

#include <stdlib.h>
#include <string.h>

typedef struct geometry {
    sc_geometry_draw_fn draw;
    void *renderer;
    bool transparent; /* its programs may write the A-buffer */
    bool speculative; /* it has opaque-speculative twins of them (sc_frame_speculating) */
    bool edges;       /* its partial fragments come from edge coverage (sc_frame_add_edge_geometry) */
} geometry;

struct sc_frame {
    sc_gpu_context *gpu;
    sc_frame_desc desc;
    sc_camera camera;
    sc_gbuffer gbuffer;
    sc_abuffer abuffer;
    sc_composite composite;
    sc_fxaa fxaa;
    sc_outline outline;
    sc_crackfill_gpu crackfill;
    sc_downsample downsample;
    sc_pipeline *pipeline;
    geometry *geometries;
    size_t geometry_count, geometry_capacity;
    int k, sample_w, sample_h;   /* supersampling; the G-buffer's size (k x the image's) */
    sc_gpu_texture color, final; /* composite output (sample size), FXAA / downsample output */
    sc_gpu_texture outlined;     /* outline output (sample size) */
    GLuint color_fbo, final_fbo, outlined_fbo;
    const sc_gpu_texture *output; /* what the last frame ended in */
    sc_light *lights;             /* the frame's copy of the rig's lights */
    int light_count;
    size_t light_capacity;
    double ambient;
    sc_light_rig rig; /* the three above, for sc_frame_lights */
    sc_light_grid light_grid;
    void *owner;
    bool abuffer_used; /* the last frame drew programs that may write the A-buffer */
    sc_program_cache *programs;
    /* Opaque speculation (below): whether this frame draws speculative geometry with its
     * opaque twins; frames to wait before trying again after a miss, and that wait doubled
     * per miss (bounded); whether the lists may hold anything (else the clear is skipped). */
    bool speculating, redrawing; /* redrawing: this frame missed and is being drawn again */
    int speculation_wait, speculation_backoff;
    unsigned speculation_misses;
    bool abuffer_dirty;
};

/* Opaque speculation. A material that may write alpha < 1 (a uniform, a texture, the view angle
 * decides) needs the A-buffer path, and the mere presence of SSBO writes costs every fragment
 * its early depth test — on llvmpipe +66 % for an opaque hairball and more for a light scene,
 * where the thesis's GPU lost 4 % (§5.6). So such geometry is drawn with an opaque twin of its
 * program (common/fragment_interface.glsl: no SSBO access, every fragment to the G-buffer, one
 * with alpha < 1 marked there) whenever the last frames saw no transparent fragment from it. The
 * composite counts the marked surfaces it shades; the count is read at the frame's end
 * (frame_end), and a frame that met one is drawn again at once with the A-buffer programs, so
 * the speculation never shows. After a miss the frame waits 1, 2, 4 .. SPECULATION_MAX_WAIT
 * frames before it speculates again: a scene that stays transparent pays one extra geometry
 * pass in that many frames. Edge coverage is the exception: a view that shows one edge shows it
 * in the next frame too, so a countdown would miss again and again (bench aa's coverage frames
 * would draw twice at frames 1, 3, 6, 11 ..); with such geometry in the frame, speculation waits
 * for a frame whose A-buffer stayed empty (a close-up, edges out of view). */
#define SPECULATION_MAX_WAIT 64

static bool has_speculative(const sc_frame *f)
{
    for (size_t i = 0; i < f->geometry_count; ++i)
        if (f->geometries[i].speculative)
            return true;
    return false;
}

static bool has_edges(const sc_frame *f)
{
    for (size_t i = 0; i < f->geometry_count; ++i)
        if (f->geometries[i].edges)
            return true;
    return false;
}

/* Whether this frame draws any program with the A-buffer path. */
static bool draws_abuffer_programs(const sc_frame *f)
{
    for (size_t i = 0; i < f->geometry_count; ++i)
        if (f->geometries[i].transparent && !(f->speculating && f->geometries[i].speculative))
            return true;
    return false;
}

/* Thesis §5.6's opaque-only case: when no geometry can write the A-buffer, the frame neither
 * clears nor resolves it and the compositor does not walk its lists. */
static bool uses_abuffer(const sc_frame *f)
{
    for (size_t i = 0; i < f->geometry_count; ++i)
        if (f->geometries[i].transparent)
            return true;
    return false;
}

static sc_status pass_clear(void *user, bool *restart, sc_error *err)
{
    (void)restart;
    sc_frame *f = user;
    sc_gbuffer_clear(&f->gbuffer);
    f->speculating = f->speculation_wait == 0 && has_speculative(f);
    f->abuffer_used = draws_abuffer_programs(f);
    if (!uses_abuffer(f)) {
        f->abuffer.last_needed = f->abuffer.last_rejected = f->abuffer.last_truncated = 0;
        f->abuffer.last_missed = 0;
        return SC_OK;
    }
    if (!f->abuffer_used) {
        f->abuffer.last_needed = f->abuffer.last_rejected = 0; /* nothing can insert */
        return sc_abuffer_reset_counters(&f->abuffer, err);
    }
    if (!f->abuffer_dirty)
        return sc_abuffer_reset_counters(&f->abuffer, err); /* the lists are empty already */
    f->abuffer_dirty = false;
    return sc_abuffer_clear(&f->abuffer, err);
}

static sc_status pass_geometry(void *user, bool *restart, sc_error *err)
{
    (void)restart;
    sc_frame *f = user;
    sc_gbuffer_bind(&f->gbuffer);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    sc_abuffer_bind(&f->abuffer);
    for (size_t i = 0; i < f->geometry_count; ++i) {
        sc_status st = f->geometries[i].draw(f->geometries[i].renderer, f, err);
        if (st != SC_OK)
            return st;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return sc_gl_check("geometry pass", err);
}

/* After a speculative frame: a transparent fragment went to the G-buffer if the count is not
 * zero; then the frame is drawn again at once, properly, and speculation waits (doubling). */
static void speculation_check(sc_frame *f, bool *restart)
{
    if (f->abuffer.last_missed) {
        f->speculation_misses++;
        f->speculation_backoff = f->speculation_backoff ? 2 * f->speculation_backoff : 1;
        if (f->speculation_backoff > SPECULATION_MAX_WAIT)
            f->speculation_backoff = SPECULATION_MAX_WAIT;
        f->speculation_wait = f->speculation_backoff;
        f->redrawing = true;
        *restart = true;
    } else if (!*restart) {
        f->speculation_backoff = 0;
    }
}

static sc_status pass_abuffer(void *user, bool *restart, sc_error *err)
{
    sc_frame *f = user;
    /* Only A-buffer programs insert: without them there is nothing to resolve, and a
     * speculative frame's count is read at its end (frame_end). */
    if (!f->abuffer_used)
        return SC_OK;
    f->abuffer_dirty = true; /* locks, cull depths and links */
    sc_status st = sc_abuffer_resolve(&f->abuffer, restart, err);
    if (st != SC_OK)
        return st;
    if (!f->speculating && !*restart && !f->redrawing && has_speculative(f)) {
        /* The first frame, or waiting after a miss; a frame with no transparent fragment at
         * all (nothing allocated or rejected) ends the wait at once, and with edge geometry
         * only such a frame does. */
        const bool none = f->abuffer.last_needed == 0 && f->abuffer.last_rejected == 0;
        f->speculation_wait = none ? 0 : has_edges(f) ? f->speculation_wait : f->speculation_wait - 1;
    }
    return SC_OK;
}

static sc_status pass_crackfill(void *user, bool *restart, sc_error *err)
{
    (void)restart;
    sc_frame *f = user;
    sc_crackfill_desc d = {.tolerance = f->desc.crack_tolerance};
    return sc_crackfill_gpu_run(&f->crackfill, &f->gbuffer, &d, err);
}

static sc_status pass_lights(void *user, bool *restart, sc_error *err)
{
    (void)restart;
    sc_frame *f = user;
    const sc_light_rig rig = {f->lights, f->light_count, f->ambient};
    return sc_light_grid_build(&f->light_grid, &rig, &f->camera, err);
}

static sc_status pass_composite(void *user, bool *restart, sc_error *err)
{
    (void)restart;
    sc_frame *f = user;
    glBindFramebuffer(GL_FRAMEBUFFER, f->color_fbo);
    glViewport(0, 0, f->sample_w, f->sample_h);
    /* Lists into which nothing was inserted need no traversal: the G-buffer alone is the image. */
    const bool lists = f->abuffer_used && f->abuffer.last_needed > 0;
    sc_status st =
        sc_composite_run(&f->composite, &f->gbuffer, &f->abuffer, lists, &f->camera, f->desc.shading,
                         f->desc.background, &f->light_grid, f->desc.tonemap, f->desc.exposure, err);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    f->abuffer.last_truncated = 0;
    if (st == SC_OK && lists && f->abuffer.insert == SC_ABUFFER_INSERT_POST_SORT)
        st = sc_abuffer_read_truncated(&f->abuffer, err);
    f->output = &f->color;
    return st;
}

/* The end of a speculative frame: its miss count is read only once every pass is issued. Read
 * after the geometry or the composite, it split the frame in two (llvmpipe then rasterised the
 * rest as a second scene: +11 % wall on the gallery); here it rides on the wait for the frame's
 * GPU timers that follows (sc_pipeline_set_finish), so the frame has no stall of its own. */
static sc_status frame_end(void *user, bool *restart, sc_error *err)
{
    sc_frame *f = user;
    if (!f->speculating)
        return SC_OK;
    sc_status st = sc_abuffer_read_missed(&f->abuffer, err);
    if (st == SC_OK)
        speculation_check(f, restart);
    return st;
}

/* What the post passes read: the last pass's image. */
static const sc_gpu_texture *post_source(const sc_frame *f)
{
    return f->output ? f->output : &f->color;
}

static sc_status pass_outline(void *user, bool *restart, sc_error *err)
{
    (void)restart;
    sc_frame *f = user;
    glBindFramebuffer(GL_FRAMEBUFFER, f->outlined_fbo);
    glViewport(0, 0, f->sample_w, f->sample_h);
    sc_status st = sc_outline_run(&f->outline, post_source(f), &f->gbuffer, f->desc.outline_color, err);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    f->output = &f->outlined;
    return st;
}

static sc_status pass_fxaa(void *user, bool *restart, sc_error *err)
{
    (void)restart;
    sc_frame *f = user;
    glBindFramebuffer(GL_FRAMEBUFFER, f->final_fbo);
    glViewport(0, 0, f->desc.width, f->desc.height);
    sc_status st = sc_fxaa_run(&f->fxaa, post_source(f), err);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    f->output = &f->final;
    return st;
}

static sc_status pass_downsample(void *user, bool *restart, sc_error *err)
{
    (void)restart;
    sc_frame *f = user;
    glBindFramebuffer(GL_FRAMEBUFFER, f->final_fbo);
    glViewport(0, 0, f->desc.width, f->desc.height);
    sc_status st = sc_downsample_run(&f->downsample, post_source(f), f->k, err);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    f->output = &f->final;
    return st;
}

static sc_status target(sc_gpu_texture *tex, GLuint *fbo, int w, int h, sc_error *err)
{
    sc_status st = sc_gpu_texture_create(tex, w, h, GL_RGBA8, err);
    if (st != SC_OK)
        return st;
    glCreateFramebuffers(1, fbo);
    glNamedFramebufferTexture(*fbo, GL_COLOR_ATTACHMENT0, tex->id, 0);
    if (glCheckNamedFramebufferStatus(*fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        return sc_error_set(err, SC_ERR_GPU, NULL, 0, -1, "colour target incomplete");
    return SC_OK;
}

sc_status sc_frame_create(sc_gpu_context *gpu, const sc_frame_desc *desc, sc_frame **out, sc_error *err)
{
    *out = NULL;
    if (!gpu || !desc || desc->width <= 0 || desc->height <= 0)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "a frame needs a GPU context and a size");
    const int k = desc->supersample > 1 ? desc->supersample : 1;
    if (k > 8 || (long)desc->width * k > 16384 || (long)desc->height * k > 16384)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "supersampling %d x of %dx%d: at most 8 x and 16384 samples a side", k,
                            desc->width, desc->height);
    sc_frame *f = sc_calloc(1, sizeof *f);
    if (!f)
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for a frame");
    f->gpu = gpu;
    f->desc = *desc;
    f->k = k, f->sample_w = desc->width * k, f->sample_h = desc->height * k;
    if (!f->desc.max_restarts)
        f->desc.max_restarts = 2;
    if (!(f->desc.exposure > 0))
        f->desc.exposure = 1;
    f->speculation_wait = 1; /* the first frame learns whether there is any transparency */
    f->abuffer_dirty = true;
    /* Until the caller sets one: at (0, 0, 1) looking at the origin. */
    f->camera = (sc_camera){.eye = sc_v3(0, 0, 1),
                            .target = sc_v3(0, 0, 0),
                            .up = sc_v3(0, 1, 0),
                            .fov_y_deg = 60,
                            .near_plane = 0.1,
                            .far_plane = 100,
                            .width = f->sample_w,
                            .height = f->sample_h};
    sc_abuffer_desc ad = {.width = f->sample_w,
                          .height = f->sample_h,
                          .budget = desc->abuffer_budget,
                          .max_budget = desc->abuffer_max_budget,
                          .insert = desc->insert,
                          .saturation = desc->abuffer_saturation};
    sc_status st = sc_gbuffer_create(&f->gbuffer, f->sample_w, f->sample_h, err);
    if (st == SC_OK)
        st = sc_abuffer_create(&f->abuffer, &ad, sc_gpu_context_caps(gpu), err);
    if (st == SC_OK)
        st = sc_light_grid_create(&f->light_grid, sc_gpu_context_caps(gpu), desc->light_raster,
                                  desc->light_tile, err);
    if (st == SC_OK)
        st = sc_frame_set_lights(f, NULL, err);
    if (st == SC_OK)
        st = sc_composite_create(&f->composite, &f->abuffer, err);
    if (st == SC_OK)
        st = sc_fxaa_create(&f->fxaa, err);
    if (st == SC_OK && k > 1)
        st = sc_downsample_create(&f->downsample, err);
    if (st == SC_OK)
        st = sc_outline_create(&f->outline, err);
    if (st == SC_OK && desc->crack_fill)
        st = sc_crackfill_gpu_create(&f->crackfill, f->sample_w, f->sample_h, err);
    if (st == SC_OK)
        st = target(&f->color, &f->color_fbo, f->sample_w, f->sample_h, err);
    if (st == SC_OK)
        st = target(&f->final, &f->final_fbo, desc->width, desc->height, err);
    if (st == SC_OK)
        st = target(&f->outlined, &f->outlined_fbo, f->sample_w, f->sample_h, err);
    if (st == SC_OK)
        st = sc_pipeline_create(f->desc.max_restarts + 1, &f->pipeline, err); /* + a speculation miss */
    if (st == SC_OK)
        st = sc_program_cache_create(&f->programs, err);
    const sc_pass_desc passes[] = {
        {"clear", pass_clear, f, false},
        {"geometry", pass_geometry, f, false},
        {"abuffer", pass_abuffer, f, false},
        {"crackfill", pass_crackfill, f, !desc->crack_fill},
        {"lights", pass_lights, f, false},
        {"composite", pass_composite, f, false},
        {"outline", pass_outline, f, !desc->outline},
        {"fxaa", pass_fxaa, f, desc->no_fxaa || k > 1},
        {"downsample", pass_downsample, f, k == 1},
    };
    for (size_t i = 0; st == SC_OK && i < sizeof passes / sizeof passes[0]; ++i)
        st = sc_pipeline_add(f->pipeline, &passes[i], err);
    if (st == SC_OK)
        sc_pipeline_set_finish(f->pipeline, frame_end, f);
    if (st != SC_OK) {
        sc_frame_destroy(f);
        return st;
    }
    *out = f;
    return SC_OK;
}

void sc_frame_destroy(sc_frame *f)
{
    if (!f)
        return;
    sc_pipeline_destroy(f->pipeline);
    if (f->color_fbo)
        glDeleteFramebuffers(1, &f->color_fbo);
    if (f->final_fbo)
        glDeleteFramebuffers(1, &f->final_fbo);
    sc_gpu_texture_destroy(&f->color);
    sc_gpu_texture_destroy(&f->final);
    sc_gpu_texture_destroy(&f->outlined);
    if (f->outlined_fbo)
        glDeleteFramebuffers(1, &f->outlined_fbo);
    sc_fxaa_destroy(&f->fxaa);
    sc_downsample_destroy(&f->downsample);
    sc_outline_destroy(&f->outline);
    sc_crackfill_gpu_destroy(&f->crackfill);
    sc_composite_destroy(&f->composite);
    sc_light_grid_destroy(&f->light_grid);
    free(f->lights);
    sc_abuffer_destroy(&f->abuffer);
    sc_gbuffer_destroy(&f->gbuffer);
    sc_program_cache_destroy(f->programs);
    free(f->geometries);
    free(f);
}

static sc_status add(sc_frame *f, sc_geometry_draw_fn draw, void *renderer, bool transparent,
                     bool speculative, bool edges, sc_error *err)
{
    if (!draw)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "geometry without a draw function");
    if (sc_grow((void **)&f->geometries, &f->geometry_capacity, f->geometry_count + 1, sizeof(geometry)))
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory adding geometry");
    f->geometries[f->geometry_count++] = (geometry){draw, renderer, transparent, speculative, edges};
    return SC_OK;
}

sc_status sc_frame_add_geometry(sc_frame *f, sc_geometry_draw_fn draw, void *renderer, sc_error *err)
{
    return add(f, draw, renderer, true, false, false, err);
}

sc_status sc_frame_add_speculative_geometry(sc_frame *f, sc_geometry_draw_fn draw, void *renderer,
                                            sc_error *err)
{
    return add(f, draw, renderer, true, true, false, err);
}

sc_status sc_frame_add_edge_geometry(sc_frame *f, sc_geometry_draw_fn draw, void *renderer, sc_error *err)
{
    return add(f, draw, renderer, true, true, true, err);
}

bool sc_frame_speculating(const sc_frame *f)
{
    return f->speculating;
}

unsigned sc_frame_speculation_misses(const sc_frame *f)
{
    return f->speculation_misses;
}

sc_status sc_frame_add_opaque_geometry(sc_frame *f, sc_geometry_draw_fn draw, void *renderer, sc_error *err)
{
    return add(f, draw, renderer, false, false, false, err);
}

bool sc_frame_abuffer_used(const sc_frame *f)
{
    return f->abuffer_used;
}

void sc_frame_clear_geometry(sc_frame *f)
{
    f->geometry_count = 0;
}

void sc_frame_set_camera(sc_frame *f, const sc_camera *camera)
{
    f->camera = *camera;
    /* the projection depends on the aspect only, which this keeps; pixel-based quantities
     * (tessellation targets, the ray caster's rays) follow the samples */
    f->camera.width *= f->k, f->camera.height *= f->k;
}

sc_status sc_frame_set_lights(sc_frame *f, const sc_light_rig *rig, sc_error *err)
{
    const sc_light_rig r = rig ? *rig : sc_light_rig_default();
    if (r.count > 0 && sc_grow((void **)&f->lights, &f->light_capacity, (size_t)r.count, sizeof(sc_light)))
        return sc_error_set(err, SC_ERR_NOMEM, NULL, 0, -1, "out of memory for %d lights", r.count);
    if (r.count > 0)
        memcpy(f->lights, r.lights, (size_t)r.count * sizeof(sc_light));
    f->light_count = r.count > 0 ? r.count : 0;
    f->ambient = r.ambient;
    f->rig = (sc_light_rig){f->lights, f->light_count, f->ambient};
    return SC_OK;
}

const sc_light_grid *sc_frame_light_grid(const sc_frame *f)
{
    return &f->light_grid;
}

void sc_frame_set_owner(sc_frame *f, void *owner)
{
    f->owner = owner;
}

void *sc_frame_owner(const sc_frame *f)
{
    return f->owner;
}

sc_status sc_frame_present(const sc_frame *f, sc_error *err)
{
    if (!f->output)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "no composited frame to present");
    const GLuint src = f->output == &f->final      ? f->final_fbo
                       : f->output == &f->outlined ? f->outlined_fbo
                                                   : f->color_fbo;
    glBlitNamedFramebuffer(src, 0, 0, 0, f->desc.width, f->desc.height, 0, 0, f->desc.width, f->desc.height,
                           GL_COLOR_BUFFER_BIT, GL_NEAREST);
    return sc_gl_check("present", err);
}
unsigned sc_frame_cracks_filled(const sc_frame *f)
{
    return f->desc.crack_fill ? f->crackfill.last_filled : 0;
}

const sc_camera *sc_frame_camera(const sc_frame *f)
{
    return &f->camera;
}

int sc_frame_supersample(const sc_frame *f)
{
    return f->k;
}

void sc_frame_image_size(const sc_frame *f, int *width, int *height)
{
    if (width)
        *width = f->desc.width;
    if (height)
        *height = f->desc.height;
}
void sc_frame_set_shading(sc_frame *f, sc_shading shading)
{
    f->desc.shading = shading;
}

sc_shading sc_frame_shading(const sc_frame *f)
{
    return f->desc.shading;
}

const sc_light_rig *sc_frame_lights(const sc_frame *f)
{
    return &f->rig;
}

const float *sc_frame_background(const sc_frame *f)
{
    return f->desc.background;
}

sc_status sc_frame_render(sc_frame *f, sc_error *err)
{
    f->output = NULL;
    f->redrawing = false;
    return sc_pipeline_run(f->pipeline, err);
}

sc_status sc_frame_read_color(const sc_frame *f, uint8_t *rgba, size_t size, sc_error *err)
{
    if (!f->output)
        return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1,
                            "no composited frame to read (composite disabled?)");
    return sc_gpu_texture_read(f->output, GL_RGBA, GL_UNSIGNED_BYTE, size, rgba, err);
}

void sc_frame_shader_defines(const sc_frame *f, sc_shader_define out[SC_ABUFFER_DEFINE_COUNT])
{
    sc_abuffer_defines(&f->abuffer, out);
}

sc_program_cache *sc_frame_program_cache(const sc_frame *f)
{
    return f->programs;
}

sc_pipeline *sc_frame_pipeline(sc_frame *f)
{
    return f->pipeline;
}
const sc_gbuffer *sc_frame_gbuffer(const sc_frame *f)
{
    return &f->gbuffer;
}
const sc_gpu_caps *sc_frame_caps(const sc_frame *f)
{
    return sc_gpu_context_caps(f->gpu);
}

const sc_abuffer *sc_frame_abuffer(const sc_frame *f)
{
    return &f->abuffer;
}
