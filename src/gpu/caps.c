/* Capability probe: what the driver offers and which algorithm variants that selects. Variants
 * are chosen here, once, so that every later module asks caps instead of re-testing extensions
 * (DESIGN.md: "Features are probed at start-up, not assumed"). */
#include "gpu/caps.h"

#include "core/error.h"

#include <cjson/cJSON.h>
#include <epoxy/gl.h>

#include <stdio.h>
#include <string.h>
#include <strings.h>

bool sc_gl_has_extension(const char *name)
{
    GLint n = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint i = 0; i < n; ++i) {
        const char *ext = (const char *)glGetStringi(GL_EXTENSIONS, (GLuint)i);
        if (ext && !strcmp(ext, name))
            return true;
    }
    return false;
}

static void copy_string(char *dst, size_t size, GLenum name)
{
    const char *s = (const char *)glGetString(name);
    snprintf(dst, size, "%s", s ? s : "");
}

static const char *const insert_names[SC_ABUFFER_INSERT_COUNT] = {
    [SC_ABUFFER_INSERT_CRITICAL_SECTION] = "PreSortCS",
    [SC_ABUFFER_INSERT_POST_SORT] = "PostSort",
    [SC_ABUFFER_INSERT_LOCK_FREE] = "PreSortLF",
    [SC_ABUFFER_INSERT_CRITICAL_SECTION_ET] = "PreSortCS*",
    [SC_ABUFFER_INSERT_LOCK_FREE_ET] = "PreSortLF*",
    [SC_ABUFFER_INSERT_LOCK_FREE_MERGE2_ET] = "PreSortLFMerge2*",
    [SC_ABUFFER_INSERT_POST_MERGE16] = "PostMerge16",
    [SC_ABUFFER_INSERT_LOCK_FREE32] = "PreSortLF32",
    [SC_ABUFFER_INSERT_LOCK_FREE32_ET] = "PreSortLF32*",
};

const char *sc_abuffer_insert_name(sc_abuffer_insert v)
{
    return (unsigned)v < SC_ABUFFER_INSERT_COUNT ? insert_names[v] : "unknown";
}

sc_status sc_abuffer_insert_parse(const char *name, sc_abuffer_insert *out, sc_error *err)
{
    for (int i = 0; name && i < SC_ABUFFER_INSERT_COUNT; ++i)
        if (!strcasecmp(name, insert_names[i])) {
            *out = (sc_abuffer_insert)i;
            return SC_OK;
        }
    char list[256] = "";
    for (int i = 0; i < SC_ABUFFER_INSERT_COUNT; ++i)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "", insert_names[i]);
    return sc_error_set(err, SC_ERR_INVALID, NULL, 0, -1, "unknown A-buffer strategy '%s' (one of %s)",
                        name ? name : "", list);
}

bool sc_abuffer_insert_available(const sc_gpu_caps *caps, sc_abuffer_insert v)
{
    if ((unsigned)v >= SC_ABUFFER_INSERT_COUNT)
        return false;
    bool link64 = v == SC_ABUFFER_INSERT_LOCK_FREE || v == SC_ABUFFER_INSERT_LOCK_FREE_ET ||
                  v == SC_ABUFFER_INSERT_LOCK_FREE_MERGE2_ET;
    return !link64 || (caps && caps->int64_atomics);
}

static const char *const light_raster_names[SC_LIGHT_RASTER_COUNT] = {"auto", "conservative", "multisample",
                                                                      "fullscreen", "off"};

const char *sc_light_raster_name(sc_light_raster v)
{
    return (unsigned)v < SC_LIGHT_RASTER_COUNT ? light_raster_names[v] : "unknown";
}

sc_status sc_light_raster_parse(const char *name, sc_light_raster *out, sc_error *err)
{
    for (int i = 0; name && i < SC_LIGHT_RASTER_COUNT; ++i)
        if (!strcasecmp(name, light_raster_names[i])) {
            *out = (sc_light_raster)i;
            return SC_OK;
        }
    return sc_error_set(
        err, SC_ERR_INVALID, NULL, 0, -1,
        "unknown light-grid mode '%s' (one of auto, conservative, multisample, fullscreen, off)",
        name ? name : "");
}

bool sc_light_raster_available(const sc_gpu_caps *caps, sc_light_raster v)
{
    if ((unsigned)v >= SC_LIGHT_RASTER_COUNT)
        return false;
    return v != SC_LIGHT_RASTER_CONSERVATIVE || (caps && caps->conservative_raster);
}

void sc_gpu_caps_probe(sc_gpu_caps *caps, const char *platform)
{
    memset(caps, 0, sizeof *caps);
    copy_string(caps->renderer, sizeof caps->renderer, GL_RENDERER);
    copy_string(caps->vendor, sizeof caps->vendor, GL_VENDOR);
    copy_string(caps->version, sizeof caps->version, GL_VERSION);
    copy_string(caps->glsl_version, sizeof caps->glsl_version, GL_SHADING_LANGUAGE_VERSION);
    snprintf(caps->platform, sizeof caps->platform, "%s", platform);
    glGetIntegerv(GL_MAJOR_VERSION, &caps->gl_major);
    glGetIntegerv(GL_MINOR_VERSION, &caps->gl_minor);
    caps->software = strstr(caps->renderer, "llvmpipe") || strstr(caps->renderer, "softpipe") ||
                     strstr(caps->renderer, "swrast");
    int version = caps->gl_major * 10 + caps->gl_minor;
    caps->tessellation = version >= 40;
    caps->compute = version >= 43;
    if (caps->tessellation)
        glGetIntegerv(GL_MAX_TESS_GEN_LEVEL, &caps->max_tess_gen_level);
    if (caps->compute) {
        GLint64 ssbo = 0;
        glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &ssbo);
        caps->max_ssbo_size = (long long)ssbo;
        glGetIntegerv(GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS, &caps->max_ssbo_bindings);
        for (GLuint i = 0; i < 3; ++i)
            glGetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_SIZE, i, &caps->max_compute_work_group_size[i]);
        glGetIntegerv(GL_MAX_COMPUTE_WORK_GROUP_INVOCATIONS, &caps->max_compute_work_group_invocations);
    }
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &caps->max_texture_size);
    glGetIntegerv(GL_MAX_DRAW_BUFFERS, &caps->max_draw_buffers);
    caps->gpu_shader_int64 = sc_gl_has_extension("GL_ARB_gpu_shader_int64");
    /* ARB_gpu_shader_int64 has no atomic functions; only the NV extension adds 64-bit atomics on
     * buffer variables, which the lock-free insertion (depth in the high word, §5.5.2) needs. */
    caps->int64_atomics = sc_gl_has_extension("GL_NV_shader_atomic_int64");
    const char *cr[] = {"GL_NV_conservative_raster", "GL_INTEL_conservative_rasterization"};
    for (int i = 0; i < 2 && !caps->conservative_raster; ++i)
        if (sc_gl_has_extension(cr[i])) {
            caps->conservative_raster = true;
            snprintf(caps->conservative_raster_ext, sizeof caps->conservative_raster_ext, "%s", cr[i]);
        }
    glGetIntegerv(GL_MAX_SAMPLES, &caps->max_samples);
    /* Fig. 5.8: conservative rasterisation where the driver has it; otherwise the multisample
     * fallback, which rasterises only the proxies' footprints (the full-screen one tests every
     * light in every tile). */
    caps->light_raster =
        caps->conservative_raster ? SC_LIGHT_RASTER_CONSERVATIVE : SC_LIGHT_RASTER_MULTISAMPLE;
    /* The thesis's choice (§5.5.2): lock-free pre-sort with early termination — on 64-bit
     * links where the driver has 64-bit atomics, else on 32-bit node links (bench oit compares
     * it with the critical section; bench/RESULTS.md). */
    caps->abuffer_insert =
        caps->int64_atomics ? SC_ABUFFER_INSERT_LOCK_FREE_ET : SC_ABUFFER_INSERT_LOCK_FREE32_ET;
}

static const char *yes_no(bool b)
{
    return b ? "yes" : "no";
}

void sc_gpu_caps_print(const sc_gpu_caps *caps, FILE *out)
{
    if (!caps || !out)
        return;
    fprintf(out, "renderer:            %s\n", caps->renderer);
    fprintf(out, "vendor:              %s\n", caps->vendor);
    fprintf(out, "GL version:          %s (%d.%d core)\n", caps->version, caps->gl_major, caps->gl_minor);
    fprintf(out, "GLSL version:        %s\n", caps->glsl_version);
    fprintf(out, "platform:            %s%s\n", caps->platform, caps->software ? " (software renderer)" : "");
    fprintf(out, "max tess gen level:  %d\n", caps->max_tess_gen_level);
    fprintf(out, "max SSBO size:       %lld bytes\n", caps->max_ssbo_size);
    fprintf(out, "max SSBO bindings:   %d\n", caps->max_ssbo_bindings);
    fprintf(out, "max work group size: %d x %d x %d (%d invocations)\n", caps->max_compute_work_group_size[0],
            caps->max_compute_work_group_size[1], caps->max_compute_work_group_size[2],
            caps->max_compute_work_group_invocations);
    fprintf(out, "max texture size:    %d\n", caps->max_texture_size);
    fprintf(out, "max draw buffers:    %d\n", caps->max_draw_buffers);
    fprintf(out, "max samples:         %d\n", caps->max_samples);
    fprintf(out, "tessellation:        %s\n", yes_no(caps->tessellation));
    fprintf(out, "compute:             %s\n", yes_no(caps->compute));
    fprintf(out, "int64 types:         %s\n", yes_no(caps->gpu_shader_int64));
    fprintf(out, "int64 atomics:       %s\n", yes_no(caps->int64_atomics));
    fprintf(out, "conservative raster: %s%s%s\n", yes_no(caps->conservative_raster),
            caps->conservative_raster ? " " : "", caps->conservative_raster_ext);
    fprintf(out, "active variants:\n");
    fprintf(out,
            "  A-buffer strategy:  PreSortCS (render's default; --abuffer NAME picks another); lock-free "
            "pre-sort here: %s\n",
            sc_abuffer_insert_name(caps->abuffer_insert));
    fprintf(out, "  A-buffer available:");
    for (int i = 0; i < SC_ABUFFER_INSERT_COUNT; ++i)
        if (sc_abuffer_insert_available(caps, (sc_abuffer_insert)i))
            fprintf(out, " %s", sc_abuffer_insert_name((sc_abuffer_insert)i));
    fprintf(out, "%s\n",
            caps->int64_atomics ? ""
                                : " (no 64-bit atomics: PreSortLF, PreSortLF*, PreSortLFMerge2* need them)");
    fprintf(out, "  light grid:         %s (default; --light-grid MODE picks another; available:",
            sc_light_raster_name(caps->light_raster));
    for (int i = 1; i < SC_LIGHT_RASTER_COUNT; ++i)
        if (sc_light_raster_available(caps, (sc_light_raster)i))
            fprintf(out, " %s", sc_light_raster_name((sc_light_raster)i));
    fprintf(out, ")%s\n",
            caps->conservative_raster ? "" : " (no conservative rasterisation: Fig. 5.8 fallback)");
}

char *sc_gpu_caps_to_json(const sc_gpu_caps *caps)
{
    if (!caps)
        return NULL;
    cJSON *root = cJSON_CreateObject();
    cJSON *limits = cJSON_CreateObject();
    cJSON *features = cJSON_CreateObject();
    cJSON *variants = cJSON_CreateObject();
    cJSON *wg = cJSON_CreateIntArray(caps->max_compute_work_group_size, 3);
    if (!root || !limits || !features || !variants || !wg) {
        cJSON_Delete(root), cJSON_Delete(limits), cJSON_Delete(features), cJSON_Delete(variants),
            cJSON_Delete(wg);
        return NULL;
    }
    cJSON_AddStringToObject(root, "renderer", caps->renderer);
    cJSON_AddStringToObject(root, "vendor", caps->vendor);
    cJSON_AddStringToObject(root, "gl_version", caps->version);
    cJSON_AddNumberToObject(root, "gl_major", caps->gl_major);
    cJSON_AddNumberToObject(root, "gl_minor", caps->gl_minor);
    cJSON_AddStringToObject(root, "glsl_version", caps->glsl_version);
    cJSON_AddStringToObject(root, "platform", caps->platform);
    cJSON_AddBoolToObject(root, "software", caps->software);
    cJSON_AddNumberToObject(limits, "max_tess_gen_level", caps->max_tess_gen_level);
    cJSON_AddNumberToObject(limits, "max_ssbo_size", (double)caps->max_ssbo_size);
    cJSON_AddNumberToObject(limits, "max_ssbo_bindings", caps->max_ssbo_bindings);
    cJSON_AddItemToObject(limits, "max_compute_work_group_size", wg);
    cJSON_AddNumberToObject(limits, "max_compute_work_group_invocations",
                            caps->max_compute_work_group_invocations);
    cJSON_AddNumberToObject(limits, "max_texture_size", caps->max_texture_size);
    cJSON_AddNumberToObject(limits, "max_draw_buffers", caps->max_draw_buffers);
    cJSON_AddNumberToObject(limits, "max_samples", caps->max_samples);
    cJSON_AddItemToObject(root, "limits", limits);
    cJSON_AddBoolToObject(features, "tessellation", caps->tessellation);
    cJSON_AddBoolToObject(features, "compute", caps->compute);
    cJSON_AddBoolToObject(features, "gpu_shader_int64", caps->gpu_shader_int64);
    cJSON_AddBoolToObject(features, "int64_atomics", caps->int64_atomics);
    cJSON_AddBoolToObject(features, "conservative_raster", caps->conservative_raster);
    cJSON_AddStringToObject(features, "conservative_raster_ext", caps->conservative_raster_ext);
    cJSON_AddItemToObject(root, "features", features);
    cJSON_AddStringToObject(variants, "abuffer_insert", sc_abuffer_insert_name(caps->abuffer_insert));
    cJSON *available = cJSON_AddArrayToObject(variants, "abuffer_available");
    for (int i = 0; available && i < SC_ABUFFER_INSERT_COUNT; ++i)
        if (sc_abuffer_insert_available(caps, (sc_abuffer_insert)i))
            cJSON_AddItemToArray(available, cJSON_CreateString(sc_abuffer_insert_name((sc_abuffer_insert)i)));
    cJSON_AddStringToObject(variants, "light_grid", sc_light_raster_name(caps->light_raster));
    cJSON *grid_modes = cJSON_AddArrayToObject(variants, "light_grid_available");
    for (int i = 1; grid_modes && i < SC_LIGHT_RASTER_COUNT; ++i)
        if (sc_light_raster_available(caps, (sc_light_raster)i))
            cJSON_AddItemToArray(grid_modes, cJSON_CreateString(sc_light_raster_name((sc_light_raster)i)));
    cJSON_AddItemToObject(root, "variants", variants);
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    return text;
}
